"""Tracker: live hands from the simulator as arrays, events, errors with the library's code,
reads from several threads, stepped replay of a recording."""
import threading
import time

import numpy as np
import pytest

import steadyhand


def test_hand_pose_arrays_from_the_simulated_glove():
    with steadyhand.Tracker(["sim:?motion=flex"]) as t:
        time.sleep(0.5)
        h = t.hand_pose("right")
        assert h.positions.shape == (26, 3) and h.positions.dtype == np.float32
        assert h.orientations.shape == (26, 4) and h.flags.shape == (26,)
        assert h.active and h.time_ns > 0
        assert np.all(h.flags & steadyhand.POSE_FLAGS["orientation_valid"])
        assert np.allclose(np.linalg.norm(h.orientations, axis=1), 1.0, atol=1e-5)
        # The same numbers as a segment read.
        p, q, flags, ts = t.segment_pose("right", "wrist")
        wrist = steadyhand.SEGMENTS.index("wrist")
        assert abs(p[1] - h.positions[wrist][1]) < 0.05
        assert not t.hand_pose("left").active
        kinds = [c["kind"] for c in t.channels()]
        assert kinds == ["imu", "imu", "imu", "position"]
        assert t.source_status(t.sources[0])["state"] == "connected"
        assert "running=True" in repr(t)
    assert not t.running


def test_events_iterate_and_carry_flexions():
    with steadyhand.Tracker(["sim:?motion=flex&realtime=0&duration_s=8"]) as t:
        deadline = time.time() + 20
        seen = []
        while time.time() < deadline:
            seen += list(t.events())
            if any(e.type == "source_finished" for e in seen):
                break
            time.sleep(0.05)
        types = [e.type for e in seen]
        assert "channel_added" in types and "source_finished" in types
        flexes = [e for e in seen if e.type == "flex_begin"]
        assert flexes and all(e.value > 0 for e in flexes)
        assert [e.sequence for e in seen] == sorted(e.sequence for e in seen)


def test_errors_carry_the_librarys_code_and_message():
    t = steadyhand.Tracker()
    with pytest.raises(steadyhand.SteadyhandError) as e:
        t.add_source("sim:?colour=red")
    assert e.value.name == "SH_ERROR_URI" and e.value.code == -12 and "colour" in str(e.value)
    with pytest.raises(steadyhand.SteadyhandError) as e:
        t.add_source("bogus:thing")
    assert e.value.name == "SH_ERROR_UNKNOWN_SCHEME"
    with pytest.raises(steadyhand.SteadyhandError) as e:
        t.stop()
    assert e.value.name == "SH_ERROR_INVALID_STATE"
    with pytest.raises(ValueError):
        t.hand_pose("middle")
    t.close()
    with pytest.raises(ValueError, match="closed"):
        t.hand_pose("right")
    t.close()  # twice is fine
    with pytest.raises(steadyhand.SteadyhandError, match="SH_ERROR_URI"):
        steadyhand.Tracker(["sim:", "sim:?rate_hz=0"])


def test_reads_from_many_threads_while_configuring():
    with steadyhand.Tracker(["sim:?hands=both"]) as t:
        stop = threading.Event()
        counts = []

        def reader(hand):
            k = 0
            while not stop.is_set():
                h = t.hand_pose(hand)
                assert h.positions.shape == (26, 3)
                k += 1
            counts.append(k)

        threads = [threading.Thread(target=reader, args=(h,)) for h in ("left", "right", "left")]
        for th in threads:
            th.start()
        extra = t.add_source("sim:?hand=left&marker=0")  # configuration while others read
        time.sleep(0.3)
        t.remove_source(extra)
        stop.set()
        for th in threads:
            th.join()
        assert len(counts) == 3 and min(counts) > 10


def test_a_stepped_replay_gives_every_pose_deterministically(tmp_path):
    rec = tmp_path / "s.shrec"
    t = steadyhand.Tracker(["sim:?motion=flex&realtime=0&duration_s=2"])
    t.start_recording(str(rec))  # before the start: every sample is in the file
    t.start()
    deadline = time.time() + 20
    while not any(e.type == "source_finished" for e in t.events()) and time.time() < deadline:
        time.sleep(0.02)
    t.stop_recording()
    t.close()

    def replay():
        with steadyhand.Tracker() as t:
            src = t.add_source(f"replay:{rec}?speed=step")
            times, flex = [], []
            while t.step(src, 1):
                h = t.hand_pose("right")
                times.append(h.time_ns)
                flex.append(h.index_flexion_rad)
            return np.array(times), np.array(flex)

    a_t, a_f = replay()
    b_t, b_f = replay()
    assert len(a_t) > 500
    assert np.array_equal(a_t, b_t) and np.array_equal(a_f, b_f)
    assert np.all(np.diff(a_t) >= 0)


def _run_to_end(t):
    deadline = time.time() + 60
    while not any(e.type == "source_finished" for e in t.events()) and time.time() < deadline:
        time.sleep(0.02)


def test_compare_modes_show_each_mode_as_a_tracker_of_that_mode_would():
    # A minute of simulated time with a 2 deg/s gyro bias, one seed: the same samples in both.
    sim = "sim:?realtime=0&duration_s=60&bias_dps=2&motion=demo&seed=4"
    with steadyhand.Tracker([sim], mode="improved", compare_modes=True) as both, \
            steadyhand.Tracker([sim], mode="paper") as paper_alone:
        _run_to_end(both)
        _run_to_end(paper_alone)
        own = both.hand_pose("right")
        hands = {m: both.hand_pose_in_mode("right", m) for m in ("off", "paper", "improved")}
        for h in hands.values():
            assert h.active and h.time_ns == own.time_ns  # the same last sample
        assert np.array_equal(hands["improved"].orientations, own.orientations)
        assert np.array_equal(hands["paper"].orientations, paper_alone.hand_pose("right").orientations)
        assert not np.array_equal(hands["paper"].orientations, hands["improved"].orientations)
        assert not np.array_equal(hands["off"].orientations, hands["improved"].orientations)
        with pytest.raises(ValueError, match="mode 'vqf'"):
            both.hand_pose_in_mode("right", "vqf")


def test_hand_truth_is_the_simulators_and_none_without_one():
    with steadyhand.Tracker() as t:
        assert t.hand_truth("right") is None  # no source: no truth, not an error
    sim = "sim:?realtime=0&duration_s=4&motion=flex&seed=2"
    with steadyhand.Tracker([sim]) as a, steadyhand.Tracker([sim]) as b:
        _run_to_end(a)
        _run_to_end(b)
        truth = a.hand_truth("right")
        assert truth is not None and truth.time_ns > 0
        assert (truth.flags != 0).all()  # every segment has a truth
        # The truth is the simulator's, not the filter's: another tracker reads the same hand,
        # and the estimate is near it.
        assert np.array_equal(truth.orientations, b.hand_truth("right").orientations)
        est = a.hand_pose("right")
        dot = np.abs(np.sum(est.orientations * truth.orientations, axis=1))
        assert np.degrees(2 * np.arccos(np.minimum(dot, 1.0))).max() < 5.0
        assert a.hand_truth("left") is None
        with pytest.raises(steadyhand.SteadyhandError) as bad:
            a.hand_truth(5)
        assert bad.value.name == "SH_ERROR_INVALID_ARGUMENT"


def test_without_compare_modes_only_the_own_mode_and_off_are_there():
    t = steadyhand.Tracker()  # the library's default mode, whichever it is
    assert t.hand_pose_in_mode("right", "off").hand_flags == 0  # no data yet: not an error
    refused = []
    for m in ("paper", "improved"):
        try:
            t.hand_pose_in_mode("right", m)
        except steadyhand.SteadyhandError as e:
            assert e.name == "SH_ERROR_INVALID_STATE" and "SH_TRACKER_COMPARE_MODES" in str(e)
            refused.append(m)
    assert len(refused) == 1, refused  # the tracker's own mode reads, the other does not
    t.close()
    with pytest.raises(ValueError, match="closed"):
        t.hand_pose_in_mode("right", "off")
