#!/usr/bin/env bash
# Installs the dependencies (Debian 12, as root), builds steadyhand and shows it working on
# the built-in simulated glove: live poses of every segment, printed as they update.
# (The GLFW demo replaces this once it lands.) Pass a duration in seconds (default 20).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${STEADYHAND_SKIP_INSTALL:-0}" != "1" ]; then
  tools/install-deps.sh
fi
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc 2>/dev/null || echo 2)"
exec build/release/native/tools/steadyhand stream --duration "${1:-20}" --rate 2 "sim:?motion=demo"
