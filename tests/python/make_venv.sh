#!/usr/bin/env bash
# Makes the venv of the Python package's tests (numpy, pytest; pandas for the DataFrame
# paths; vqf, scipy, matplotlib for the BROAD example), once per build tree. Usage: make_venv.sh PYTHON VENV_DIR
set -euo pipefail
py="$1"
venv="$2"
if [ -x "$venv/bin/python" ] && "$venv/bin/python" -c 'import numpy, pytest, pandas, vqf, scipy, matplotlib' 2>/dev/null; then
  echo "python venv ready: $venv"
  exit 0
fi
rm -rf "$venv"
"$py" -m venv "$venv"
"$venv/bin/pip" install --quiet --disable-pip-version-check 'numpy>=1.21' 'pytest>=7' 'pandas>=1.3' \
  vqf scipy matplotlib  # the example's
"$venv/bin/python" -c 'import numpy, pytest, pandas; print("numpy", numpy.__version__, "pytest", pytest.__version__, "pandas", pandas.__version__)'
