"""Filters one BROAD trial with steadyhand (PAPER and IMPROVED) and with VQF, and plots each
filter's orientation error against the optical truth over time to a PNG.

    pip install ./python vqf scipy matplotlib
    python python/examples/broad_vs_vqf.py [BROAD_DIR] [--trial NAME] [-o error.png]

BROAD_DIR defaults to ../shared/data/broad beside the repository (the BROAD dataset is not
part of the repository). Without it, the example says so and exits 0.
"""
import argparse
import os
import sys

import numpy as np

import steadyhand


def angle_deg(q_est_wxyz, q_ref_wxyz):
    """Angle of q_est * conj(q_ref), degrees."""
    w1, x1, y1, z1 = q_est_wxyz.T
    w2, x2, y2, z2 = q_ref_wxyz.T
    w = w1 * w2 + x1 * x2 + y1 * y2 + z1 * z2
    return np.degrees(2 * np.arccos(np.clip(np.abs(w), 0, 1)))


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    default = os.path.normpath(os.path.join(here, "..", "..", "..", "shared", "data", "broad"))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("data", nargs="?", default=default)
    ap.add_argument("--trial", help="trial name (default: the first)")
    ap.add_argument("-o", "--out", default="broad_error.png")
    a = ap.parse_args()
    if not os.path.isdir(a.data):
        print(f"skipped: no BROAD data at {a.data} (pass its folder)")
        return 0
    import scipy.io
    import vqf
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = sorted(f[:-4] for f in os.listdir(a.data) if f.endswith(".mat"))
    name = a.trial or names[0]
    m = scipy.io.loadmat(os.path.join(a.data, name + ".mat"))
    gyr, acc, mag = (np.ascontiguousarray(m[k], float) for k in ("imu_gyr", "imu_acc", "imu_mag"))
    ref = np.asarray(m["opt_quat"], float)  # w x y z
    rate = float(np.ravel(m["sampling_rate"])[0])
    t = np.arange(len(gyr)) / rate
    valid = np.all(np.isfinite(ref), axis=1)

    curves = {}
    for mode in ("paper", "improved"):
        q = steadyhand.filter_orientation(gyr, acc, mag, rate_hz=rate, mode=mode, invalid="skip")
        curves[f"steadyhand {mode.upper()}"] = q[:, [3, 0, 1, 2]]
    curves["VQF 9D"] = vqf.VQF(1.0 / rate).updateBatch(gyr, acc, mag)["quat9D"]

    fig, ax = plt.subplots(figsize=(10, 4))
    for label, q in curves.items():
        e = np.full(len(q), np.nan)
        known = valid & np.any(q != 0, axis=1)  # steadyhand: rows of zeros before it initialises
        e[known] = angle_deg(q[known], ref[known])
        ax.plot(t, e, label=f"{label} (median {np.nanmedian(e):.1f}°)", linewidth=0.8)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("orientation error vs optical truth (°)")
    ax.set_title(f"BROAD trial {name}: {len(gyr)} samples at {rate:.0f} Hz")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)
    print(f"wrote {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
