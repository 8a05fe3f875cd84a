#!/usr/bin/env bash
# `pip wheel ./python` from the repository, then the wheel in a fresh venv, used from an empty
# folder: the package holds the native library and needs nothing from the build tree.
# Usage: check_wheel.sh PYTHON REPO WORK_DIR
set -euo pipefail
py="$1"
repo="$2"
work="$3"
rm -rf "$work"
mkdir -p "$work/dist" "$work/empty"
"$py" -m venv "$work/build-venv"
start=$(date +%s)
"$work/build-venv/bin/pip" wheel --quiet --disable-pip-version-check --no-deps \
  -w "$work/dist" "$repo/python"
echo "pip wheel: $(( $(date +%s) - start )) s"
wheel=$(ls "$work/dist"/steadyhand-*.whl)
echo "wheel: $(basename "$wheel")"
case "$(basename "$wheel")" in
  steadyhand-0.2.0-py3-none-linux_x86_64.whl) ;;
  *) echo "FAIL: unexpected wheel name (want py3-none-linux_x86_64)"; exit 1 ;;
esac
"$py" - "$wheel" <<'PY'
import sys, zipfile
names = set(zipfile.ZipFile(sys.argv[1]).namelist())
want = {"steadyhand/__init__.py", "steadyhand/_native.py", "steadyhand/filter.py",
        "steadyhand/tracker.py", "steadyhand/ports.py", "steadyhand/py.typed",
        "steadyhand/libsteadyhand.so",
        "steadyhand/libserialport.so", "steadyhand/licenses/LICENSE",
        "steadyhand/licenses/THIRDPARTY.md"}
missing = sorted(want - names)
print("wheel files:", len(names))
if missing:
    sys.exit("FAIL: the wheel lacks " + ", ".join(missing))
PY
"$py" -m venv "$work/user-venv"
"$work/user-venv/bin/pip" install --quiet --disable-pip-version-check "$wheel"
cd "$work/empty"
env -u STEADYHAND_LIBRARY -u PYTHONPATH "$work/user-venv/bin/python" - <<'PY'
import os, time
import numpy as np
import steadyhand
here = os.path.dirname(steadyhand.__file__)
assert steadyhand.library_path == os.path.join(here, "libsteadyhand.so"), steadyhand.library_path
n = 300
q = steadyhand.filter_orientation(np.zeros((n, 3)), np.tile([0, 0, 9.81], (n, 1)),
                                  np.tile([0, 20, -40], (n, 1)), rate_hz=100)
assert q.shape == (n, 4) and abs(q[-1][3]) > 0.99, q[-1]
with steadyhand.Tracker(["sim:"]) as t:
    time.sleep(0.3)
    assert t.hand_pose("right").active
print("the installed wheel works:", steadyhand.version, steadyhand.library_path)
print("1 passed, 0 failed")
PY
