#!/usr/bin/env bash
# Installs the dependencies (Debian 12, as root), builds steadyhand and its GLFW demo, and runs
# the demo on the built-in simulated glove, with a simulated participant doing the paper's cube
# task: in a window when DISPLAY is set, otherwise headless (offscreen, EGL), writing
# screenshots, the cube-task results and Table 1, and the static test's CSV and plot.
# Extra arguments go to the demo (steadyhand_demo --help), e.g. bash tools/demo.sh --headless.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${STEADYHAND_SKIP_INSTALL:-0}" != "1" ]; then
  tools/install-deps.sh
  # The demo's own packages (GLFW, GL/EGL, Dear ImGui, stb; Xvfb and xdotool for the windowed
  # tests), in case install-deps.sh does not list them yet. The Mesa drivers come in as
  # dependencies.
  missing=""
  for p in libglfw3-dev libgl-dev libegl-dev libopengl-dev libimgui-dev libstb-dev xvfb xauth xdotool; do
    dpkg -s "$p" >/dev/null 2>&1 || missing="$missing $p"
  done
  if [ -n "$missing" ]; then
    DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
      -o DPkg::Lock::Timeout=300 $missing
  fi
fi
cmake --preset demo >/dev/null
cmake --build --preset demo -j "$(nproc 2>/dev/null || echo 2)"
demo=build/demo/demo/steadyhand_demo
out=build/demo/demo_out
if [ -n "${DISPLAY:-}" ] && [ "${STEADYHAND_DEMO_HEADLESS:-0}" != "1" ] && [[ " $* " != *" --headless "* ]]; then
  echo "steadyhand demo: opening a window (drag to orbit, wheel to zoom, keys 1 2 3 and V for the panes); results go to $out"
  exec "$demo" --cube-task --out "$out" "$@"
fi
echo "steadyhand demo: no display, running headless (simulated participant, 3 trials, 4x real time)"
"$demo" --headless --cube-task --trials 3 --static-test --static-speed 30 --until task-done \
  --frames 200000 --shot-every 400 --out "$out" \
  "sim:?motion=cube_task&realtime=0&duration_s=600&speed=4" "$@"
echo "steadyhand demo: files are in $(pwd)/$out:"
ls -1 "$out" | sed 's/^/  /'
