"""The C API of libsteadyhand through ctypes: the library, the boundary structs and the
function prototypes (steadyhand.h is the reference; docs/abi.md gives the layouts).

Why ctypes: the C API was made for foreign callers (plain C types, no callbacks needed to use
it, explicit struct sizes), and ctypes is in every CPython: no compiled extension module, so
one wheel serves every Python 3 and there is nothing to build but the library itself. cffi's
ABI mode would do the same with one more dependency.

Every struct's ctypes size is compared with ``sh_get_struct_size`` when this module is
imported: a package whose declarations do not match the library it loads refuses to import.
"""
from __future__ import annotations

import ctypes
import ctypes.util
import os
import sys
from ctypes import (POINTER, Structure, c_char, c_char_p, c_double, c_float, c_int32, c_int64,
                    c_uint16, c_uint32, c_uint64, c_void_p)
from pathlib import Path

# --- enums (steadyhand.h) ------------------------------------------------------------------

SH_OK = 0
SH_EVENT_UNAVAILABLE = 1
SH_ERROR_NOT_READY = -17
SH_ERROR_SIZE_INSUFFICIENT = -6

SH_HAND_LEFT, SH_HAND_RIGHT = 0, 1
SH_SEGMENT_COUNT = 26
SH_MAX_CHANNELS = 64

CONVENTIONS = {"yup": 0, "unity": 1, "enu": 2}
FILTER_MODES = {"off": 0, "paper": 1, "improved": 2}
BIAS_AVERAGES = {"run": 0, "window": 1}

# --- structs -------------------------------------------------------------------------------


class Vec3(Structure):
    _fields_ = [("x", c_float), ("y", c_float), ("z", c_float)]


class Quat(Structure):
    _fields_ = [("x", c_float), ("y", c_float), ("z", c_float), ("w", c_float)]


class Pose(Structure):
    _fields_ = [("position_m", Vec3), ("orientation", Quat), ("flags", c_uint32),
                ("timestamp_ns", c_int64), ("sequence", c_uint64)]


class HandPose(Structure):
    _fields_ = [("segments", Pose * SH_SEGMENT_COUNT), ("timestamp_ns", c_int64),
                ("index_flexion_rad", c_float), ("flags", c_uint32)]


LOG_FN = ctypes.CFUNCTYPE(None, c_void_p, c_int32, c_char_p)


class TrackerDesc(Structure):
    _fields_ = [("struct_size", c_uint32), ("api_version", c_uint32), ("convention", c_int32),
                ("filter_mode", c_int32), ("flags", c_uint32), ("log_level", c_int32),
                ("log_callback", c_void_p), ("log_user", c_void_p)]


class ChannelInfo(Structure):
    _fields_ = [("struct_size", c_uint32), ("id", c_uint32), ("source", c_uint32),
                ("kind", c_int32), ("hand", c_int32), ("segment", c_int32),
                ("name", c_char * 64), ("serial", c_char * 32)]


class ChannelState(Structure):
    _fields_ = [("struct_size", c_uint32), ("id", c_uint32), ("kind", c_int32),
                ("flags", c_uint32), ("timestamp_ns", c_int64), ("samples", c_uint64),
                ("orientation", Quat), ("orientation_uncorrected", Quat),
                ("orientation_truth", Quat), ("position_m", Vec3), ("position_truth_m", Vec3),
                ("gyro_bias_rad_s", Vec3), ("gyro_bias_truth_rad_s", Vec3),
                ("gyro_rad_s", Vec3), ("accel_m_s2", Vec3), ("mag_uT", Vec3),
                ("stillness_alpha", c_float), ("correction_gravity_rad", c_float),
                ("correction_mag_rad", c_float), ("reserved", c_uint32 * 2)]


class SourceStatus(Structure):
    _fields_ = [("struct_size", c_uint32), ("id", c_uint32), ("state", c_int32),
                ("channel_count", c_uint32), ("sample_rate_hz", c_double),
                ("packets", c_uint64), ("errors", c_uint64), ("checksum_errors", c_uint64),
                ("resyncs", c_uint64), ("dropped_bytes", c_uint64), ("dropped_frames", c_uint64),
                ("malformed_packets", c_uint64), ("reconnects", c_uint64),
                ("last_sample_ns", c_int64), ("uri", c_char * 256), ("device", c_char * 64),
                ("firmware", c_char * 64), ("last_error", c_char * 256)]


class Event(Structure):
    _fields_ = [("type", c_int32), ("hand", c_int32), ("source", c_uint32),
                ("channel", c_uint32), ("timestamp_ns", c_int64), ("value", c_float),
                ("result", c_int32), ("sequence", c_uint64)]


class FilterParams(Structure):
    _fields_ = [("struct_size", c_uint32), ("mode", c_int32), ("earth_frame", c_int32),
                ("bias_average", c_int32), ("bias_window_s", c_float),
                ("still_gyro_threshold_rad_s", c_float), ("still_accel_threshold_m_s2", c_float),
                ("alpha_still", c_float), ("alpha_moving", c_float),
                ("alpha_gyro_scale_rad_s", c_float), ("alpha_accel_scale_m_s2", c_float),
                ("gravity_m_s2", c_float), ("init_timeout_s", c_float),
                ("improved_tilt_tau_s", c_float), ("improved_heading_tau_s", c_float),
                ("improved_bias_tau_s", c_float), ("improved_acc_lowpass_tau_s", c_float),
                ("improved_motion_bias_tau_s", c_float), ("improved_acc_reject_m_s2", c_float),
                ("improved_acc_reject_max_s", c_float), ("improved_mag_norm_tolerance", c_float),
                ("improved_mag_dip_tolerance_rad", c_float),
                ("improved_mag_reject_max_s", c_float), ("improved_still_gain_boost", c_float)]


class FilterState(Structure):
    _fields_ = [("struct_size", c_uint32), ("flags", c_uint32), ("samples", c_uint64),
                ("orientation", Quat), ("orientation_gyro", Quat),
                ("correction_gravity", Quat), ("correction_mag", Quat),
                ("gyro_bias_rad_s", Vec3), ("stillness_alpha", c_float),
                ("correction_gravity_rad", c_float), ("correction_mag_rad", c_float),
                ("gravity_ref_m_s2", Vec3), ("mag_ref_uT", Vec3)]


class RecordingStatus(Structure):
    _fields_ = [("struct_size", c_uint32), ("state", c_int32), ("error", c_int32),
                ("reserved", c_uint32), ("records", c_uint64), ("samples", c_uint64),
                ("dropped_samples", c_uint64), ("bytes_written", c_uint64),
                ("started_ns", c_int64), ("path", c_char * 256), ("last_error", c_char * 256)]


class LatencyStats(Structure):
    _fields_ = [("count", c_uint64), ("last_ns", c_int64), ("p50_ns", c_int64),
                ("p99_ns", c_int64), ("max_ns", c_int64)]


class ChannelStatistics(Structure):
    _fields_ = [("struct_size", c_uint32), ("id", c_uint32), ("samples", c_uint64),
                ("sequence_gaps", c_uint64), ("last_sample_ns", c_int64),
                ("last_published_ns", c_int64), ("transport_wait", LatencyStats),
                ("decode", LatencyStats), ("filter", LatencyStats), ("solve", LatencyStats),
                ("publish", LatencyStats), ("total", LatencyStats)]


class OutputStatus(Structure):
    _fields_ = [("struct_size", c_uint32), ("id", c_uint32), ("last_result", c_int32),
                ("reserved", c_uint32), ("rate_hz", c_double), ("ticks", c_uint64),
                ("missed_ticks", c_uint64), ("messages", c_uint64), ("datagrams", c_uint64),
                ("bytes", c_uint64), ("send_errors", c_uint64), ("started_ns", c_int64),
                ("last_send_ns", c_int64), ("uri", c_char * 256), ("last_error", c_char * 256)]


class RecordingInfo(Structure):
    _fields_ = [("struct_size", c_uint32), ("format_version", c_uint32),
                ("channel_count", c_uint32), ("damage_count", c_uint32), ("records", c_uint64),
                ("imu_samples", c_uint64), ("position_samples", c_uint64),
                ("damaged_bytes", c_uint64), ("malformed_samples", c_uint64),
                ("complete", c_uint32), ("reserved", c_uint32)]


class RecordedImuSample(Structure):
    _fields_ = [("time_ns", c_int64), ("device_time_ns", c_int64), ("arrival_ns", c_int64),
                ("device_sequence", c_uint64), ("gyro_rad_s", Vec3), ("accel_m_s2", Vec3),
                ("mag_uT", Vec3), ("flags", c_uint32), ("truth", Quat),
                ("bias_truth_rad_s", Vec3), ("reserved", c_uint32)]


class RecordedPositionSample(Structure):
    _fields_ = [("time_ns", c_int64), ("device_time_ns", c_int64), ("arrival_ns", c_int64),
                ("device_sequence", c_uint64), ("position_m", Vec3), ("flags", c_uint32),
                ("orientation", Quat), ("position_truth_m", Vec3), ("reserved", c_uint32)]


class RecordingDamage(Structure):
    _fields_ = [("offset", c_uint64), ("length", c_uint64), ("at_end", c_uint32),
                ("reserved", c_uint32)]



# The cube task (the paper's experiment; the package declares its structs for the layout
# check, the task itself is driven from the tracker's bindings and the demo).
CUBE_RED_COUNT = 5


class CubeTaskDesc(Structure):
    _fields_ = [("struct_size", c_uint32), ("trials", c_uint32), ("hand", c_int32),
                ("convention", c_int32), ("cube_edge_m", c_float), ("cube_distance_m", c_float),
                ("subject_id", c_char * 64)]


class CubeTaskState(Structure):
    _fields_ = [("struct_size", c_uint32), ("phase", c_int32), ("red_cube", c_int32),
                ("trial", c_uint32), ("trials", c_uint32), ("trials_done", c_uint32),
                ("acquisitions", c_uint32), ("flex_events", c_uint32), ("flags", c_uint32),
                ("cube_role", c_int32), ("cube_centre_m", Vec3), ("cube_edge_m", c_float),
                ("origin_m", Vec3), ("touch_point_m", Vec3), ("times_count", c_uint32),
                ("reserved", c_uint32), ("times_s", c_double * CUBE_RED_COUNT),
                ("last_time_s", c_double), ("last_acquired_ns", c_int64), ("prompt", c_char * 128)]


class CubeTrial(Structure):
    _fields_ = [("struct_size", c_uint32), ("trial", c_uint32),
                ("time_s", c_double * CUBE_RED_COUNT), ("total_s", c_double),
                ("started_ns", c_int64), ("finished_ns", c_int64)]


class CubeStat(Structure):
    _fields_ = [("n", c_uint32), ("reserved", c_uint32), ("mean_s", c_double), ("sd_s", c_double),
                ("min_s", c_double), ("max_s", c_double)]


class CubeSummary(Structure):
    _fields_ = [("struct_size", c_uint32), ("trials", c_uint32),
                ("cube", CubeStat * CUBE_RED_COUNT), ("total", CubeStat)]


#: sh_tracker_flags
SH_TRACKER_COMPARE_MODES = 1 << 0
#: sh_serial_port_flags
SH_SERIAL_PORT_USB, SH_SERIAL_PORT_YOST, SH_SERIAL_PORT_YOST_V3 = 1 << 0, 1 << 1, 1 << 2


class SerialPortInfo(Structure):
    _fields_ = [("struct_size", c_uint32), ("flags", c_uint32), ("usb_vid", c_uint16),
                ("usb_pid", c_uint16), ("reserved", c_uint32), ("path", c_char * 256),
                ("description", c_char * 128), ("serial_number", c_char * 64)]


#: sh_struct_type value -> ctypes struct, for the layout check.
STRUCT_TYPES = {
    0: Pose, 1: HandPose, 2: TrackerDesc, 3: ChannelInfo, 4: ChannelState, 5: SourceStatus,
    6: Event, 7: FilterParams, 8: FilterState, 9: RecordingStatus, 10: ChannelStatistics,
    11: OutputStatus, 12: RecordingInfo, 13: RecordedImuSample, 14: RecordedPositionSample,
    15: RecordingDamage, 16: CubeTaskDesc, 17: CubeTaskState, 18: CubeTrial, 19: CubeSummary,
    20: SerialPortInfo,
}

# --- the library ---------------------------------------------------------------------------


def _candidates():
    """Where the library is looked for, in order: $STEADYHAND_LIBRARY, this package's folder
    (a wheel or `pip install`), then the system's loader path."""
    env = os.environ.get("STEADYHAND_LIBRARY")
    if env:
        yield env
        return
    here = Path(__file__).resolve().parent
    for name in ("libsteadyhand.so", "libsteadyhand.so.0", "steadyhand.dll", "libsteadyhand.dylib"):
        p = here / name
        if p.exists():
            yield str(p)
    found = ctypes.util.find_library("steadyhand")
    if found:
        yield found
    yield "libsteadyhand.so.0"


def _load():
    errors = []
    for path in _candidates():
        try:
            return ctypes.CDLL(path), path
        except OSError as e:
            errors.append(f"{path}: {e}")
    raise ImportError("steadyhand: the native library could not be loaded:\n  " +
                      "\n  ".join(errors) +
                      "\n(install the package with pip, or set STEADYHAND_LIBRARY)")


lib, library_path = _load()

_P = POINTER


def _proto(name, restype, *argtypes):
    f = getattr(lib, name)
    f.restype = restype
    f.argtypes = list(argtypes)
    return f


R = c_int32  # sh_result
_proto("sh_get_api_version", c_uint32)
_proto("sh_get_version_string", c_char_p)
_proto("sh_result_string", c_char_p, R)
_proto("sh_get_last_error_message", c_char_p)
_proto("sh_get_struct_size", c_uint32, c_int32)
_proto("sh_segment_name", c_char_p, c_int32)
_proto("sh_segment_from_name", R, c_char_p, _P(c_int32))
_proto("sh_get_time_ns", c_int64)
_proto("sh_source_state_name", c_char_p, c_int32)
_proto("sh_enumerate_serial_ports", R, c_uint32, _P(c_uint32), c_void_p)

_proto("sh_filter_params_init_sized", R, _P(FilterParams), c_uint32)
_proto("sh_filter_create", R, _P(FilterParams), _P(c_void_p))
_proto("sh_filter_destroy", None, c_void_p)
_proto("sh_filter_update", R, c_void_p, _P(c_float), _P(c_float), _P(c_float), c_double)
_proto("sh_filter_update_batch", R, c_void_p, c_uint32, c_void_p, c_void_p, c_void_p, c_void_p,
       c_double, c_void_p, _P(c_uint32))
_proto("sh_filter_get_orientation", R, c_void_p, _P(Quat))
_proto("sh_filter_get_params", R, c_void_p, _P(FilterParams))
_proto("sh_filter_set_params", R, c_void_p, _P(FilterParams))
_proto("sh_filter_get_state", R, c_void_p, _P(FilterState))
_proto("sh_filter_reset", R, c_void_p)

_proto("sh_tracker_desc_init_sized", R, _P(TrackerDesc), c_uint32)
_proto("sh_tracker_create", R, _P(TrackerDesc), _P(c_void_p))
_proto("sh_tracker_destroy", None, c_void_p)
_proto("sh_tracker_add_source", R, c_void_p, c_char_p, _P(c_uint32))
_proto("sh_tracker_remove_source", R, c_void_p, c_uint32)
_proto("sh_tracker_start", R, c_void_p)
_proto("sh_tracker_stop", R, c_void_p)
_proto("sh_tracker_is_running", c_int32, c_void_p)
_proto("sh_tracker_step_source", R, c_void_p, c_uint32, c_uint32, _P(c_uint32))
_proto("sh_tracker_get_segment_pose", R, c_void_p, c_int32, c_int32, _P(Pose))
_proto("sh_tracker_get_hand_pose", R, c_void_p, c_int32, _P(HandPose))
_proto("sh_tracker_get_hand_pose_in_mode", R, c_void_p, c_int32, c_int32, _P(HandPose))
_proto("sh_tracker_get_hand_truth", R, c_void_p, c_int32, _P(HandPose))
_proto("sh_tracker_enumerate_channels", R, c_void_p, c_uint32, _P(c_uint32), c_void_p)
_proto("sh_tracker_get_channel_state", R, c_void_p, c_uint32, _P(ChannelState))
_proto("sh_tracker_get_source_status", R, c_void_p, c_uint32, _P(SourceStatus))
_proto("sh_tracker_poll_event", R, c_void_p, _P(Event))
_proto("sh_tracker_calibrate_flat_hand", R, c_void_p, c_int32, c_int32)
_proto("sh_tracker_start_recording", R, c_void_p, c_char_p, c_char_p)
_proto("sh_tracker_stop_recording", R, c_void_p)
_proto("sh_tracker_get_recording_status", R, c_void_p, _P(RecordingStatus))
_proto("sh_tracker_set_filter_params", R, c_void_p, _P(FilterParams))

_proto("sh_recording_open", R, c_char_p, _P(c_void_p))
_proto("sh_recording_close", None, c_void_p)
_proto("sh_recording_get_info", R, c_void_p, _P(RecordingInfo))
_proto("sh_recording_get_metadata", R, c_void_p, c_void_p, c_uint32, _P(c_uint32))
_proto("sh_recording_enumerate_channels", R, c_void_p, c_uint32, _P(c_uint32), c_void_p)
_proto("sh_recording_get_imu_samples", R, c_void_p, c_uint32, c_uint64, c_uint32, _P(c_uint32),
       _P(c_uint64), c_void_p)
_proto("sh_recording_get_position_samples", R, c_void_p, c_uint32, c_uint64, c_uint32,
       _P(c_uint32), _P(c_uint64), c_void_p)
_proto("sh_recording_get_damage", R, c_void_p, c_uint32, _P(RecordingDamage))


class SteadyhandError(RuntimeError):
    """A call of the native library failed. ``code`` is its sh_result (negative), ``name``
    the code's name ("SH_ERROR_URI"), and the message is the library's own."""

    def __init__(self, code: int, function: str, message: str):
        self.code = code
        self.name = lib.sh_result_string(code).decode()
        self.function = function
        super().__init__(f"{function}: {self.name}: {message}")


def check(result: int, function: str) -> int:
    """Raises SteadyhandError for a failed result; returns the result otherwise."""
    if result < 0:
        raise SteadyhandError(result, function, lib.sh_get_last_error_message().decode())
    return result


def _check_layouts():
    wrong = []
    for type_value, struct in STRUCT_TYPES.items():
        size = lib.sh_get_struct_size(type_value)
        if size != ctypes.sizeof(struct):
            wrong.append(f"{struct.__name__}: ctypes {ctypes.sizeof(struct)} bytes, "
                         f"library {size}")
    if wrong:
        raise ImportError(f"steadyhand: the package does not match the library at {library_path} "
                          f"({lib.sh_get_version_string().decode()}): " + "; ".join(wrong))


_check_layouts()

version = lib.sh_get_version_string().decode()

if sys.byteorder != "little":  # pragma: no cover - the library's own platforms
    raise ImportError("steadyhand: little-endian platforms only")
