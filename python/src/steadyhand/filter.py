"""The orientation filter on arrays: ``filter_orientation`` for whole recordings (the native
batch path, sh_filter_update_batch) and ``Filter`` for sample-by-sample use."""
from __future__ import annotations

import ctypes
from typing import Any, Dict, List, Optional

import numpy as np

from . import _native as n

#: Quaternion component order of every array this package returns.
QUATERNION_ORDER = ("x", "y", "z", "w")


def _params(mode: str, earth_frame: str, overrides: Dict[str, Any]) -> n.FilterParams:
    p = n.FilterParams()
    n.check(n.lib.sh_filter_params_init_sized(ctypes.byref(p), ctypes.sizeof(p)),
            "sh_filter_params_init_sized")
    if mode not in n.FILTER_MODES:
        raise ValueError(f"mode {mode!r}: expected one of {sorted(n.FILTER_MODES)}")
    if earth_frame not in n.CONVENTIONS:
        raise ValueError(f"earth_frame {earth_frame!r}: expected one of {sorted(n.CONVENTIONS)}")
    p.mode = n.FILTER_MODES[mode]
    p.earth_frame = n.CONVENTIONS[earth_frame]
    names = {f[0] for f in n.FilterParams._fields_} - {"struct_size", "mode", "earth_frame"}
    for key, value in overrides.items():
        if key not in names:
            raise TypeError(f"unknown filter parameter {key!r} (known: {', '.join(sorted(names))})")
        if key == "bias_average":
            if value not in n.BIAS_AVERAGES:
                raise ValueError(f"bias_average {value!r}: expected one of {sorted(n.BIAS_AVERAGES)}")
            value = n.BIAS_AVERAGES[value]
        setattr(p, key, value)
    return p


def _params_dict(p: n.FilterParams) -> Dict[str, Any]:
    modes = {v: k for k, v in n.FILTER_MODES.items()}
    frames = {v: k for k, v in n.CONVENTIONS.items()}
    averages = {v: k for k, v in n.BIAS_AVERAGES.items()}
    out: Dict[str, Any] = {}
    for name, _ in n.FilterParams._fields_:
        if name == "struct_size":
            continue
        v = getattr(p, name)
        if name == "mode":
            v = modes[v]
        elif name == "earth_frame":
            v = frames[v]
        elif name == "bias_average":
            v = averages[v]
        out[name] = v
    return out


def _vectors(a: Any, name: str, count: Optional[int]) -> np.ndarray:
    arr = np.ascontiguousarray(a, dtype=np.float32)
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise ValueError(f"{name}: expected an (N, 3) array, got shape {arr.shape}")
    if count is not None and arr.shape[0] != count:
        raise ValueError(f"{name}: {arr.shape[0]} samples, expected {count}")
    return arr


def _ptr(a: Optional[np.ndarray]) -> Optional[int]:
    return None if a is None else a.ctypes.data


class Filter:
    """One orientation filter (sh_filter), fed sample by sample or in arrays.

    ``Filter(mode="improved", earth_frame="enu", **params)``: every field of sh_filter_params
    can be given by name (docs/filter.md: units in the names). Not for use by two threads at
    once.
    """

    def __init__(self, mode: str = "improved", earth_frame: str = "enu", **params: Any):
        self._handle = ctypes.c_void_p()
        p = _params(mode, earth_frame, params)
        n.check(n.lib.sh_filter_create(ctypes.byref(p), ctypes.byref(self._handle)),
                "sh_filter_create")

    def close(self) -> None:
        """Frees the native filter (also done when the object is collected)."""
        if self._handle:
            n.lib.sh_filter_destroy(self._handle)
            self._handle = ctypes.c_void_p()

    def __del__(self) -> None:
        self.close()

    def __enter__(self) -> "Filter":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def _h(self) -> ctypes.c_void_p:
        if not self._handle:
            raise ValueError("the filter is closed")
        return self._handle

    def update(self, gyr_rad_s: Any, acc_m_s2: Any, mag_uT: Any = None, *, dt_s: float) -> None:
        """Feeds one sample: 3 floats each (rad/s, m/s^2 specific force, uT or None), the time
        since the previous sample in seconds."""
        g = (ctypes.c_float * 3)(*np.asarray(gyr_rad_s, dtype=np.float32).reshape(3))
        a = (ctypes.c_float * 3)(*np.asarray(acc_m_s2, dtype=np.float32).reshape(3))
        m = None if mag_uT is None else (ctypes.c_float * 3)(*np.asarray(mag_uT, np.float32).reshape(3))
        n.check(n.lib.sh_filter_update(self._h(), g, a, m, float(dt_s)), "sh_filter_update")

    def update_batch(self, gyr_rad_s: Any, acc_m_s2: Any, mag_uT: Any = None, *,
                     dt_s: Any = None, rate_hz: Optional[float] = None,
                     invalid: str = "raise") -> np.ndarray:
        """Feeds N samples (arrays (N, 3)); returns the (N, 4) orientations after each, x y z w,
        rows of zeros while the filter has not initialised. Give the time steps as ``dt_s``
        (N seconds, the first from the previous sample) or a fixed ``rate_hz``.

        A sample the library refuses (a non-finite value, a time step out of range): with
        ``invalid="raise"`` a SteadyhandError naming it (the samples before it stay applied);
        with ``invalid="skip"`` it is left out, as the per-sample path ignores it, and its row
        repeats the orientation before it. ``skipped`` then holds their indices."""
        g = _vectors(gyr_rad_s, "gyr_rad_s", None)
        count = g.shape[0]
        a = _vectors(acc_m_s2, "acc_m_s2", count)
        m = None if mag_uT is None else _vectors(mag_uT, "mag_uT", count)
        if (dt_s is None) == (rate_hz is None):
            raise ValueError("give exactly one of dt_s and rate_hz")
        dt = None
        fixed = 0.0
        if dt_s is not None:
            dt = np.ascontiguousarray(dt_s, dtype=np.float64)
            if dt.shape != (count,):
                raise ValueError(f"dt_s: expected {count} steps, got shape {dt.shape}")
        else:
            fixed = 1.0 / float(rate_hz)
        if invalid not in ("raise", "skip"):
            raise ValueError(f"invalid {invalid!r}: expected 'raise' or 'skip'")
        out = np.zeros((count, 4), dtype=np.float32)
        self.skipped: List[int] = []
        start = 0
        while start < count:
            done = ctypes.c_uint32(0)
            sub = lambda x: None if x is None else x[start:]  # noqa: E731
            r = n.lib.sh_filter_update_batch(self._h(), count - start, _ptr(sub(g)), _ptr(sub(a)),
                                             _ptr(sub(m)), _ptr(sub(dt)), fixed,
                                             out[start:].ctypes.data, ctypes.byref(done))
            if r >= 0 or invalid == "raise":
                n.check(r, "sh_filter_update_batch")
                break
            bad = start + done.value  # refused: left out, the orientation before it repeated
            self.skipped.append(bad)
            if bad > 0:
                out[bad] = out[bad - 1]
            start = bad + 1
        return out

    @property
    def orientation(self) -> Optional[np.ndarray]:
        """The current orientation (4,) x y z w (sensor -> earth frame), None before it has
        initialised."""
        q = n.Quat()
        r = n.lib.sh_filter_get_orientation(self._h(), ctypes.byref(q))
        if r == n.SH_ERROR_NOT_READY:
            return None
        n.check(r, "sh_filter_get_orientation")
        return np.array([q.x, q.y, q.z, q.w], dtype=np.float32)

    @property
    def params(self) -> Dict[str, Any]:
        """The filter's parameters by name (mode, earth_frame, bias_average as names)."""
        p = n.FilterParams()
        p.struct_size = ctypes.sizeof(p)
        n.check(n.lib.sh_filter_get_params(self._h(), ctypes.byref(p)), "sh_filter_get_params")
        return _params_dict(p)

    @params.setter
    def params(self, values: Dict[str, Any]) -> None:
        current = self.params
        current.update(values)
        mode = current.pop("mode")
        frame = current.pop("earth_frame")
        p = _params(mode, frame, current)
        n.check(n.lib.sh_filter_set_params(self._h(), ctypes.byref(p)), "sh_filter_set_params")

    @property
    def state(self) -> Dict[str, Any]:
        """The filter's internals after the last update (sh_filter_state): flags, samples,
        orientation, bias in rad/s, stillness, correction angles in rad, references."""
        s = n.FilterState()
        s.struct_size = ctypes.sizeof(s)
        n.check(n.lib.sh_filter_get_state(self._h(), ctypes.byref(s)), "sh_filter_get_state")
        q = lambda v: np.array([v.x, v.y, v.z, v.w], dtype=np.float32)  # noqa: E731
        v3 = lambda v: np.array([v.x, v.y, v.z], dtype=np.float32)  # noqa: E731
        return {
            "initialised": bool(s.flags & 1), "still": bool(s.flags & 2),
            "bias_valid": bool(s.flags & 4), "samples": int(s.samples),
            "orientation": q(s.orientation), "orientation_gyro": q(s.orientation_gyro),
            "gyro_bias_rad_s": v3(s.gyro_bias_rad_s), "stillness_alpha": float(s.stillness_alpha),
            "correction_gravity_rad": float(s.correction_gravity_rad),
            "correction_mag_rad": float(s.correction_mag_rad),
            "gravity_ref_m_s2": v3(s.gravity_ref_m_s2), "mag_ref_uT": v3(s.mag_ref_uT),
        }

    def reset(self) -> None:
        """Forgets orientation, bias and references; parameters stay."""
        n.check(n.lib.sh_filter_reset(self._h()), "sh_filter_reset")

    def __repr__(self) -> str:
        if not self._handle:
            return "<steadyhand.Filter closed>"
        p = self.params
        s = self.state
        return (f"<steadyhand.Filter mode={p['mode']} earth_frame={p['earth_frame']} "
                f"samples={s['samples']} initialised={s['initialised']}>")


def filter_orientation(gyr_rad_s: Any, acc_m_s2: Any, mag_uT: Any = None, *,
                       rate_hz: Optional[float] = None, t_s: Any = None, mode: str = "improved",
                       earth_frame: str = "enu", invalid: str = "raise",
                       **params: Any) -> np.ndarray:
    """Filters a whole recording of one IMU and returns its orientation after every sample.

    gyr_rad_s, acc_m_s2, mag_uT: (N, 3) arrays in one right-handed sensor frame — rad/s,
    m/s^2 (specific force: +g up at rest), uT (None: no magnetometer, no heading correction).
    They are converted to float32, as the library filters them. Timing: ``rate_hz`` (a fixed
    rate) or ``t_s`` (N sample times in seconds; the first step is taken equal to the second).
    mode: "off", "paper" or "improved"; earth_frame: "enu", "yup" or "unity"; any other
    sh_filter_params field by name (docs/filter.md).

    Returns (N, 4) float32 quaternions x, y, z, w (sensor -> earth frame); rows before the
    filter has initialised are all zeros. Bit for bit what the C API's per-sample path gives.
    ``invalid``: "raise" (default) on a sample the library refuses, or "skip" it (its row
    repeats the one before, as the per-sample path leaves the filter unchanged).
    """
    dt = None
    if t_s is not None:
        t = np.asarray(t_s, dtype=np.float64)
        if t.ndim != 1 or t.shape[0] < 2:
            raise ValueError("t_s: expected N >= 2 sample times")
        dt = np.diff(t, prepend=t[0] - (t[1] - t[0]))
    with Filter(mode=mode, earth_frame=earth_frame, **params) as f:
        return f.update_batch(gyr_rad_s, acc_m_s2, mag_uT, dt_s=dt, rate_hz=rate_hz,
                              invalid=invalid)
