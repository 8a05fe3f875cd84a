#!/usr/bin/env bash
# Writes the ABI baseline of this release, native/abi/steadyhand-VERSION.abi (abidw of the
# shared library, exported interfaces only, source paths relative), from the dev build.
# Run it only together with a version bump (docs/abi.md "ABI check"): the test
# abi_baseline.matches fails whenever the library's ABI differs from the committed baseline.
#   bash tools/abi-baseline.sh [BUILD_DIR]      (default build/dev)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/dev}
version=$(sed -nE 's/^project\(steadyhand VERSION ([0-9.]+).*/\1/p' CMakeLists.txt)
lib="$build/native/libsteadyhand.so.$version"
[ -f "$lib" ] || { echo "abi-baseline: $lib not built (cmake --build --preset dev)" >&2; exit 1; }
out="native/abi/steadyhand-$version.abi"
abidw --no-corpus-path --no-show-locs --no-comp-dir-path --exported-interfaces-only \
  --headers-dir native/include/steadyhand --drop-private-types "$lib" |
  sed "s|path='$(pwd)/|path='|g" >"$out"
echo "abi-baseline: wrote $out"
