#!/usr/bin/env python3
"""Issue 9's benchmark, second half (tools/bench.sh runs the native half first).

Scores steadyhand PAPER / IMPROVED (from the Python package, steadyhand.filter_orientation;
checked against the RMSE of the C++ path, steadyhand_bench_accuracy through the public C API,
on every trial), VQF 9D (PyPI vqf) and x-io Fusion 9D (PyPI imufusion) on the BROAD trials
with one metric (BROAD's: q_err = q_est * conj(q_ref); total angle, heading about the vertical,
inclination = the remaining tilt; RMSE over movement samples with valid truth; group figures
are means of per-trial RMSEs). Also runs an independent double-precision implementation of the
paper's Eqs. 2-16 written here, and reports how far it is from the native PAPER run. Writes
bench/RESULTS.md and the table in README.md between the bench:summary markers.
"""
import argparse, json, math, os, sys
from importlib.metadata import version

import numpy as np
import scipy.io
import imufusion
import vqf

import steadyhand  # the package (python/); tools/bench.sh points it at this build's library


def qmul(a, b):
    w1, x1, y1, z1 = a.T
    w2, x2, y2, z2 = b.T
    return np.stack([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2], 1)


def errors(q_est, q_ref):
    e = qmul(q_est / np.linalg.norm(q_est, axis=1)[:, None], q_ref * np.array([1, -1, -1, -1]))
    e *= np.where(e[:, :1] < 0, -1.0, 1.0)
    w, z = e[:, 0], e[:, 3]
    total = 2 * np.arccos(np.clip(w, -1, 1))
    head = np.abs((2 * np.arctan2(z, w) + np.pi) % (2 * np.pi) - np.pi)
    incl = 2 * np.arccos(np.clip(np.sqrt(w * w + z * z), -1, 1))
    return [float(np.degrees(np.sqrt(np.mean(v * v)))) for v in (total, head, incl)]


# --- The paper's filter, written independently from the paper (Eqs. 2-16), double precision.
def paper_filter(gyr, acc, mag, dt, p):
    """Same documented choices as steadyhand's defaults (docs/filter.md): still test on |w| and
    | |a| - g |, bias = mean of the still run once bias_window_s long, init from the first still
    period's mean (TRIAD), full corrections blended by SLERP with alpha from stillness."""
    n = len(gyr)
    out = np.zeros((n, 4)); out[:, 0] = 1
    def mul(a, b):
        return (a[0]*b[0]-a[1]*b[1]-a[2]*b[2]-a[3]*b[3], a[0]*b[1]+a[1]*b[0]+a[2]*b[3]-a[3]*b[2],
                a[0]*b[2]-a[1]*b[3]+a[2]*b[0]+a[3]*b[1], a[0]*b[3]+a[1]*b[2]-a[2]*b[1]+a[3]*b[0])
    def conj(a): return (a[0], -a[1], -a[2], -a[3])
    def norm(a):
        s = math.sqrt(sum(v*v for v in a)); return tuple(v / s for v in a)
    def rot_inv(q, v):  # q* (x) v (x) q
        r = mul(mul(conj(q), (0.0, v[0], v[1], v[2])), q); return (r[1], r[2], r[3])
    def corr(m, pr):
        c = (m[1]*pr[2]-m[2]*pr[1], m[2]*pr[0]-m[0]*pr[2], m[0]*pr[1]-m[1]*pr[0])
        nm = math.sqrt(m[0]**2+m[1]**2+m[2]**2); np_ = math.sqrt(pr[0]**2+pr[1]**2+pr[2]**2)
        w = nm*np_ + m[0]*pr[0]+m[1]*pr[1]+m[2]*pr[2]
        d = (w, c[0], c[1], c[2]); s = math.sqrt(sum(v*v for v in d))
        return (1.0, 0.0, 0.0, 0.0) if s < 1e-9 * max(1.0, nm*np_) else tuple(v / s for v in d)
    def triad(a, m):
        an = math.sqrt(sum(v*v for v in a)); up = [v / an for v in a]
        e = (m[1]*up[2]-m[2]*up[1], m[2]*up[0]-m[0]*up[2], m[0]*up[1]-m[1]*up[0])
        en = math.sqrt(sum(v*v for v in e)); e = [v / en for v in e]
        nn = (up[1]*e[2]-up[2]*e[1], up[2]*e[0]-up[0]*e[2], up[0]*e[1]-up[1]*e[0])
        R = [e, nn, up]  # rows: earth axes in sensor coordinates -> matrix sensor->earth
        tr = R[0][0] + R[1][1] + R[2][2]
        if tr > 0:
            s = 0.5 / math.sqrt(tr + 1); q = (0.25 / s, (R[2][1]-R[1][2])*s, (R[0][2]-R[2][0])*s, (R[1][0]-R[0][1])*s)
        elif R[0][0] > R[1][1] and R[0][0] > R[2][2]:
            s = 2 * math.sqrt(1 + R[0][0] - R[1][1] - R[2][2]); q = ((R[2][1]-R[1][2])/s, 0.25*s, (R[0][1]+R[1][0])/s, (R[0][2]+R[2][0])/s)
        elif R[1][1] > R[2][2]:
            s = 2 * math.sqrt(1 + R[1][1] - R[0][0] - R[2][2]); q = ((R[0][2]-R[2][0])/s, (R[0][1]+R[1][0])/s, 0.25*s, (R[1][2]+R[2][1])/s)
        else:
            s = 2 * math.sqrt(1 + R[2][2] - R[0][0] - R[1][1]); q = ((R[1][0]-R[0][1])/s, (R[0][2]+R[2][0])/s, (R[1][2]+R[2][1])/s, 0.25*s)
        return norm(q)
    g0 = p["gravity"]; bias = (0.0, 0.0, 0.0)
    run_t = 0.0; rs = [0.0]*9; rn = 0; q = None; aint = mint = None; t = 0.0
    for k in range(n):
        g = gyr[k]; a = acc[k]; m = mag[k]; t += dt
        an = math.sqrt(a[0]**2+a[1]**2+a[2]**2)
        still = math.sqrt(g[0]**2+g[1]**2+g[2]**2) < p["still_gyro"] and abs(an - g0) < p["still_acc"]
        if still:
            run_t += dt; rn += 1
            for i in range(3): rs[i] += g[i]; rs[3+i] += a[i]; rs[6+i] += m[i]
            if run_t + 1e-9 >= p["window"]:
                bias = (rs[0]/rn, rs[1]/rn, rs[2]/rn)  # Eq. 2: mean of the still run
        else:
            run_t = 0.0; rs = [0.0]*9; rn = 0
        if q is None:
            if still and run_t + 1e-9 >= p["window"]:
                am = [rs[3+i]/rn for i in range(3)]; mm = [rs[6+i]/rn for i in range(3)]
            elif t >= p["init_timeout"]:
                am, mm = a, m
            else:
                continue
            q = triad(am, mm)
            aint = (0.0, 0.0, math.sqrt(sum(v*v for v in am)))
            r = mul(mul(q, (0.0, mm[0], mm[1], mm[2])), conj(q)); mint = (r[1], r[2], r[3])
            out[k] = q
            continue
        w = (g[0]-bias[0], g[1]-bias[1], g[2]-bias[2])
        # Eqs. 3-4: q_G = exp(dt/2 * w_earth) (x) q0
        we = mul(mul(q, (0.0, w[0], w[1], w[2])), conj(q))
        v = (0.5*dt*we[1], 0.5*dt*we[2], 0.5*dt*we[3]); th = math.sqrt(sum(x*x for x in v))
        ex = (1.0, v[0], v[1], v[2]) if th < 1e-12 else (math.cos(th),) + tuple(math.sin(th)/th*x for x in v)
        qg = norm(mul(ex, q))
        qa = mul(qg, corr(a, rot_inv(qg, aint)))      # Eqs. 5-9
        qm = mul(qg, corr(m, rot_inv(qg, mint)))      # Eqs. 10-14
        sg = min(1.0, max(0.0, 1 - math.sqrt(sum(x*x for x in w)) / p["alpha_gyro"]))
        sa = min(1.0, max(0.0, 1 - abs(an - g0) / p["alpha_acc"]))
        al = p["alpha_moving"] + (p["alpha_still"] - p["alpha_moving"]) * sg * sa
        c = sum(qm[i]*qa[i] for i in range(4))
        if c < 0: qa = tuple(-x for x in qa); c = -c
        om = math.acos(min(1.0, c)); so = math.sin(om)
        if so < 1e-9: qo = tuple((1-al)*qm[i] + al*qa[i] for i in range(4))
        else: qo = tuple((math.sin((1-al)*om)*qm[i] + math.sin(al*om)*qa[i]) / so for i in range(4))
        q = norm(qo)
        out[k] = q
    return out


PAPER_DEFAULTS = dict(gravity=9.81, still_gyro=0.1, still_acc=0.5, window=0.25, init_timeout=1.0,
                      alpha_still=0.98, alpha_moving=0.0, alpha_gyro=1.0, alpha_acc=2.0)


def run_fusion(gyr, acc, mag, rate):
    ahrs = imufusion.Ahrs()
    st = imufusion.AhrsSettings()
    st.sample_rate = rate; st.convention = imufusion.CONVENTION_ENU; st.gain = 0.5
    st.gyroscope_range = 2000; st.acceleration_rejection = 10; st.magnetic_rejection = 10
    st.rejection_timeout = 5.0
    ahrs.set_settings(st)
    out = np.empty((len(gyr), 4))
    gd = np.degrees(gyr); ag = acc / 9.81
    for k in range(len(gyr)):
        ahrs.update(gd[k], ag[k], mag[k])
        out[k] = ahrs.get_quaternion()  # [w x y z]
    return out


SUMMARY_LINES = []  # held-out, stress and cost-ratio lines under the summary table


def heldout_section(a, names, res, filters):
    """Held-out folds: IMPROVED with the parameters chosen on the other fold, beside VQF."""
    folds = json.load(open(a.folds))
    dirs = a.heldout.split(",")
    rows, ratios = [], []
    for chosen_on, held, d in (("A", "B", dirs[0]), ("B", "A", dirs[1])):
        ours, theirs = [], []
        for n in folds["folds"][held]:
            m = scipy.io.loadmat(os.path.join(a.data, n + ".mat"))
            ref = np.asarray(m["opt_quat"], float); mv = np.ravel(m["movement"]).astype(bool)
            valid = mv & np.all(np.isfinite(ref), axis=1) & (np.linalg.norm(np.nan_to_num(ref), axis=1) > 0.7)
            q = np.fromfile(os.path.join(d, f"{n}.improved.f64"), dtype="<f8").reshape(-1, 4)
            e = errors(q[valid], ref[valid])[0]
            ours.append(e); theirs.append(res[n][filters[2]][0]); ratios.append((e / theirs[-1], n))
        params = ", ".join(f"`{k}` {v}" for k, v in folds[f"chosen_on_{chosen_on}"].items())
        rows.append([f"{held} (chosen on {chosen_on}: {params})", ", ".join(folds["folds"][held]),
                     f"{np.mean(ours):.2f}", f"{np.mean(theirs):.2f}",
                     "yes" if np.mean(ours) <= np.mean(theirs) else "NO"])
    worst = max(ratios)
    print(f"held-out: {rows[0][2]} vs VQF {rows[0][3]} (fold B), {rows[1][2]} vs VQF {rows[1][3]} (fold A); "
          f"worst trial ratio {worst[0]:.2f} ({worst[1]})")
    SUMMARY_LINES.append(f"Held out (parameters chosen without the fold, bench/accuracy/tune.py): fold B "
                         f"{rows[0][2]}° (VQF {rows[0][3]}°), fold A {rows[1][2]}° (VQF {rows[1][3]}°); worst "
                         f"held-out trial {worst[0]:.2f}× VQF's.")
    return ["## Held-out folds (docs/filter.md, \"Choosing the parameters\")", "",
            "IMPROVED run on each fold with the parameters chosen (bench/accuracy/tune.py: stress suite plus the "
            "other fold) without seeing it, beside VQF 9D on the same trials. Mean total RMSE in degrees.", "",
            md_table(["held-out fold", "trials", "steadyhand IMPROVED", "VQF 9D", "at or below VQF"], rows), "",
            f"Worst held-out trial against VQF: {worst[0]:.2f}x ({worst[1]}); the bound is 1.5x.", ""]


def stress_section(a):
    """The stress suite (simulated, exact truth) for steadyhand and for VQF on the same samples."""
    js, folder = a.stress.split(",")
    ours = json.load(open(js))
    rows = []
    for name, o in ours.items():
        worst = {"incl": 0.0, "span": 0.0, "settle": 0.0, "head": 0.0, "hdist": 0.0, "hafter": 0.0}
        runs = sorted(f for f in os.listdir(folder) if f.startswith(name + "_") and f.endswith(".f64")
                      and f[len(name) + 1:-4].replace("_", "").isdigit())
        ok = True
        for f in runs:
            x = np.fromfile(os.path.join(folder, f), dtype="<f8").reshape(-1, 18)
            rate = float(f[len(name) + 1:-4].split("_")[0])
            q = vqf_on(x, rate)
            w = stress_score(x, q, o, rate)
            ok = ok and w["within"]
            for k in worst:
                worst[k] = max(worst[k], w[k])
        rows.append([name, "within" if o["within"] else "EXCEEDED",
                     f"{o['max_incl_deg']:.1f} / {o['incl_span_s']:.2f} s / {o['incl_after_settle_deg']:.2f}",
                     f"{max(o['heading_deg'], o['heading_disturbed_deg']):.2f} / {o['heading_after_deg']:.2f}",
                     "within" if ok else "EXCEEDED",
                     f"{worst['incl']:.1f} / {worst['span']:.2f} s / {worst['settle']:.2f}",
                     f"{max(worst['head'], worst['hdist']):.2f} / {worst['hafter']:.2f}"])
        print(f"stress {name}: steadyhand {rows[-1][1]}, VQF {rows[-1][4]}", flush=True)
    SUMMARY_LINES.append(f"Simulated stress suite: steadyhand within every bound in "
                         f"{sum(r[1] == 'within' for r in rows)} of {len(rows)} scenarios, VQF 9D in "
                         f"{sum(r[4] == 'within' for r in rows)}.")
    return ["## Stress suite (simulator, exact truth; steadyhand and VQF 9D on the same samples)", "",
            "Bounds (tests/common/stress_harness.hpp): inclination above 5° for at most 0.5 s and below 2° 2 s after "
            "a disturbance; heading ≤ 5° undisturbed, ≤ 10° during a magnetic disturbance or after a gap, within 3° "
            "10 s after a magnetic one. steadyhand: all three IMUs, 50/100/286/800 Hz, seeds 1-2; VQF: the palm IMU "
            "of the same runs (the float32 samples steadyhand saw; defaults, its sample time set to the nominal "
            "step). Figures are the worst case: inclination max / longest span above 5° / max after settling; "
            "heading max / max after recovery.", "",
            md_table(["scenario", "steadyhand", "incl.", "heading", "VQF 9D", "incl.", "heading"], rows), ""]


def vqf_on(x, rate):
    gyr = np.ascontiguousarray(x[:, 2:5]); acc = np.ascontiguousarray(x[:, 5:8]); mag = np.ascontiguousarray(x[:, 8:11])
    return vqf.VQF(1.0 / rate).updateBatch(gyr, acc, mag)["quat9D"]


def stress_score(x, q, o, rate):
    """The scorer of tests/common/stress_harness.hpp, sample by sample, for another filter."""
    t = x[:, 0]; dt = x[:, 1]; ref = x[:, 11:15]
    e = qmul(q / np.linalg.norm(q, axis=1)[:, None], ref * np.array([1, -1, -1, -1]))
    e *= np.where(e[:, :1] < 0, -1.0, 1.0)
    w, z = e[:, 0], e[:, 3]
    head = np.degrees(np.abs((2 * np.arctan2(z, w) + np.pi) % (2 * np.pi) - np.pi))
    incl = np.degrees(2 * np.arccos(np.clip(np.sqrt(w * w + z * z), -1, 1)))
    end = x[0, 15]  # the disturbance's end, as the native scorer took it
    r = {"incl": 0.0, "span": 0.0, "settle": 0.0, "head": 0.0, "hdist": 0.0, "hafter": 0.0}
    start, last_gap = -1.0, -1.0
    for k in range(len(t)):
        if dt[k] > 3.0 / rate:
            last_gap = t[k]
        if t[k] < 2.0:
            continue
        r["incl"] = max(r["incl"], incl[k])
        if incl[k] > 5.0:
            start = t[k] if start < 0 else start
            r["span"] = max(r["span"], t[k] - start)
        else:
            start = -1.0
        after_gap = last_gap >= 0 and t[k] < last_gap + 10.0
        if t[k] >= end + 2.0 and not (last_gap >= 0 and t[k] < last_gap + 2.0):
            r["settle"] = max(r["settle"], incl[k])
        if after_gap:
            r["hdist"] = max(r["hdist"], head[k]); continue
        if o["magnetic"] and o["t0_s"] <= t[k] < o["t1_s"]:
            r["hdist"] = max(r["hdist"], head[k])
        elif o["magnetic"] and t[k] >= o["t1_s"] + 10.0:
            r["hafter"] = max(r["hafter"], head[k])
        elif not (o["magnetic"] and t[k] >= o["t1_s"]):
            r["head"] = max(r["head"], head[k])
    r["within"] = (r["span"] <= 0.5 and r["settle"] <= 2.0 and r["head"] <= 5.0 and r["hdist"] <= 10.0
                   and r["hafter"] <= 3.0)
    return r


def md_table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join(" --- " for _ in header) + "|"]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--data", required=True)
    ap.add_argument("--native", required=True, help="output dir of steadyhand_bench_accuracy")
    ap.add_argument("--cost", required=True, help="Google Benchmark JSON files, comma separated")
    ap.add_argument("--results", required=True)
    ap.add_argument("--readme", required=True)
    ap.add_argument("--export", help="write trial 01's gyr/acc/mag as N x 9 float64 and exit")
    ap.add_argument("--skip-paper-check", action="store_true")
    ap.add_argument("--heldout", help="native output dirs of the fold runs: params chosen on A, on B (comma "
                                      "separated; folds and parameters in --folds)")
    ap.add_argument("--folds", help="folds.json of bench/accuracy/tune.py")
    ap.add_argument("--stress", help="steadyhand_bench_stress's JSON and its --export folder (comma separated)")
    ap.add_argument("--scale", help="markdown sections of the plain benchmarks (bench_scale, bench_yost, natnet_bench, bench_output; comma separated), appended")
    a = ap.parse_args()
    trials = json.load(open(os.path.join(a.data, "trials.json")))["trials"]
    names = sorted(f[:-4] for f in os.listdir(a.data) if f.endswith(".mat"))
    if a.export:
        m = scipy.io.loadmat(os.path.join(a.data, names[0] + ".mat"))
        np.hstack([m["imu_gyr"], m["imu_acc"], m["imu_mag"]]).astype("<f8").tofile(a.export)
        print(float(np.ravel(m["sampling_rate"])[0]))
        return 0
    native = json.load(open(os.path.join(a.native, "steadyhand.json")))
    filters = ["steadyhand PAPER", "steadyhand IMPROVED", "VQF 9D", "Fusion 9D"]
    res = {}
    paper_check = {}
    package_check = []
    for name in names:
        m = scipy.io.loadmat(os.path.join(a.data, name + ".mat"))
        gyr = np.ascontiguousarray(m["imu_gyr"], float); acc = np.ascontiguousarray(m["imu_acc"], float)
        mag = np.ascontiguousarray(m["imu_mag"], float); ref = np.asarray(m["opt_quat"], float)
        rate = float(np.ravel(m["sampling_rate"])[0]); mv = np.ravel(m["movement"]).astype(bool)
        valid = mv & np.all(np.isfinite(ref), axis=1) & (np.linalg.norm(np.nan_to_num(ref), axis=1) > 0.7)
        est = {}
        for mode, label in (("paper", filters[0]), ("improved", filters[1])):
            q = steadyhand.filter_orientation(gyr, acc, mag, rate_hz=rate, mode=mode, earth_frame="enu",
                                              invalid="skip")
            q = q[:, [3, 0, 1, 2]].astype(float)  # w x y z, as BROAD's truth
            q[np.all(q == 0, axis=1)] = (1.0, 0.0, 0.0, 0.0)  # the C++ path reads identity before init
            est[label] = q
            nat = native["trials"][name][mode]["total_deg"]
            mine = errors(q[valid], ref[valid])[0]
            package_check.append(abs(nat - mine))
            if abs(nat - mine) > 1e-3:
                print(f"package vs C++ path on {name} {mode}: C++ {nat:.4f} vs package {mine:.4f} deg",
                      file=sys.stderr)
                return 1
        est[filters[2]] = vqf.VQF(1.0 / rate).updateBatch(gyr, acc, mag)["quat9D"]
        est[filters[3]] = run_fusion(gyr, acc, mag, rate)
        res[name] = {f: errors(est[f][valid], ref[valid]) for f in filters}
        if not a.skip_paper_check:
            qp = paper_filter(gyr.astype(np.float32).astype(float).tolist(),
                              acc.astype(np.float32).astype(float).tolist(),
                              mag.astype(np.float32).astype(float).tolist(), 1.0 / rate, PAPER_DEFAULTS)
            py = errors(qp[valid], ref[valid])[0]
            d = errors(qp[valid], est[filters[0]][valid])[0]
            paper_check[name] = (py, res[name][filters[0]][0], d)
        print(name, "  ".join(f"{f}: {res[name][f][0]:.2f}" for f in filters), flush=True)
    heldout_text = heldout_section(a, names, res, filters) if a.heldout and a.folds else []
    stress_text = stress_section(a) if a.stress else []
    groups = {"undisturbed": [n for n in names if "undisturbed" in trials[n]["groups"]],
              "disturbed": [n for n in names if "disturbed" in trials[n]["groups"]], "all": names}
    cost, cost_items = {}, {}
    for path in a.cost.split(","):
        for b in json.load(open(path))["benchmarks"]:
            cost[b["name"]] = b["cpu_time"]  # ns (Google Benchmark default unit); CPU time: the machine may be shared
            if "items_per_second" in b:
                cost_items[b["name"]] = b["items_per_second"]
    per_sample = {filters[0]: cost.get("BM_filter_update/steadyhand_paper"),
                  filters[1]: cost.get("BM_filter_update/steadyhand_improved"),
                  filters[2]: cost.get("BM_vqf_9d"), filters[3]: cost.get("BM_fusion_9d")}
    fmt = lambda v: "—" if v is None else f"{v:.0f}"
    summary_rows = []
    for f in filters:
        row = [f]
        for g in ("undisturbed", "disturbed", "all"):
            row.append("%.2f / %.2f / %.2f" % tuple(np.mean([res[n][f][i] for n in groups[g]]) for i in range(3)))
        row.append(fmt(per_sample[f]))
        summary_rows.append(row)
    summary = md_table(["filter", f"undisturbed ({len(groups['undisturbed'])} trials)",
                        f"disturbed ({len(groups['disturbed'])} trials)", f"all ({len(names)})", "ns/sample"],
                       summary_rows)
    if per_sample[filters[1]] and per_sample[filters[2]]:
        SUMMARY_LINES.append(f"Cost per sample, IMPROVED / VQF's C++ core in this run: "
                             f"{per_sample[filters[1]] / per_sample[filters[2]]:.2f}× "
                             f"({per_sample[filters[1]]:.0f} / {per_sample[filters[2]]:.0f} ns).")
    summary_block = ("<!-- bench:summary:begin -->\nMean RMSE in degrees, total / heading / inclination, "
                     "over the shared BROAD trials; cost per sample natively (Google Benchmark).\n\n"
                     + summary + "\n\n" + "\n".join("- " + l for l in SUMMARY_LINES)
                     + ("\n" if SUMMARY_LINES else "") + "<!-- bench:summary:end -->")
    trial_rows = [[n, trials[n]["groups"][1]] + ["%.2f / %.2f / %.2f" % tuple(res[n][f]) for f in filters] for n in names]
    # The reads beside their goals (issue 16) and the two anchors of the same run.
    reads = [[k, fmt(cost.get(v)), goal] for k, v, goal in (
        ("sh_tracker_get_segment_pose, uncontended", "BM_segment_pose/writers:0/real_time", "≤ 50"),
        ("sh_tracker_get_segment_pose, 3 writer threads at 1 kHz", "BM_segment_pose/writers:3/real_time", "≤ 50"),
        ("sh_tracker_get_hand_pose (whole hand), uncontended", "BM_hand_pose/writers:0/real_time", "≤ 300"),
        ("sh_tracker_get_hand_pose (whole hand), 3 writer threads at 1 kHz", "BM_hand_pose/writers:3/real_time",
         "≤ 300"),
        ("sh_tracker_get_hand_pose_in_mode (PAPER, every mode running), uncontended",
         "BM_hand_pose_in_mode/writers:0/real_time", ""),
        ("sh_tracker_get_hand_pose_in_mode (PAPER, every mode running), 3 writer threads at 1 kHz",
         "BM_hand_pose_in_mode/writers:3/real_time", ""),
        ("sh_tracker_get_hand_truth (26 segments, one solve)", "BM_hand_truth/real_time", ""),
        ("26 sh_tracker_get_segment_truth calls (a solve each)", "BM_segment_truth_whole_hand/real_time", ""),
        ("anchor: memcpy of an sh_hand_pose", "BM_anchor_memcpy_hand_pose", ""),
        ("anchor: bare seqlock read of an sh_hand_pose", "BM_anchor_seqlock_hand_pose", ""))]
    # Per sample, one call each against N samples per call (ns from items per second).
    def per_item(name):
        b = cost_items.get(name)
        return "%.0f" % (1e9 / b) if b else "—"
    updates = [[m, per_item(f"BM_filter_update/steadyhand_{m.lower()}"),
                per_item(f"BM_filter_update_batch/steadyhand_{m.lower()}")] for m in ("PAPER", "IMPROVED")]
    sim = native.get("sim", {})
    sim_rows = []
    for case, segs in sim.items():
        for seg, modes in segs.items():
            sim_rows.append([case, seg] + ["%.2f / %.2f / %.2f" % (modes[m]["total_deg"], modes[m]["heading_deg"],
                                                                    modes[m]["inclination_deg"]) for m in ("paper", "improved")])
    text = ["# Benchmark results", "",
            "Generated by `bash tools/bench.sh` (do not edit by hand). One run: steadyhand through the public C API "
            "(`sh_filter_*`, earth frame ENU, library defaults, one parameter set for every trial), VQF 9D "
            f"(PyPI `vqf` {version('vqf')}, defaults) and x-io Fusion 9D "
            f"(PyPI `imufusion` {version('imufusion')}, ENU, gain 0.5, rejection 10°, timeout 5 s). "
            "Metric: BROAD's (docs/filter.md).", "",
            "## Summary", "", summary_block, "",
            "## Per trial (RMSE in degrees: total / heading / inclination)", "",
            md_table(["trial", "group"] + filters, trial_rows), "",
            "## Pose reads (ns per call, Google Benchmark, CPU time)", "",
            md_table(["read", "ns", "goal"], reads), "",
            "## Filter updates, one sample per call and 1024 per call (ns per sample)", "",
            md_table(["mode", "sh_filter_update", "sh_filter_update_batch (orientations out)"], updates), "",
            "## Simulator (exact truth, 100 Hz, RMSE after 3 s, total / heading / inclination)", "",
            md_table(["scenario", "segment", "steadyhand PAPER", "steadyhand IMPROVED"], sim_rows), ""]
    text += heldout_text + stress_text
    text += ["## The Python package against the C++ path", "",
             f"steadyhand's figures above come from the Python package (`steadyhand.filter_orientation`, "
             f"the native batch path through ctypes). On each of the {len(package_check)} trial × mode runs "
             f"its total RMSE equals the C++ path's (`steadyhand_bench_accuracy`, one `sh_filter_update` "
             f"per sample): largest difference {max(package_check):.2e}°.", ""]
    if paper_check:
        worst = max(v[2] for v in paper_check.values())
        text += ["## Independent paper implementation", "",
                 "A double-precision Python implementation of Eqs. 2–16 written in `bench/accuracy/broad_bench.py` "
                 "(not a binding of the library) against the native PAPER run. `difference` is the RMSE of the "
                 f"angle between the two estimates; target ≤ 0.05°. Worst: {worst:.3f}° "
                 f"({'met' if worst <= 0.05 else 'NOT met'}).", "",
                 md_table(["trial", "Python total RMSE", "native total RMSE", "difference"],
                          [[n, f"{v[0]:.2f}", f"{v[1]:.2f}", f"{v[2]:.3f}"] for n, v in paper_check.items()]), ""]
    for path in (a.scale.split(",") if a.scale else []):
        text += [open(path, encoding="utf-8").read().rstrip("\n"), ""]
    open(a.results, "w").write("\n".join(text))
    readme = open(a.readme).read()
    b, e = "<!-- bench:summary:begin -->", "<!-- bench:summary:end -->"
    if b in readme and e in readme:
        readme = readme[:readme.index(b)] + summary_block + readme[readme.index(e) + len(e):]
        open(a.readme, "w").write(readme)
    print(summary)
    if paper_check:
        print("independent paper implementation vs native, worst difference %.3f deg" % max(v[2] for v in paper_check.values()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
