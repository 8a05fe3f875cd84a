#!/usr/bin/env python3
"""The generalisation protocol of docs/filter.md ("Choosing the parameters"): IMPROVED's
parameters are chosen on the simulator's stress suite plus one fold of the shared BROAD trials
and reported on the other fold, in both directions; the shipped defaults are chosen on the
suite plus all eight trials, and only if both held-out folds are at or below VQF.

For every candidate of a small grid (the parameters the trials showed to matter; each range
spans the physically sensible values, see docs/filter.md): the stress suite must hold
(steadyhand_bench_stress: every scenario, as CTest requires them), then the candidate's mean total RMSE over a fold's trials is its score. Writes folds.json:
the folds, the grid, and the parameters chosen on A, on B and on all trials.
    tune.py --data DIR --bench-dir BUILD/bench/accuracy --out bench/accuracy/folds.json
"""
import argparse, itertools, json, os, subprocess, sys, tempfile

import numpy as np
import scipy.io

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from broad_bench import errors  # noqa: E402  (one metric for everything)

FOLDS = {  # four trials each, each with a disturbed trial and a slow and a fast motion
    "A": ["01_undisturbed_slow_rotation_A", "10_undisturbed_slow_translation_A",
          "21_undisturbed_fast_combined", "28_disturbed_stationary_magnet_A"],
    "B": ["06_undisturbed_fast_rotation_A", "15_undisturbed_fast_translation_A",
          "24_disturbed_tapping_A", "32_disturbed_attached_magnet_1cm"],
}
GRID = {  # name: values (s)
    "improved_heading_tau_s": [10, 20, 30, 45],
    "improved_bias_tau_s": [1, 10],
    "improved_acc_lowpass_tau_s": [1.5, 3.0],
}


def load_truth(data, names):
    out = {}
    for n in names:
        m = scipy.io.loadmat(os.path.join(data, n + ".mat"))
        ref = np.asarray(m["opt_quat"], float)
        mv = np.ravel(m["movement"]).astype(bool)
        valid = mv & np.all(np.isfinite(ref), axis=1) & (np.linalg.norm(np.nan_to_num(ref), axis=1) > 0.7)
        out[n] = (ref, valid)
    return out


def sets_of(cand):
    args = []
    for k, v in cand.items():
        args += ["--set", f"{k}={v}"]
    return args


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--data", required=True)
    ap.add_argument("--bench-dir", required=True, help="folder with steadyhand_bench_accuracy and _stress")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    names = FOLDS["A"] + FOLDS["B"]
    truth = load_truth(a.data, names)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for values in itertools.product(*GRID.values()):
            cand = dict(zip(GRID.keys(), values))
            sj = os.path.join(tmp, "stress.json")
            subprocess.run([os.path.join(a.bench_dir, "steadyhand_bench_stress"), "--json", sj] + sets_of(cand),
                           check=True, stdout=subprocess.DEVNULL)
            stress = json.load(open(sj))
            stress_ok = all(v["within"] for v in stress.values())
            subprocess.run([os.path.join(a.bench_dir, "steadyhand_bench_accuracy"), "--data", a.data, "--out", tmp,
                            "--no-sim"] + sets_of(cand), check=True, stdout=subprocess.DEVNULL)
            rmse = {}
            for n in names:
                q = np.fromfile(os.path.join(tmp, f"{n}.improved.f64"), dtype="<f8").reshape(-1, 4)
                ref, valid = truth[n]
                rmse[n] = errors(q[valid], ref[valid])[0]
            rows.append({"params": cand, "stress_ok": stress_ok, "rmse": rmse,
                         "stress_failed": sorted(k for k, v in stress.items() if not v["within"])})
            print(cand, "stress", "ok" if stress_ok else "FAIL",
                  "A %.2f B %.2f" % tuple(np.mean([rmse[n] for n in FOLDS[f]]) for f in "AB"), flush=True)
    ok = [r for r in rows if r["stress_ok"]]
    if not ok:
        print("no candidate holds the stress suite", file=sys.stderr)
        return 1
    def best(trials):
        return min(ok, key=lambda r: np.mean([r["rmse"][n] for n in trials]))["params"]
    out = {"folds": FOLDS, "grid": GRID,
           "chosen_on_A": best(FOLDS["A"]), "chosen_on_B": best(FOLDS["B"]), "chosen_on_all": best(names),
           "candidates": rows}
    json.dump(out, open(a.out, "w"), indent=1)
    print("chosen on A:", out["chosen_on_A"], " on B:", out["chosen_on_B"], " on all:", out["chosen_on_all"])
    return 0


if __name__ == "__main__":
    sys.exit(main())
