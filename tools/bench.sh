#!/usr/bin/env bash
# Accuracy and cost benchmark (issue 9): steadyhand PAPER and IMPROVED against VQF 9D and
# x-io Fusion 9D on the BROAD trials, in one run; regenerates bench/RESULTS.md and the table
# in README.md. The anchors are benchmark dependencies only: installed into a virtual
# environment here (PyPI), their C/C++ sources compiled here for native timing; nothing of
# theirs is committed or linked into the library.
#   bash tools/bench.sh [--data DIR]     (default: ../shared/data/broad beside the clone)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
data="$root/../shared/data/broad"
if [ "${1:-}" = "--data" ] && [ -n "${2:-}" ]; then data=$2; fi
if [ ! -f "$data/trials.json" ]; then
  echo "bench: BROAD data not found at $data: skipped (pass --data DIR)"
  exit 0
fi
data=$(cd "$data" && pwd)
build="$root/build/bench"
work="$build/work"
mkdir -p "$work"
jobs=${STEADYHAND_BENCH_JOBS:-2}

echo "=== build (release, benchmarks on) ==="
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSTEADYHAND_BUILD_TESTS=OFF \
  -DSTEADYHAND_BUILD_BENCH=ON -DSTEADYHAND_BROAD_DIR="$data" >"$work/configure.log"
cmake --build "$build" -j "$jobs" --target steadyhand steadyhand_bench_accuracy steadyhand_bench_cost \
  steadyhand_bench_stress steadyhand_bench_scale bench_yost natnet_bench steadyhand_bench_output

echo "=== anchors: virtual environment (PyPI: numpy scipy vqf imufusion) ==="
venv="$build/venv"
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/pip" install -q --upgrade pip setuptools wheel
"$venv/bin/pip" install -q numpy scipy vqf imufusion
# broad_bench.py filters through the Python package (python/), over this build's library.
export PYTHONPATH="$root/python/src${PYTHONPATH:+:$PYTHONPATH}"
export STEADYHAND_LIBRARY="$build/native/libsteadyhand.so.0"
# Sources for native timing: VQF's wheel ships its C++ core; Fusion's sdist its C sources.
vqf_src=$("$venv/bin/python" -c 'import vqf, os; print(os.path.join(os.path.dirname(vqf.__file__), "cpp"))')
rm -rf "$work/fusion" && mkdir -p "$work/fusion"
"$venv/bin/pip" download -q --no-deps --no-binary :all: --no-build-isolation -d "$work/fusion" imufusion
tar -xzf "$work"/fusion/imufusion-*.tar.gz -C "$work/fusion"
fusion_src=$(ls -d "$work"/fusion/imufusion-*/Fusion)
gcc -O2 -c "$fusion_src"/*.c -I"$fusion_src" && mv ./*.o "$work/fusion/"
g++ -O2 -std=c++17 -o "$work/anchor_cost" "$root/bench/accuracy/anchor_cost.cpp" "$vqf_src/vqf.cpp" \
  -I"$vqf_src" -I"$fusion_src" "$work"/fusion/*.o -lbenchmark -lpthread -lm

echo "=== steadyhand accuracy (public C API) and simulator ==="
"$build/bench/accuracy/steadyhand_bench_accuracy" --data "$data" --out "$work/native"

echo "=== choosing the parameters per fold (bench/accuracy/tune.py: stress suite + one fold) ==="
folds="$root/bench/accuracy/folds.json"
"$venv/bin/python" "$root/bench/accuracy/tune.py" --data "$data" --bench-dir "$build/bench/accuracy" --out "$folds"

echo "=== held-out folds: IMPROVED with the parameters chosen on the other fold ==="
fold_sets() {  # --set arguments for the parameters chosen on fold $1
  "$venv/bin/python" -c 'import json,sys; p=json.load(open(sys.argv[1]))["chosen_on_"+sys.argv[2]]; print(" ".join("--set %s=%s" % kv for kv in p.items()))' "$folds" "$1"
}
# shellcheck disable=SC2046
"$build/bench/accuracy/steadyhand_bench_accuracy" --data "$data" --out "$work/native_A" --no-sim $(fold_sets A)
# shellcheck disable=SC2046
"$build/bench/accuracy/steadyhand_bench_accuracy" --data "$data" --out "$work/native_B" --no-sim $(fold_sets B)

echo "=== stress suite (simulator), exported for VQF ==="
rm -rf "$work/stress" && mkdir -p "$work/stress"
"$build/bench/accuracy/steadyhand_bench_stress" --export "$work/stress" --json "$work/stress.json"

echo "=== cost per sample and pose reads (Google Benchmark) ==="
"$build/bench/accuracy/steadyhand_bench_cost" --data "$data" --benchmark_min_time=0.5 \
  --benchmark_out="$work/cost_steadyhand.json" --benchmark_out_format=json
rate=$("$venv/bin/python" "$root/bench/accuracy/broad_bench.py" --data "$data" --native x --cost x \
  --results x --readme x --export "$work/trial01.f64")
"$work/anchor_cost" "$work/trial01.f64" "$rate" --benchmark_min_time=0.5 \
  --benchmark_out="$work/cost_anchors.json" --benchmark_out_format=json

echo "=== latency per stage, 32 IMUs at 1 kHz, growth (bench/scale/bench_scale.cpp) ==="
"$build/bench/steadyhand_bench_scale" --markdown "$work/scale.md"
echo "=== through the Yost emulator's pseudo-terminals, up to 32 sensors at 1 kHz ==="
"$build/bench/yost/bench_yost" 10 --scale --markdown "$work/yost.md"
echo "=== through the NatNet emulator: 1 rigid body at 120 Hz, 2 at 240 Hz ==="
"$build/bench/natnet/natnet_bench" 10 --markdown "$work/natnet.md"

echo "=== pose outputs: encode beside liblo, rate and latency at 60, 240, 1000 Hz ==="
"$build/bench/output/steadyhand_bench_output" --markdown "$work/output.md"

echo "=== scoring every filter with one metric; writing bench/RESULTS.md and README.md ==="
"$venv/bin/python" "$root/bench/accuracy/broad_bench.py" --data "$data" --native "$work/native" \
  --cost "$work/cost_steadyhand.json,$work/cost_anchors.json" \
  --heldout "$work/native_A,$work/native_B" --folds "$folds" --stress "$work/stress.json,$work/stress" \
  --scale "$work/scale.md,$work/yost.md,$work/natnet.md,$work/output.md" \
  --results "$root/bench/RESULTS.md" --readme "$root/README.md"
