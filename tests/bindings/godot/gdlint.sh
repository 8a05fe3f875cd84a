#!/usr/bin/env bash
# Parses and lints every .gd file of the addon with gdtoolkit 4 (PyPI), in a venv it creates
# on first use. Usage: gdlint.sh VENV_DIR ADDON_DIR. Exit 77 (CTest: skipped) only when
# python3 cannot create a venv (Debian without python3-venv).
set -euo pipefail
venv="$1"
addon="$2"
py="${Python3_EXECUTABLE:-python3}"
if [ ! -x "$venv/bin/gdlint" ]; then
  if ! "$py" -m venv "$venv" >/dev/null 2>&1; then
    echo "SKIP: '$py -m venv' does not work here (install python3-venv); GDScript not linted"
    rm -rf "$venv"
    exit 77
  fi
  "$venv/bin/pip" install --quiet --disable-pip-version-check 'gdtoolkit==4.*'
fi
"$venv/bin/gdlint" --version 2>/dev/null || true
mapfile -t files < <(find "$addon" -name '*.gd' | sort)
if [ "${#files[@]}" -eq 0 ]; then
  echo "no .gd files under $addon"
  exit 1
fi
status=0
for f in "${files[@]}"; do
  if ! "$venv/bin/gdparse" "$f" >/dev/null; then
    echo "PARSE FAILED: $f"
    status=1
  fi
done
"$venv/bin/gdlint" "${files[@]}" || status=1
echo "checked ${#files[@]} GDScript files"
exit $status
