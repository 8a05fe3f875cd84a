#!/usr/bin/env bash
# The whole test suite from a fresh Debian 12 machine (as root): installs the dependencies,
# checks the C/C++ formatting (tools/format.sh --check, counted as one test), builds, and runs
# the native tests three times — warnings as errors, ASan+UBSan, TSan — then the libFuzzer
# targets for a bounded time (clang, ASan+UBSan), and last the Windows x64 build (mingw-w64)
# with its tests under Wine (windows-cross; its Yost and NatNet tests use the dev build's
# Linux emulators, docs/windows.md).
# Ends with one line "total: N passed, N failed"; exits non-zero if anything failed.
set -uo pipefail
cd "$(dirname "$0")/.."
if [ "${STEADYHAND_SKIP_INSTALL:-0}" != "1" ]; then
  tools/install-deps.sh || exit 1
fi
jobs=$(nproc 2>/dev/null || echo 2)
presets=${STEADYHAND_PRESETS:-"dev asan tsan fuzz windows-cross"}
passed=0
failed=0
broken=0
echo "=== steadyhand: format ==="
if bash tools/format.sh --check; then
  echo "format: every C/C++ file as clang-format 14 lays it out"
  passed=$((passed + 1))
else
  echo "format: the files above differ from clang-format 14's layout (run bash tools/format.sh)"
  failed=$((failed + 1))
fi
for preset in $presets; do
  echo "=== steadyhand: $preset ==="
  if ! cmake --preset "$preset" >"build-$preset.configure.log" 2>&1; then
    cat "build-$preset.configure.log"; echo "configure failed ($preset)"; broken=1; continue
  fi
  rm -f "build-$preset.configure.log"
  start=$SECONDS
  if ! cmake --build --preset "$preset" -j "$jobs"; then
    echo "build failed ($preset)"; broken=1; continue
  fi
  log="build/$preset/ctest.log"
  ctest --preset "$preset" -j "$jobs" 2>&1 | tee "$log"
  line=$(grep -E "tests passed, [0-9]+ tests failed out of [0-9]+" "$log" | tail -n 1)
  if [ -z "$line" ]; then
    echo "no ctest summary ($preset)"; broken=1; continue
  fi
  f=$(echo "$line" | sed -E 's/.* ([0-9]+) tests failed out of ([0-9]+).*/\1/')
  n=$(echo "$line" | sed -E 's/.* ([0-9]+) tests failed out of ([0-9]+).*/\2/')
  passed=$((passed + n - f))
  failed=$((failed + f))
  echo "stage $preset: $((SECONDS - start)) s (build and tests)"
done
if [ "$broken" -ne 0 ]; then failed=$((failed + 1)); fi
echo "total: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
