#!/usr/bin/env bash
# Makes a venv with python-osc 1.10.2 from PyPI (once per build tree): the independent VMC/OSC
# receiver of the output tests. Usage: make_pyosc_venv.sh PYTHON VENV_DIR
set -euo pipefail
py="$1"
venv="$2"
if [ -x "$venv/bin/python" ] && "$venv/bin/python" -c 'import pythonosc' 2>/dev/null; then
  echo "python-osc venv ready: $venv"
  exit 0
fi
rm -rf "$venv"
"$py" -m venv "$venv"
"$venv/bin/pip" install --quiet --disable-pip-version-check 'python-osc==1.10.2'
"$venv/bin/python" -c 'import importlib.metadata as m; print("python-osc", m.version("python-osc"))'
