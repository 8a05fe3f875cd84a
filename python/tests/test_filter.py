"""filter_orientation and Filter against a C++ program run on the same inputs (the per-sample
C API path, with the same float32 conversion), and their behaviour a user relies on."""
import numpy as np
import pytest

import steadyhand
from steadyhand import _native


MODES = {"off": 0, "paper": 1, "improved": 2}


@pytest.mark.parametrize("mode", ["off", "paper", "improved"])
def test_batch_equals_the_cpp_per_sample_path_bit_for_bit(motion, reference, mode):
    want = reference(motion["gyr"], motion["acc"], motion["mag"], motion["dt"], MODES[mode])
    got = steadyhand.filter_orientation(motion["gyr"], motion["acc"], motion["mag"],
                                        rate_hz=motion["rate"], mode=mode)
    assert got.shape == (len(motion["gyr"]), 4) and got.dtype == np.float32
    assert np.array_equal(got, want)
    assert np.count_nonzero(np.all(got == 0, axis=1)) < 100  # initialises within a second


def test_without_magnetometer_and_with_sample_times(motion, reference):
    want = reference(motion["gyr"], motion["acc"], None, motion["dt"], MODES["improved"])
    got = steadyhand.filter_orientation(motion["gyr"], motion["acc"], None, t_s=motion["t"])
    assert np.array_equal(got, want)


def test_float64_inputs_are_converted_to_float32_like_the_library(motion):
    a = steadyhand.filter_orientation(motion["gyr"], motion["acc"], motion["mag"], rate_hz=100)
    b = steadyhand.filter_orientation(motion["gyr"].astype(np.float32), motion["acc"].astype(np.float32),
                                      motion["mag"].astype(np.float32), rate_hz=100)
    assert np.array_equal(a, b)


def angle_error_deg(q, R):
    """Angle between the filter's (x y z w, sensor -> ENU) and the truth's rotation."""
    x, y, z, w = q.T.astype(np.float64)
    M = np.stack([np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
                  np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
                  np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1)], -2)
    c = (np.einsum("kij,kij->k", M, R) - 1) / 2
    return np.degrees(np.arccos(np.clip(c, -1, 1)))


def test_correction_holds_where_integration_drifts(motion):
    off = steadyhand.filter_orientation(motion["gyr"], motion["acc"], motion["mag"], rate_hz=100, mode="off")
    imp = steadyhand.filter_orientation(motion["gyr"], motion["acc"], motion["mag"], rate_hz=100)
    e_off = angle_error_deg(off[-100:], motion["R"][-100:])
    e_imp = angle_error_deg(imp[-100:], motion["R"][-100:])
    # A 1.9 deg/s bias uncorrected for 10 s: several degrees; corrected: about one.
    assert e_off.mean() > 5.0
    assert e_imp.mean() < 0.5 * e_off.mean()


def test_filter_object_sample_by_sample_equals_batch(motion):
    batch = steadyhand.filter_orientation(motion["gyr"], motion["acc"], motion["mag"], rate_hz=100,
                                          mode="paper", bias_window_s=0.5)
    with steadyhand.Filter(mode="paper", bias_window_s=0.5) as f:
        assert f.orientation is None
        for k in range(200):
            f.update(motion["gyr"][k], motion["acc"][k], motion["mag"][k], dt_s=0.01)
        assert np.array_equal(f.orientation, batch[199])
        rest = f.update_batch(motion["gyr"][200:], motion["acc"][200:], motion["mag"][200:], rate_hz=100)
        assert np.array_equal(rest, batch[200:])
        s = f.state
        assert s["samples"] == len(batch) and s["initialised"]
        assert f.params["bias_window_s"] == 0.5 and f.params["mode"] == "paper"
        assert "mode=paper" in repr(f) and "samples=1000" in repr(f)
        f.reset()
        assert f.orientation is None and f.state["samples"] == 0
        f.params = {"mode": "improved"}
        assert f.params["mode"] == "improved"


def test_bad_input_is_a_clear_error(motion):
    g, a = motion["gyr"], motion["acc"]
    with pytest.raises(ValueError, match=r"\(N, 3\)"):
        steadyhand.filter_orientation(g[:, :2], a, rate_hz=100)
    with pytest.raises(ValueError, match="samples"):
        steadyhand.filter_orientation(g, a[:10], rate_hz=100)
    with pytest.raises(ValueError, match="exactly one"):
        steadyhand.filter_orientation(g, a)
    with pytest.raises(TypeError, match="unknown filter parameter 'colour'"):
        steadyhand.filter_orientation(g, a, rate_hz=100, colour=1)
    with pytest.raises(ValueError, match="mode"):
        steadyhand.filter_orientation(g, a, rate_hz=100, mode="kalman")
    # The library's own checks come back with its code and message.
    with pytest.raises(steadyhand.SteadyhandError) as e:
        steadyhand.filter_orientation(g, a, rate_hz=100, bias_window_s=-1.0)
    assert e.value.name == "SH_ERROR_INVALID_ARGUMENT" and e.value.code == -1
    assert "bias_window_s" in str(e.value)
    bad = g.copy()
    bad[5, 0] = np.nan
    with pytest.raises(steadyhand.SteadyhandError, match="5"):
        steadyhand.filter_orientation(bad, a, rate_hz=100)
    with pytest.raises(steadyhand.SteadyhandError, match="SH_ERROR_INVALID_ARGUMENT"):
        steadyhand.filter_orientation(g, a, rate_hz=0.5)  # a 2 s step is out of range


def test_refused_samples_can_be_skipped_like_the_per_sample_path(motion):
    g = motion["gyr"].copy()
    g[[150, 600], 1] = np.nan
    with steadyhand.Filter() as f:
        got = f.update_batch(g, motion["acc"], motion["mag"], rate_hz=100, invalid="skip")
        assert f.skipped == [150, 600]
    with steadyhand.Filter() as f:
        rows = []
        for k in range(len(g)):
            try:
                f.update(g[k], motion["acc"][k], motion["mag"][k], dt_s=0.01)
            except steadyhand.SteadyhandError:
                pass  # the library ignores the sample
            q = f.orientation
            rows.append(q if q is not None else np.zeros(4, np.float32))
    assert np.array_equal(got, np.array(rows))
