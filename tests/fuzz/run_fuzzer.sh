#!/usr/bin/env bash
# Runs one libFuzzer target for a bounded time on a copy of its seed corpus and checks the
# outcome: exit status (crash, leak, timeout, out-of-memory all fail) and a minimum number of
# executions. Prints "fuzz NAME: N executions in S s, corpus C" for the robustness report.
# usage: run_fuzzer.sh BINARY SEED_DIR SECONDS MIN_EXECS WORK_DIR
set -uo pipefail
bin=$1 seeds=$2 secs=$3 min=$4 work=$5
rm -rf "$work" && mkdir -p "$work/corpus" "$work/artifacts"
cp "$seeds"/* "$work/corpus/" 2>/dev/null || true
log="$work/fuzz.log"
"$bin" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
  -artifact_prefix="$work/artifacts/" "$work/corpus" >"$log" 2>&1
rc=$?
execs=$(grep -E "stat::number_of_executed_units" "$log" | tail -n 1 | awk '{print $2}')
size=$(ls "$work/corpus" | wc -l)
echo "fuzz $(basename "$bin"): ${execs:-0} executions in $secs s, corpus $size inputs, exit $rc"
if [ "$rc" -ne 0 ]; then
  tail -n 60 "$log"
  echo "FAILED: the fuzzer found a problem; the input is in $work/artifacts (add it to"
  echo "tests/fuzz/regressions/<target>/ once fixed)"
  exit 1
fi
if [ "${execs:-0}" -lt "$min" ]; then
  echo "FAILED: only ${execs:-0} executions (minimum $min)"
  exit 1
fi
exit 0
