#!/usr/bin/env bash
# The robustness report (hardening issue): measures and regenerates docs/robustness.md.
#   1. builds the ASan+UBSan preset and runs every CTest test labelled `robustness` (fault
#      injection end to end, API misuse, recording damage, the stress test) with the ledger
#      STEADYHAND_ROBUSTNESS_LOG switched on — each test logs what it injected and observed;
#   2. builds the libFuzzer preset and runs each fuzz target for SECONDS (default 60) on a
#      copy of its committed seed corpus (tests/fuzz/run_fuzzer.sh);
#   3. writes docs/robustness.md from those logs (tools/robustness_report.py).
# Usage: bash tools/robustness.sh [SECONDS]       (dependencies: tools/install-deps.sh)
# Exits non-zero if a test or a fuzz run failed (the report is written anyway and says so).
set -uo pipefail
cd "$(dirname "$0")/.."
secs=${1:-60}
jobs=${STEADYHAND_JOBS:-$(nproc 2>/dev/null || echo 2)}
out=build/robustness
rm -rf "$out" && mkdir -p "$out"
status=0

echo "=== robustness: ASan+UBSan build, tests labelled 'robustness' ==="
cmake --preset asan >"$out/asan-configure.log" 2>&1 || { cat "$out/asan-configure.log"; exit 1; }
cmake --build --preset asan -j "$jobs" || exit 1
start=$(date +%s)
STEADYHAND_ROBUSTNESS_LOG="$PWD/$out/ledger.jsonl" \
  ctest --preset asan -L robustness -j "$jobs" --output-junit "$PWD/$out/ctest.xml" 2>&1 |
  tee "$out/ctest.log" || status=1
echo "$(( $(date +%s) - start ))" >"$out/ctest.seconds"
grep -qE "^100% tests passed" "$out/ctest.log" || status=1

echo "=== robustness: libFuzzer, $secs s per target ==="
cmake --preset fuzz >"$out/fuzz-configure.log" 2>&1 || { cat "$out/fuzz-configure.log"; exit 1; }
cmake --build --preset fuzz -j "$jobs" || exit 1
: >"$out/fuzz.txt"
for bin in build/fuzz/tests/fuzz/fuzz_*; do
  name=$(basename "$bin"); name=${name#fuzz_}
  work="$out/fuzz_$name"
  seeds=$(ls "tests/fuzz/corpus/$name" | wc -l)
  if bash tests/fuzz/run_fuzzer.sh "$bin" "tests/fuzz/corpus/$name" "$secs" 1 "$work" | tee -a "$out/fuzz.txt"; then
    echo "$name ok $seeds" >>"$out/fuzz.status"
  else
    echo "$name failed $seeds" >>"$out/fuzz.status"
    status=1
  fi
done

echo "=== robustness: docs/robustness.md ==="
python3 tools/robustness_report.py --dir "$out" --seconds "$secs" --out docs/robustness.md || status=1
echo "robustness: report written to docs/robustness.md (status $status)"
exit "$status"
