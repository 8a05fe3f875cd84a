"""steadyhand: drift-free IMU hand tracking (the native library's C API, from Python).

- ``filter_orientation`` / ``Filter``: the orientation filter on numpy arrays;
- ``Tracker``: live hands from gloves, simulators (``sim:``) and recordings (``replay:``);
- ``serial_ports``: the machine's serial ports (where a Yost sensor might be);
- ``read_recording``: a recording's raw samples as arrays, its metadata and damage, and its
  poses and events through an offline (stepped) replay;
- ``SteadyhandError``: every failure, with the library's result code and message.

Units are in the names: rad/s, m/s^2, uT, metres, nanoseconds. Quaternions are x, y, z, w.
"""
from ._native import SteadyhandError, library_path, version
from .filter import QUATERNION_ORDER, Filter, filter_orientation
from .ports import SerialPort, serial_ports
from .recording import Channel, Damage, Recording, read_recording
from .tracker import EVENT_TYPES, HANDS, POSE_FLAGS, SEGMENTS, Event, HandPose, Tracker

__version__ = "0.2.0"

__all__ = [
    "Channel", "Damage", "Event", "EVENT_TYPES", "Filter", "HANDS", "HandPose", "POSE_FLAGS", "QUATERNION_ORDER",
    "Recording", "SEGMENTS", "SerialPort", "SteadyhandError", "Tracker", "filter_orientation",
    "library_path", "read_recording", "serial_ports", "version",
]
