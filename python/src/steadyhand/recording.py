"""Recordings as data: ``read_recording(path)`` gives each channel's raw samples as numpy
arrays (or pandas DataFrames), the session metadata and the damaged regions, through the
library's reader (sh_recording_*); ``Recording.replay()`` gives the poses and events a tracker
computes from it, sample by sample and deterministically (a stepped replay source)."""
from __future__ import annotations

import ctypes
import json
from dataclasses import dataclass
from typing import Any, Dict, Iterator, List, Optional, Tuple

import numpy as np

from . import _native as n
from .tracker import SEGMENTS, Event, HandPose, Tracker

_KINDS = {0: "imu", 1: "position", 2: "rigid_body"}

#: numpy views of the recorded sample structs (the library's layouts, checked at import).
IMU_DTYPE = np.dtype([("time_ns", "<i8"), ("device_time_ns", "<i8"), ("arrival_ns", "<i8"),
                      ("device_sequence", "<u8"), ("gyro_rad_s", "<f4", 3),
                      ("accel_m_s2", "<f4", 3), ("mag_uT", "<f4", 3), ("flags", "<u4"),
                      ("truth", "<f4", 4), ("bias_truth_rad_s", "<f4", 3), ("reserved", "<u4")])
POSITION_DTYPE = np.dtype([("time_ns", "<i8"), ("device_time_ns", "<i8"), ("arrival_ns", "<i8"),
                           ("device_sequence", "<u8"), ("position_m", "<f4", 3), ("flags", "<u4"),
                           ("orientation", "<f4", 4), ("position_truth_m", "<f4", 3),
                           ("reserved", "<u4")])
assert IMU_DTYPE.itemsize == ctypes.sizeof(n.RecordedImuSample)
assert POSITION_DTYPE.itemsize == ctypes.sizeof(n.RecordedPositionSample)

#: flags of a recorded sample
HAS_MAG, HAS_TRUTH, TRACKED, HAS_ORIENTATION = 1, 2, 4, 8


@dataclass(frozen=True)
class Channel:
    """A recorded channel: its id in the recording, source id, kind ("imu", "position",
    "rigid_body"), binding (hand, segment or None), name and serial."""

    id: int
    source: Optional[int]
    kind: str
    hand: Optional[str]
    segment: Optional[str]
    name: str
    serial: str


@dataclass(frozen=True)
class Damage:
    """A damaged region the reader skipped: byte offset, length, whether the file ends in it."""

    offset: int
    length: int
    at_end: bool


class Recording:
    """A recording read into memory (``read_recording``). ``channels``, ``metadata`` (the
    session record: settings, filter parameters, the caller's metadata under "metadata"),
    ``damage``, ``complete`` (ended by a clean stop), ``imu(channel)`` and ``positions(channel)``
    (structured arrays: times in ns, vectors in the names' units), ``dataframe(channel)``
    (pandas), ``replay()`` (poses and events)."""

    def __init__(self, path: str):
        self.path = str(path)
        self._h = ctypes.c_void_p()
        n.check(n.lib.sh_recording_open(self.path.encode(), ctypes.byref(self._h)),
                f"sh_recording_open({self.path!r})")
        try:
            info = n.RecordingInfo()
            info.struct_size = ctypes.sizeof(info)
            n.check(n.lib.sh_recording_get_info(self._h, ctypes.byref(info)), "sh_recording_get_info")
            self.format_version = info.format_version
            self.records = info.records
            self.complete = bool(info.complete)
            self.malformed_samples = info.malformed_samples
            self.channels = self._channels(info.channel_count)
            self.damage = [self._damage(i) for i in range(info.damage_count)]
            self.metadata = self._metadata()
            self._imu: Dict[int, np.ndarray] = {}
            self._pos: Dict[int, np.ndarray] = {}
            for c in self.channels:
                if c.kind == "imu":
                    self._imu[c.id] = self._samples(c.id, True)
                else:
                    self._pos[c.id] = self._samples(c.id, False)
        finally:
            n.lib.sh_recording_close(self._h)
            self._h = ctypes.c_void_p()

    def _channels(self, count: int) -> List[Channel]:
        infos = (n.ChannelInfo * max(count, 1))()
        for i in infos:
            i.struct_size = ctypes.sizeof(n.ChannelInfo)
        got = ctypes.c_uint32()
        n.check(n.lib.sh_recording_enumerate_channels(self._h, count, ctypes.byref(got), infos),
                "sh_recording_enumerate_channels")
        return [Channel(c.id, None if c.source == 0xFFFFFFFF else c.source,
                        _KINDS.get(c.kind, str(c.kind)), {0: "left", 1: "right"}.get(c.hand),
                        SEGMENTS[c.segment] if 0 <= c.segment < 26 else None,
                        c.name.decode(), c.serial.decode()) for c in infos[:got.value]]

    def _damage(self, i: int) -> Damage:
        d = n.RecordingDamage()
        n.check(n.lib.sh_recording_get_damage(self._h, i, ctypes.byref(d)), "sh_recording_get_damage")
        return Damage(int(d.offset), int(d.length), bool(d.at_end))

    def _metadata(self) -> Dict[str, Any]:
        size = ctypes.c_uint32()
        n.lib.sh_recording_get_metadata(self._h, None, 0, ctypes.byref(size))
        buf = ctypes.create_string_buffer(size.value)
        n.check(n.lib.sh_recording_get_metadata(self._h, buf, size.value, ctypes.byref(size)),
                "sh_recording_get_metadata")
        text = buf.value.decode()
        return json.loads(text) if text else {}

    def _samples(self, channel: int, imu: bool) -> np.ndarray:
        get = n.lib.sh_recording_get_imu_samples if imu else n.lib.sh_recording_get_position_samples
        dtype = IMU_DTYPE if imu else POSITION_DTYPE
        count, total = ctypes.c_uint32(), ctypes.c_uint64()
        n.check(get(self._h, channel, 0, 0, ctypes.byref(count), ctypes.byref(total), None),
                "sh_recording_get_samples")
        out = np.zeros(total.value, dtype=dtype)
        first = 0
        while first < total.value:
            chunk = min(total.value - first, 1 << 20)
            n.check(get(self._h, channel, first, chunk, ctypes.byref(count), ctypes.byref(total),
                        out[first:].ctypes.data), "sh_recording_get_samples")
            first += count.value
        return out

    def channel(self, key: Any) -> Channel:
        """A channel by id, by name, or by (hand, segment)."""
        for c in self.channels:
            if key == c.id or key == c.name or key == (c.hand, c.segment):
                return c
        raise KeyError(f"no channel {key!r} in {self.path}")

    def imu(self, key: Any) -> np.ndarray:
        """An IMU channel's samples (``IMU_DTYPE``), in file order."""
        c = self.channel(key)
        if c.kind != "imu":
            raise KeyError(f"channel {key!r} is a {c.kind} channel (use positions())")
        return self._imu[c.id]

    def positions(self, key: Any) -> np.ndarray:
        """A position or rigid-body channel's frames (``POSITION_DTYPE``), in file order."""
        c = self.channel(key)
        if c.kind == "imu":
            raise KeyError(f"channel {key!r} is an IMU channel (use imu())")
        return self._pos[c.id]

    def dataframe(self, key: Any):
        """A channel's samples as a pandas DataFrame, one column per component
        (gyro_rad_s_x ...); needs pandas (``pip install steadyhand[pandas]``)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("Recording.dataframe needs pandas: pip install pandas") from e
        c = self.channel(key)
        a = self._imu[c.id] if c.kind == "imu" else self._pos[c.id]
        cols: Dict[str, Any] = {}
        for name in a.dtype.names:
            if name == "reserved":
                continue
            col = a[name]
            if col.ndim == 1:
                cols[name] = col
            else:
                for k, axis in enumerate("xyzw"[:col.shape[1]]):
                    cols[f"{name}_{axis}"] = col[:, k]
        return pd.DataFrame(cols)

    def replay(self, *, convention: str = "yup", mode: Optional[str] = None,
               filter: str = "recorded") -> Iterator[Tuple[Dict[str, HandPose], List[Event]]]:
        """The recording through a tracker, one sample at a time (a stepped replay source:
        the same filters, skeleton and events as live, deterministic): yields, after each
        sample, the active hands' poses ({"left"/"right": HandPose}) and the events it caused.
        ``mode`` re-filters with another filter mode; ``filter="tracker"`` uses the tracker's
        default parameters instead of the recorded ones."""
        query = f"speed=step&filter={filter}" + (f"&mode={mode}" if mode else "")
        t = Tracker(convention=convention)
        try:
            src = t.add_source(f"replay:{self.path}?{query}")
            t.start()
            while t.step(src, 1):
                hands = {}
                for hand in ("left", "right"):
                    h = t.hand_pose(hand)
                    if h.active:
                        hands[hand] = h
                yield hands, list(t.events())
        finally:
            t.close()

    def __repr__(self) -> str:
        kinds = ", ".join(f"{c.name or c.id}:{c.kind}" for c in self.channels)
        return (f"<steadyhand.Recording {self.path!r} channels=[{kinds}] "
                f"imu_samples={sum(len(v) for v in self._imu.values())} "
                f"position_samples={sum(len(v) for v in self._pos.values())} "
                f"damage={len(self.damage)} complete={self.complete}>")


def read_recording(path: str) -> Recording:
    """Reads a recording (``.shrec``, docs/recording.md) into memory. Damaged regions are
    skipped and listed in ``damage``, as the C reader does; a file that is not a recording
    raises SteadyhandError (SH_ERROR_FORMAT), a missing one SH_ERROR_IO."""
    return Recording(path)
