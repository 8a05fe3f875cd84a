#!/usr/bin/env bash
# Longer fuzzing than CI does: builds the libFuzzer targets (preset `fuzz`, clang-14) and runs
# each for SECONDS (default 600) on a copy of its seed corpus. Findings land in
# build/fuzz/tests/fuzz/work_<target>/artifacts; add each (once fixed) to
# tests/fuzz/regressions/<target>/ so every build replays it.
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-600}
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz
for bin in build/fuzz/tests/fuzz/fuzz_*; do
  name=$(basename "$bin"); name=${name#fuzz_}
  bash tests/fuzz/run_fuzzer.sh "$bin" "tests/fuzz/corpus/$name" "$secs" 1 "build/fuzz/tests/fuzz/work_$name"
done
