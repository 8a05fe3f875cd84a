#!/usr/bin/env bash
# Installs the Debian 12 packages steadyhand builds and tests with (run as root).
# Everything comes from Debian's archive; nothing is downloaded at configure time.
set -euo pipefail
if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps.sh: run as root (it calls apt-get)" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q --no-install-recommends -o DPkg::Lock::Timeout=300 \
  ca-certificates g++ cmake ninja-build pkg-config make \
  libgtest-dev googletest libbenchmark-dev liblo-dev \
  libeigen3-dev nlohmann-json3-dev libserialport-dev zlib1g-dev \
  socat iproute2 util-linux procps binutils abigail-tools \
  clang-14 libclang-rt-14-dev clang-format-14 \
  mono-mcs mono-runtime python3 python3-venv \
  libglfw3-dev libgl-dev libegl-dev libopengl-dev mesa-utils xvfb xauth xdotool libimgui-dev libstb-dev \
  g++-mingw-w64-x86-64-posix wine64
# (mingw-w64 + Wine: the windows-cross preset, its tests run under /usr/lib/wine/wine64.)
# The official Godot GDExtension header comes from crates.io (crate gdextension-api) through
# cargo, like any registry package; without cargo the Godot addon is skipped at configure time.
if command -v cargo >/dev/null 2>&1; then
  bash "$(dirname "$0")/fetch-godot-header.sh" || echo "install-deps: the Godot header could not be fetched; the Godot addon will be skipped"
else
  echo "install-deps: no cargo; the Godot addon will be skipped"
fi
