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
  libgtest-dev googletest libbenchmark-dev \
  libeigen3-dev nlohmann-json3-dev libserialport-dev \
  socat iproute2 util-linux procps \
  clang-14 libclang-rt-14-dev \
  mono-mcs mono-runtime python3
