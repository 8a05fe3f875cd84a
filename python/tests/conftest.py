"""Shared fixtures: synthetic IMU motion with a known truth, and the C++ reference program."""
import os
import struct
import subprocess

import numpy as np
import pytest


def rotation_matrices(angles):
    """Rotation matrices about changing axes: a smooth 'hand' motion (N, 3, 3)."""
    out = np.empty((len(angles), 3, 3))
    for k, (ax, ay, az) in enumerate(angles):
        cx, sx, cy, sy, cz, sz = np.cos(ax), np.sin(ax), np.cos(ay), np.sin(ay), np.cos(az), np.sin(az)
        rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
        ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
        rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
        out[k] = rz @ ry @ rx
    return out


@pytest.fixture(scope="session")
def motion():
    """10 s at 100 Hz: 3 s still, then turning about every axis; gyro with a bias and noise,
    specific force and field rotated into the sensor frame (ENU earth: g up, field north and
    down). Returns dict(gyr, acc, mag, dt, t) as float64 arrays."""
    rng = np.random.default_rng(20261224)
    rate = 100.0
    n = 1000
    t = np.arange(n) / rate
    moving = np.clip((t - 3.0) / 0.5, 0, 1)
    angles = np.stack([0.6 * np.sin(0.7 * t) * moving, 0.4 * np.sin(1.1 * t + 0.3) * moving,
                       1.2 * np.sin(0.5 * t + 1.0) * moving], axis=1)
    R = rotation_matrices(angles)  # sensor -> ENU
    dR = np.einsum("kji,kjl->kil", R[:-1], R[1:])  # R_k^T R_{k+1}
    w = np.zeros((n, 3))
    for k in range(n - 1):
        c = np.clip((np.trace(dR[k]) - 1) / 2, -1, 1)
        ang = np.arccos(c)
        v = np.array([dR[k][2, 1] - dR[k][1, 2], dR[k][0, 2] - dR[k][2, 0], dR[k][1, 0] - dR[k][0, 1]])
        w[k + 1] = (v / (2 * np.sin(ang)) * ang * rate) if ang > 1e-12 else 0.5 * v * rate
    g_enu = np.array([0, 0, 9.81])
    m_enu = np.array([0, 20.0, -40.0])
    acc = np.einsum("kji,j->ki", R, g_enu) + rng.normal(0, 0.02, (n, 3))
    mag = np.einsum("kji,j->ki", R, m_enu) + rng.normal(0, 0.3, (n, 3))
    gyr = w + np.radians([0.5, -1.0, 1.5]) + rng.normal(0, 0.003, (n, 3))
    dt = np.full(n, 1.0 / rate)
    return {"gyr": gyr, "acc": acc, "mag": mag, "dt": dt, "t": t, "rate": rate, "R": R}


@pytest.fixture(scope="session")
def reference(tmp_path_factory):
    """Runs the C++ reference program (per-sample C API) on (gyr, acc, mag, dt): (N, 4)."""
    exe = os.environ.get("STEADYHAND_FILTER_REFERENCE")
    if not exe:
        pytest.fail("STEADYHAND_FILTER_REFERENCE is not set (run through CTest)")

    def run(gyr, acc, mag, dt, mode):
        d = tmp_path_factory.mktemp("ref")
        n = len(gyr)
        rows = np.concatenate([gyr, acc, mag if mag is not None else np.zeros((n, 3)),
                               dt[:, None]], axis=1).astype("<f8")
        with open(d / "in.bin", "wb") as f:
            f.write(struct.pack("<III", n, 1 if mag is not None else 0, mode))
            f.write(rows.tobytes())
        subprocess.run([exe, str(d / "in.bin"), str(d / "out.bin")], check=True)
        return np.fromfile(d / "out.bin", dtype="<f4").reshape(n, 4)

    return run
