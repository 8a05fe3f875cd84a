"""read_recording: raw samples per channel as arrays and DataFrames, metadata, the offline
replay's poses and events, and damaged, truncated and foreign files."""
import time

import numpy as np
import pytest

import steadyhand


def record(path, uri="sim:?motion=flex&realtime=0&duration_s=3&rate_hz=100", metadata=None):
    t = steadyhand.Tracker([uri])
    t.start_recording(str(path), metadata)
    t.start()
    deadline = time.time() + 30
    while not any(e.type == "source_finished" for e in t.events()) and time.time() < deadline:
        time.sleep(0.02)
    t.stop_recording()
    t.close()
    return path


@pytest.fixture(scope="module")
def session(tmp_path_factory):
    return record(tmp_path_factory.mktemp("rec") / "s.shrec", metadata='{"subject": "S01"}')


def test_channels_samples_and_metadata(session):
    r = steadyhand.read_recording(str(session))
    assert r.complete and r.damage == [] and r.malformed_samples == 0
    assert [c.kind for c in r.channels] == ["imu", "imu", "imu", "position"]
    assert [c.segment for c in r.channels] == ["palm", "index_proximal", "index_intermediate", "wrist"]
    assert r.metadata["metadata"] == {"subject": "S01"}
    palm = r.imu(("right", "palm"))
    assert 295 <= len(palm) <= 301  # 3 s at 100 Hz
    assert np.all(np.diff(palm["time_ns"]) > 0)
    assert np.allclose(np.diff(palm["time_ns"]), 1e7, rtol=0.01)
    g = np.linalg.norm(palm["accel_m_s2"], axis=1)
    assert np.all((g > 5) & (g < 15))
    assert np.all(palm["flags"] & steadyhand.recording.HAS_MAG)
    assert np.all(palm["flags"] & steadyhand.recording.HAS_TRUTH)  # the simulator's truth
    assert np.allclose(np.linalg.norm(palm["truth"], axis=1), 1, atol=1e-5)
    wrist = r.positions(r.channels[3].id)
    assert len(wrist) > 100 and np.all(wrist["flags"] & steadyhand.recording.TRACKED)
    assert r.imu(r.channels[0].name)["time_ns"][0] == palm["time_ns"][0]
    with pytest.raises(KeyError, match="IMU channel"):
        r.positions(r.channels[0].id)
    with pytest.raises(KeyError, match="no channel"):
        r.imu("imu9")
    assert "complete=True" in repr(r) and "imu_samples=" in repr(r)


def test_dataframes(session):
    df = steadyhand.read_recording(str(session)).dataframe(("right", "index_proximal"))
    assert {"time_ns", "gyro_rad_s_x", "gyro_rad_s_z", "accel_m_s2_y", "mag_uT_x", "truth_w",
            "flags"} <= set(df.columns)
    assert len(df) > 290 and df["time_ns"].is_monotonic_increasing


def test_the_offline_replay_is_deterministic_and_sees_every_sample(session):
    r = steadyhand.read_recording(str(session))
    total = sum(len(r.imu(c.id)) for c in r.channels if c.kind == "imu") + \
        sum(len(r.positions(c.id)) for c in r.channels if c.kind != "imu")

    def run():
        steps, flex, events = 0, [], []
        for hands, evs in r.replay():
            steps += 1
            if "right" in hands:
                flex.append(hands["right"].index_flexion_rad)
            events += [e.type for e in evs]
        return steps, np.array(flex), events

    a, b = run(), run()
    assert a[0] == total  # one step per recorded sample
    assert np.array_equal(a[1], b[1]) and a[2] == b[2]
    assert "flex_begin" in a[2] and "source_connected" in a[2]
    # Re-filtered without correction: another result from the same samples.
    off = [h["right"].orientations[0] for h, _ in r.replay(mode="off") if "right" in h]
    imp = [h["right"].orientations[0] for h, _ in r.replay() if "right" in h]
    assert len(off) == len(imp) and not np.allclose(off[-1], imp[-1], atol=1e-4)


def test_damage_is_skipped_and_reported_like_the_c_reader(session, tmp_path):
    data = bytearray(open(session, "rb").read())
    clean = steadyhand.read_recording(str(session))
    n_clean = sum(len(clean.imu(c.id)) for c in clean.channels if c.kind == "imu")
    # Corrupt one byte in the middle: that record is skipped, the rest read.
    mid = len(data) // 2
    damaged = bytearray(data)
    damaged[mid] ^= 0xFF
    p = tmp_path / "damaged.shrec"
    p.write_bytes(bytes(damaged))
    r = steadyhand.read_recording(str(p))
    assert len(r.damage) == 1 and r.damage[0].offset <= mid < r.damage[0].offset + r.damage[0].length
    assert not r.damage[0].at_end and r.complete
    n = sum(len(r.imu(c.id)) for c in r.channels if c.kind == "imu")
    assert n_clean - 1 <= n < n_clean + 1 and n >= n_clean - 1
    # Cut off by a crash: the tail is reported at the end, everything before it is there.
    p2 = tmp_path / "cut.shrec"
    p2.write_bytes(bytes(data[:len(data) - 30]))
    r2 = steadyhand.read_recording(str(p2))
    assert r2.damage and r2.damage[-1].at_end and not r2.complete
    assert sum(len(r2.imu(c.id)) for c in r2.channels if c.kind == "imu") >= n_clean - 1


def test_foreign_and_missing_files_are_clear_errors(tmp_path):
    p = tmp_path / "not.shrec"
    p.write_bytes(b"hello, this is not a recording at all")
    with pytest.raises(steadyhand.SteadyhandError) as e:
        steadyhand.read_recording(str(p))
    assert e.value.name == "SH_ERROR_FORMAT"
    with pytest.raises(steadyhand.SteadyhandError) as e:
        steadyhand.read_recording(str(tmp_path / "missing.shrec"))
    assert e.value.name == "SH_ERROR_IO" and "missing.shrec" in str(e.value)
