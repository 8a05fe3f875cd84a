"""Live hands: ``Tracker`` over sh_tracker — sources by URI (docs/uris.md), whole-hand reads
as numpy arrays, events as an iterator, errors as exceptions with the library's code."""
from __future__ import annotations

import ctypes
import threading
from dataclasses import dataclass
from typing import Any, Iterable, Iterator, List, Optional, Sequence, Union

import numpy as np

from . import _native as n

HANDS = {"left": n.SH_HAND_LEFT, "right": n.SH_HAND_RIGHT}
SEGMENTS: List[str] = [n.lib.sh_segment_name(i).decode() for i in range(n.SH_SEGMENT_COUNT)]

EVENT_TYPES = {0: "none", 1: "flex_begin", 2: "flex_end", 3: "source_connected",
               4: "source_disconnected", 5: "source_finished", 6: "source_error",
               7: "calibration_done", 8: "channel_added", 9: "recording_error"}

POSE_FLAGS = {"orientation_valid": 1, "position_valid": 2, "orientation_tracked": 4,
              "position_tracked": 8, "inferred": 16, "stale": 32}


def _hand(hand: Union[str, int]) -> int:
    if isinstance(hand, str):
        if hand not in HANDS:
            raise ValueError(f"hand {hand!r}: expected 'left' or 'right'")
        return HANDS[hand]
    return int(hand)


@dataclass(frozen=True)
class HandPose:
    """One hand from one consistent snapshot, indexed by segment (``SEGMENTS`` order, the
    OpenXR joints): positions (26, 3) metres, orientations (26, 4) x y z w (joint -> the
    tracker's frame), flags (26,) sh_pose_flags (``POSE_FLAGS``), timestamps_ns (26,), the
    hand's newest input time ``time_ns`` (tracker clock), index flexion in rad, hand flags."""

    positions: np.ndarray
    orientations: np.ndarray
    flags: np.ndarray
    timestamps_ns: np.ndarray
    time_ns: int
    index_flexion_rad: float
    hand_flags: int

    @property
    def active(self) -> bool:
        """At least one channel is bound to this hand."""
        return bool(self.hand_flags & 2)

    def __repr__(self) -> str:
        valid = int(np.count_nonzero(self.flags & POSE_FLAGS["orientation_valid"]))
        return (f"<steadyhand.HandPose time_ns={self.time_ns} active={self.active} "
                f"valid_segments={valid}/26 index_flexion_rad={self.index_flexion_rad:.3f}>")


@dataclass(frozen=True)
class Event:
    """A tracker event: ``type`` (``EVENT_TYPES`` names), hand, source, channel, time
    (tracker clock, ns), value (flex events: the index flexion, rad), result code, sequence."""

    type: str
    hand: int
    source: int
    channel: int
    timestamp_ns: int
    value: float
    result: int
    sequence: int


def hand_pose_from_struct(hp: n.HandPose) -> HandPose:
    """Copies an sh_hand_pose into arrays (one read of the struct's memory)."""
    raw = np.frombuffer(bytes(hp.segments), dtype=np.dtype([
        ("p", np.float32, 3), ("q", np.float32, 4), ("flags", np.uint32), ("t", np.int64),
        ("seq", np.uint64)], align=False))
    return HandPose(positions=raw["p"].copy(), orientations=raw["q"].copy(),
                    flags=raw["flags"].copy(), timestamps_ns=raw["t"].copy(),
                    time_ns=int(hp.timestamp_ns), index_flexion_rad=float(hp.index_flexion_rad),
                    hand_flags=int(hp.flags))


class Tracker:
    """A tracker (sh_tracker): ``Tracker(["sim:"], convention="yup", mode="improved")``.

    ``compare_modes=True`` (SH_TRACKER_COMPARE_MODES) runs every correction mode alongside the
    tracker's own on the same samples, so ``hand_pose_in_mode`` can show the hand in any of them
    (two more filter updates per IMU sample); without it only the tracker's own mode and "off".

    As a context manager it starts on entry and is destroyed on exit (every native thread
    joined). Reads (``hand_pose``, ``segment_pose``, ``channel_state``, ``source_status``,
    ``events``) may come from any thread; configuration calls (sources, start, stop,
    calibration, recording) are serialised by a lock of this object, as the C API requires.
    Failures raise ``SteadyhandError`` with the library's result code and message.
    """

    def __init__(self, sources: Iterable[str] = (), *, convention: str = "yup",
                 mode: Optional[str] = None, compare_modes: bool = False):
        if convention not in n.CONVENTIONS:
            raise ValueError(f"convention {convention!r}: expected one of {sorted(n.CONVENTIONS)}")
        self._lock = threading.RLock()
        self._handle = ctypes.c_void_p()
        d = n.TrackerDesc()
        n.check(n.lib.sh_tracker_desc_init_sized(ctypes.byref(d), ctypes.sizeof(d)),
                "sh_tracker_desc_init_sized")
        d.convention = n.CONVENTIONS[convention]
        if mode is not None:
            if mode not in n.FILTER_MODES:
                raise ValueError(f"mode {mode!r}: expected one of {sorted(n.FILTER_MODES)}")
            d.filter_mode = n.FILTER_MODES[mode]
        if compare_modes:
            d.flags |= n.SH_TRACKER_COMPARE_MODES
        n.check(n.lib.sh_tracker_create(ctypes.byref(d), ctypes.byref(self._handle)),
                "sh_tracker_create")
        self.convention = convention
        self.sources: List[int] = []
        try:
            for uri in sources:
                self.add_source(uri)
        except Exception:
            self.close()
            raise

    # --- lifetime ---

    def close(self) -> None:
        """Stops every source and frees the tracker (joins its threads)."""
        with self._lock:
            if self._handle:
                n.lib.sh_tracker_destroy(self._handle)
                self._handle = ctypes.c_void_p()

    def __del__(self) -> None:
        self.close()

    def __enter__(self) -> "Tracker":
        self.start()
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def _h(self) -> ctypes.c_void_p:
        h = self._handle
        if not h:
            raise ValueError("the tracker is closed")
        return h

    # --- configuration (serialised) ---

    def add_source(self, uri: str) -> int:
        """Adds a source by URI; returns its id."""
        with self._lock:
            sid = ctypes.c_uint32()
            n.check(n.lib.sh_tracker_add_source(self._h(), uri.encode(), ctypes.byref(sid)),
                    f"sh_tracker_add_source({uri!r})")
            self.sources.append(sid.value)
            return sid.value

    def remove_source(self, source: int) -> None:
        with self._lock:
            n.check(n.lib.sh_tracker_remove_source(self._h(), source), "sh_tracker_remove_source")
            self.sources.remove(source)

    def start(self) -> None:
        with self._lock:
            n.check(n.lib.sh_tracker_start(self._h()), "sh_tracker_start")

    def stop(self) -> None:
        with self._lock:
            n.check(n.lib.sh_tracker_stop(self._h()), "sh_tracker_stop")

    @property
    def running(self) -> bool:
        return bool(self._handle) and n.lib.sh_tracker_is_running(self._handle) == 1

    def step(self, source: int, samples: int = 1) -> int:
        """Steps a stepped replay source (``replay:FILE?speed=step``); returns the samples
        pushed, 0 once the recording has finished."""
        with self._lock:
            done = ctypes.c_uint32()
            n.check(n.lib.sh_tracker_step_source(self._h(), source, samples, ctypes.byref(done)),
                    "sh_tracker_step_source")
            return done.value

    def calibrate_flat_hand(self, hand: Union[str, int], set_heading: bool = True) -> None:
        with self._lock:
            n.check(n.lib.sh_tracker_calibrate_flat_hand(self._h(), _hand(hand), int(set_heading)),
                    "sh_tracker_calibrate_flat_hand")

    def start_recording(self, path: str, metadata_json: Optional[str] = None) -> None:
        with self._lock:
            n.check(n.lib.sh_tracker_start_recording(
                self._h(), str(path).encode(), None if metadata_json is None else metadata_json.encode()),
                "sh_tracker_start_recording")

    def stop_recording(self) -> None:
        with self._lock:
            n.check(n.lib.sh_tracker_stop_recording(self._h()), "sh_tracker_stop_recording")

    # --- reads (any thread) ---

    def hand_pose(self, hand: Union[str, int]) -> HandPose:
        """The whole hand from one snapshot (wait-free)."""
        hp = n.HandPose()
        n.check(n.lib.sh_tracker_get_hand_pose(self._h(), _hand(hand), ctypes.byref(hp)),
                "sh_tracker_get_hand_pose")
        return hand_pose_from_struct(hp)

    def hand_pose_in_mode(self, hand: Union[str, int], mode: str) -> HandPose:
        """The whole hand as correction mode ``mode`` (a ``FILTER_MODES`` name) sees it, from
        the same samples as the tracker's own mode: the own mode gives ``hand_pose``'s hand,
        "off" always works, the other corrected mode needs ``compare_modes=True`` (else
        SteadyhandError SH_ERROR_INVALID_STATE). Not wait-free: it solves the hand."""
        if mode not in n.FILTER_MODES:
            raise ValueError(f"mode {mode!r}: expected one of {sorted(n.FILTER_MODES)}")
        hp = n.HandPose()
        n.check(n.lib.sh_tracker_get_hand_pose_in_mode(self._h(), _hand(hand), n.FILTER_MODES[mode],
                                                       ctypes.byref(hp)),
                "sh_tracker_get_hand_pose_in_mode")
        return hand_pose_from_struct(hp)

    def hand_truth(self, hand: Union[str, int]) -> Optional[HandPose]:
        """The hand's ground truth, all segments from one solve, where the sources know it (the
        simulator); None where they do not (live sources). Not wait-free: it solves the hand."""
        hp = n.HandPose()
        r = n.lib.sh_tracker_get_hand_truth(self._h(), _hand(hand), ctypes.byref(hp))
        if r == n.SH_ERROR_NOT_READY:
            return None
        n.check(r, "sh_tracker_get_hand_truth")
        return hand_pose_from_struct(hp)

    def segment_pose(self, hand: Union[str, int], segment: Union[str, int]):
        """(position (3,), orientation (4,) x y z w, flags, timestamp_ns) of one segment."""
        s = SEGMENTS.index(segment) if isinstance(segment, str) else int(segment)
        p = n.Pose()
        n.check(n.lib.sh_tracker_get_segment_pose(self._h(), _hand(hand), s, ctypes.byref(p)),
                "sh_tracker_get_segment_pose")
        return (np.array([p.position_m.x, p.position_m.y, p.position_m.z], np.float32),
                np.array([p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w],
                         np.float32), int(p.flags), int(p.timestamp_ns))

    def channels(self) -> List[dict]:
        """Every channel: id, source, kind, hand, segment, name, serial."""
        count = ctypes.c_uint32()
        infos = (n.ChannelInfo * n.SH_MAX_CHANNELS)()
        for i in infos:
            i.struct_size = ctypes.sizeof(n.ChannelInfo)
        n.check(n.lib.sh_tracker_enumerate_channels(self._h(), n.SH_MAX_CHANNELS,
                                                    ctypes.byref(count), infos),
                "sh_tracker_enumerate_channels")
        kinds = {0: "imu", 1: "position", 2: "rigid_body"}
        out = []
        for c in infos[:count.value]:
            out.append({"id": c.id, "source": c.source, "kind": kinds.get(c.kind, str(c.kind)),
                        "hand": {0: "left", 1: "right"}.get(c.hand),
                        "segment": SEGMENTS[c.segment] if 0 <= c.segment < 26 else None,
                        "name": c.name.decode(), "serial": c.serial.decode()})
        return out

    def source_status(self, source: int) -> dict:
        s = n.SourceStatus()
        s.struct_size = ctypes.sizeof(s)
        n.check(n.lib.sh_tracker_get_source_status(self._h(), source, ctypes.byref(s)),
                "sh_tracker_get_source_status")
        state = n.lib.sh_source_state_name(s.state)
        return {"id": s.id, "state": state.decode() if state else str(s.state),
                "channel_count": s.channel_count, "sample_rate_hz": s.sample_rate_hz,
                "packets": s.packets, "errors": s.errors, "uri": s.uri.decode(),
                "device": s.device.decode(), "firmware": s.firmware.decode(),
                "last_error": s.last_error.decode(), "last_sample_ns": s.last_sample_ns}

    def poll_event(self) -> Optional[Event]:
        """The oldest queued event, or None."""
        e = n.Event()
        r = n.check(n.lib.sh_tracker_poll_event(self._h(), ctypes.byref(e)), "sh_tracker_poll_event")
        if r == n.SH_EVENT_UNAVAILABLE:
            return None
        return Event(EVENT_TYPES.get(e.type, str(e.type)), e.hand, e.source, e.channel,
                     e.timestamp_ns, e.value, e.result, e.sequence)

    def events(self) -> Iterator[Event]:
        """Every event queued now, oldest first (an iterator that ends when the queue is empty)."""
        while True:
            e = self.poll_event()
            if e is None:
                return
            yield e

    def __repr__(self) -> str:
        if not self._handle:
            return "<steadyhand.Tracker closed>"
        return (f"<steadyhand.Tracker convention={self.convention} running={self.running} "
                f"sources={len(self.sources)} channels={len(self.channels())}>")
