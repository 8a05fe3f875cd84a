"""The ctypes declarations against the library and the header's layout table."""
import ctypes
import os
import re

import steadyhand
from steadyhand import _native as n


def test_every_struct_has_the_librarys_size():
    for type_value, struct in n.STRUCT_TYPES.items():
        assert ctypes.sizeof(struct) == n.lib.sh_get_struct_size(type_value), struct.__name__
    assert n.lib.sh_get_struct_size(len(n.STRUCT_TYPES)) == 0, "a struct type the package lacks"


def test_every_field_offset_matches_the_layout_table():
    names = {"sh_vec3": n.Vec3, "sh_quat": n.Quat, "sh_pose": n.Pose, "sh_hand_pose": n.HandPose,
             "sh_tracker_desc": n.TrackerDesc, "sh_channel_info": n.ChannelInfo,
             "sh_channel_state": n.ChannelState, "sh_source_status": n.SourceStatus,
             "sh_event": n.Event, "sh_filter_params": n.FilterParams,
             "sh_filter_state": n.FilterState, "sh_recording_status": n.RecordingStatus,
             "sh_latency_stats": n.LatencyStats, "sh_channel_statistics": n.ChannelStatistics,
             "sh_output_status": n.OutputStatus, "sh_recording_info": n.RecordingInfo,
             "sh_recorded_imu_sample": n.RecordedImuSample,
             "sh_recorded_position_sample": n.RecordedPositionSample,
             "sh_recording_damage": n.RecordingDamage, "sh_cube_task_desc": n.CubeTaskDesc,
             "sh_cube_task_state": n.CubeTaskState, "sh_cube_trial": n.CubeTrial,
             "sh_cube_stat": n.CubeStat, "sh_cube_summary": n.CubeSummary,
             "sh_serial_port_info": n.SerialPortInfo}
    text = open(os.environ["STEADYHAND_ABI_LAYOUT"], encoding="utf-8").read()
    sizes = re.findall(r"^SH_ABI_SIZE\((\w+),\s*(\d+)\)", text, re.M)
    fields = re.findall(r"^SH_ABI_FIELD\((\w+),\s*(\w+),\s*(\d+)\)", text, re.M)
    assert sizes and fields
    for struct, size in sizes:
        assert struct in names, f"{struct} has no ctypes declaration"
        assert ctypes.sizeof(names[struct]) == int(size), struct
    for struct, field, offset in fields:
        assert getattr(names[struct], field).offset == int(offset), f"{struct}.{field}"


def test_version_and_library():
    assert steadyhand.version == steadyhand.__version__
    assert os.path.exists(steadyhand.library_path)


def test_a_mismatched_declaration_refuses_to_import(monkeypatch):
    class Short(ctypes.Structure):
        _fields_ = [("x", ctypes.c_uint32)]
    monkeypatch.setitem(n.STRUCT_TYPES, 0, Short)
    try:
        n._check_layouts()
    except ImportError as e:
        assert "Short: ctypes 4 bytes, library 48" in str(e)
    else:
        raise AssertionError("a wrong layout was accepted")
