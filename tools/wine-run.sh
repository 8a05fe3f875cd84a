#!/usr/bin/env bash
# Runs a Windows program under Wine in a private prefix: the CMAKE_CROSSCOMPILING_EMULATOR of
# the windows-cross preset (CTest, gtest discovery) and of tests/windows' scripts.
#   tools/wine-run.sh [--prefix DIR] PROGRAM.exe [ARGS...]
# The prefix is DIR, else $STEADYHAND_WINEPREFIX (the preset puts it in the build folder); it is
# created once with `wineboot -i` (about 5 s, ~700 MB) under a lock, so parallel tests and
# builds share one. WINEDEBUG=-all keeps Wine's own diagnostics out of the test output.
set -euo pipefail
wine=${STEADYHAND_WINE:-/usr/lib/wine/wine64}
if [ ! -x "$wine" ]; then
  wine=$(command -v wine64 || command -v wine || true)
fi
if [ -z "$wine" ] || [ ! -x "$wine" ]; then
  echo "wine-run: no Wine (install wine64; Debian puts it in /usr/lib/wine/wine64)" >&2
  exit 127
fi
prefix=${STEADYHAND_WINEPREFIX:-}
if [ "${1:-}" = "--prefix" ]; then
  prefix=$2
  shift 2
fi
if [ -z "$prefix" ]; then
  echo "wine-run: set STEADYHAND_WINEPREFIX (a folder for the private Wine prefix)" >&2
  exit 2
fi
prefix=$(realpath -m "$prefix")  # Wine wants an absolute path
export WINEPREFIX=$prefix WINEDEBUG=${WINEDEBUG:--all} WINEDLLOVERRIDES=${WINEDLLOVERRIDES:-"mscoree,mshtml="}
unset DISPLAY WAYLAND_DISPLAY
mkdir -p "$(dirname "$prefix")"
if [ ! -f "$prefix/.steadyhand-ready" ]; then
  (
    flock -w 300 9 || { echo "wine-run: timed out waiting for the prefix lock" >&2; exit 1; }
    if [ ! -f "$prefix/.steadyhand-ready" ]; then
      "$wine" wineboot -i >/dev/null 2>&1 || true
      "${wine%/*}/wineserver" -w 2>/dev/null || true
      [ -d "$prefix/drive_c" ] || { echo "wine-run: wineboot did not create $prefix" >&2; exit 1; }
      touch "$prefix/.steadyhand-ready"
    fi
  ) 9>"$prefix.lock"
fi
exec "$wine" "$@"
