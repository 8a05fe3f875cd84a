// steadyhand — one P/Invoke per C function of steadyhand.h, nothing else.
// SPDX-License-Identifier: MIT
//
// Entry points spell the C names exactly; every call is Cdecl. Strings go in as NUL-terminated
// UTF-8 byte arrays and come out as IntPtr (the library owns them: never let the marshaller
// free them). The tracker travels as a TrackerHandle (SafeHandle); the standalone filter,
// which bindings do not wrap, as a raw IntPtr.
// Plain C# (C# 7.2, no UnityEngine): compiled by Unity and by Mono's mcs in CI.
using System;
using System.Runtime.InteropServices;
using System.Security;

namespace Steadyhand.Interop
{
    [SuppressUnmanagedCodeSecurity]
    internal static class NativeMethods
    {
#if (UNITY_IOS || UNITY_WEBGL) && !UNITY_EDITOR
        // Platforms where native plugins are linked statically into the player.
        internal const string Lib = "__Internal";
#else
        internal const string Lib = "steadyhand";
#endif
        private const CallingConvention Cc = CallingConvention.Cdecl;

        /// <summary>sh_log_fn: (void* user, sh_log_level level, const char* message).</summary>
        [UnmanagedFunctionPointer(CallingConvention.Cdecl)]
        internal delegate void LogCallback(IntPtr user, LogLevel level, IntPtr message);

        // Versions, results, names -------------------------------------------------------------

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_get_api_version")]
        internal static extern uint sh_get_api_version();

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_get_version_string")]
        internal static extern IntPtr sh_get_version_string();

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_result_string")]
        internal static extern IntPtr sh_result_string(Result result);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_get_last_error_message")]
        internal static extern IntPtr sh_get_last_error_message();

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_segment_name")]
        internal static extern IntPtr sh_segment_name(Segment segment);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_source_state_name")]
        internal static extern IntPtr sh_source_state_name(SourceState state);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_segment_from_name")]
        internal static extern Result sh_segment_from_name(byte[] name, out Segment segment);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_get_time_ns")]
        internal static extern long sh_get_time_ns();

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_get_struct_size")]
        internal static extern uint sh_get_struct_size(StructType type);

        // Serial ports --------------------------------------------------------------------------

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_enumerate_serial_ports")]
        internal static extern Result sh_enumerate_serial_ports(uint capacity, out uint count,
                                                                [In, Out] SerialPortInfo[] ports);

        // Tracker lifecycle ----------------------------------------------------------------------

        // The sized init: fills the struct as this binding declares it (struct_size rules).
        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_desc_init_sized")]
        internal static extern Result sh_tracker_desc_init_sized(out TrackerDesc desc, uint structSize);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_desc_init")]
        internal static extern Result sh_tracker_desc_init(out TrackerDesc desc);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_create")]
        internal static extern Result sh_tracker_create(ref TrackerDesc desc, out IntPtr tracker);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_destroy")]
        internal static extern void sh_tracker_destroy(IntPtr tracker);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_add_source")]
        internal static extern Result sh_tracker_add_source(TrackerHandle tracker, byte[] uri,
                                                            out uint source);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_remove_source")]
        internal static extern Result sh_tracker_remove_source(TrackerHandle tracker, uint source);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_start")]
        internal static extern Result sh_tracker_start(TrackerHandle tracker);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_stop")]
        internal static extern Result sh_tracker_stop(TrackerHandle tracker);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_step_source")]
        internal static extern Result sh_tracker_step_source(TrackerHandle tracker, uint source,
                                                             uint maxSamples, out uint samples);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_is_running")]
        internal static extern int sh_tracker_is_running(TrackerHandle tracker);

        // Per-frame reads (wait-free, any thread) -----------------------------------------------

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_get_segment_pose")]
        internal static extern Result sh_tracker_get_segment_pose(TrackerHandle tracker, Hand hand,
                                                                  Segment segment, out SegmentPose pose);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_get_hand_pose")]
        internal static extern Result sh_tracker_get_hand_pose(TrackerHandle tracker, Hand hand,
                                                               out HandPose hand_pose);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_get_hand_pose_in_mode")]
        internal static extern Result sh_tracker_get_hand_pose_in_mode(TrackerHandle tracker, Hand hand,
                                                                       CorrectionMode mode,
                                                                       out HandPose hand_pose);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_get_segment_truth")]
        internal static extern Result sh_tracker_get_segment_truth(TrackerHandle tracker, Hand hand,
                                                                   Segment segment, out SegmentPose pose);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_get_hand_truth")]
        internal static extern Result sh_tracker_get_hand_truth(TrackerHandle tracker, Hand hand,
                                                                out HandPose hand_pose);

        // Channels, status, events ---------------------------------------------------------------

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_enumerate_channels")]
        internal static extern Result sh_tracker_enumerate_channels(TrackerHandle tracker,
                                                                    uint capacity, out uint count,
                                                                    [In, Out] ChannelInfo[] channels);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_bind_channel")]
        internal static extern Result sh_tracker_bind_channel(TrackerHandle tracker, uint channel,
                                                              Hand hand, Segment segment);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_get_channel_state")]
        internal static extern Result sh_tracker_get_channel_state(TrackerHandle tracker,
                                                                   uint channel,
                                                                   ref ChannelState state);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_get_source_status")]
        internal static extern Result sh_tracker_get_source_status(TrackerHandle tracker,
                                                                   uint source,
                                                                   ref SourceStatus status);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_poll_event")]
        internal static extern Result sh_tracker_poll_event(TrackerHandle tracker, out TrackerEvent ev);

        // Calibration and skeleton ----------------------------------------------------------------

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_calibrate_flat_hand")]
        internal static extern Result sh_tracker_calibrate_flat_hand(TrackerHandle tracker,
                                                                     Hand hand, int set_heading);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_reset_calibration")]
        internal static extern Result sh_tracker_reset_calibration(TrackerHandle tracker, Hand hand);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_set_mounting")]
        internal static extern Result sh_tracker_set_mounting(TrackerHandle tracker, uint channel,
                                                              ref Quat segment_to_sensor);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_get_mounting")]
        internal static extern Result sh_tracker_get_mounting(TrackerHandle tracker, uint channel,
                                                              out Quat segment_to_sensor);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_set_heading_alignment")]
        internal static extern Result sh_tracker_set_heading_alignment(TrackerHandle tracker,
                                                                       float yaw_rad);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_get_heading_alignment")]
        internal static extern Result sh_tracker_get_heading_alignment(TrackerHandle tracker,
                                                                       out float yaw_rad);

        [DllImport(Lib, CallingConvention = Cc,
                   EntryPoint = "sh_tracker_align_heading_to_rigid_body")]
        internal static extern Result sh_tracker_align_heading_to_rigid_body(TrackerHandle tracker,
                                                                             Hand hand);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_save_calibration")]
        internal static extern Result sh_tracker_save_calibration(TrackerHandle tracker, byte[] path);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_load_calibration")]
        internal static extern Result sh_tracker_load_calibration(TrackerHandle tracker, byte[] path);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_set_bone_length")]
        internal static extern Result sh_tracker_set_bone_length(TrackerHandle tracker, Hand hand,
                                                                 Segment segment, float length_m);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_get_bone_length")]
        internal static extern Result sh_tracker_get_bone_length(TrackerHandle tracker, Hand hand,
                                                                 Segment segment,
                                                                 out float length_m);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_set_hand_anchor")]
        internal static extern Result sh_tracker_set_hand_anchor(TrackerHandle tracker, Hand hand,
                                                                 ref Vec3 position_m);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_set_flex_thresholds")]
        internal static extern Result sh_tracker_set_flex_thresholds(TrackerHandle tracker,
                                                                     float begin_rad,
                                                                     float end_rad);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_set_timeouts")]
        internal static extern Result sh_tracker_set_timeouts(TrackerHandle tracker, double stale_s,
                                                              double lost_s);

        // Recording and the tracker's filter parameters ---------------------------------------

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_start_recording")]
        internal static extern Result sh_tracker_start_recording(TrackerHandle tracker, byte[] path,
                                                                 byte[] metadata_json);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_stop_recording")]
        internal static extern Result sh_tracker_stop_recording(TrackerHandle tracker);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_get_channel_statistics")]
        internal static extern Result sh_tracker_get_channel_statistics(TrackerHandle tracker,
                                                                        uint channel,
                                                                        ref ChannelStatistics stats);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_reset_channel_statistics")]
        internal static extern Result sh_tracker_reset_channel_statistics(TrackerHandle tracker,
                                                                          uint channel);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_add_output")]
        internal static extern Result sh_tracker_add_output(TrackerHandle tracker, byte[] uri,
                                                            out uint output);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_remove_output")]
        internal static extern Result sh_tracker_remove_output(TrackerHandle tracker, uint output);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_get_output_status")]
        internal static extern Result sh_tracker_get_output_status(TrackerHandle tracker, uint output,
                                                                   ref OutputStatus status);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_recording_open")]
        internal static extern Result sh_recording_open(byte[] path, out IntPtr recording);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_recording_close")]
        internal static extern void sh_recording_close(IntPtr recording);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_recording_get_info")]
        internal static extern Result sh_recording_get_info(IntPtr recording, ref RecordingInfo info);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_recording_get_metadata")]
        internal static extern Result sh_recording_get_metadata(IntPtr recording, byte[] buffer,
                                                                uint capacity, out uint size);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_recording_enumerate_channels")]
        internal static extern Result sh_recording_enumerate_channels(IntPtr recording, uint capacity,
                                                                      out uint count,
                                                                      [In, Out] ChannelInfo[] channels);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_recording_get_imu_samples")]
        internal static extern Result sh_recording_get_imu_samples(IntPtr recording, uint channel,
                                                                   ulong first, uint capacity,
                                                                   out uint count, out ulong total,
                                                                   [Out] RecordedImuSample[] samples);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_recording_get_position_samples")]
        internal static extern Result sh_recording_get_position_samples(IntPtr recording, uint channel,
                                                                        ulong first, uint capacity,
                                                                        out uint count, out ulong total,
                                                                        [Out] RecordedPositionSample[] samples);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_recording_get_damage")]
        internal static extern Result sh_recording_get_damage(IntPtr recording, uint index,
                                                              out RecordingDamage damage);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_get_recording_status")]
        internal static extern Result sh_tracker_get_recording_status(TrackerHandle tracker,
                                                                      ref RecordingStatus status);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_get_recorded_samples")]
        internal static extern Result sh_tracker_get_recorded_samples(TrackerHandle tracker,
                                                                      uint source,
                                                                      out ulong samples);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_set_filter_params")]
        internal static extern Result sh_tracker_set_filter_params(TrackerHandle tracker,
                                                                   ref FilterParams p);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_tracker_get_filter_params")]
        internal static extern Result sh_tracker_get_filter_params(TrackerHandle tracker,
                                                                   ref FilterParams p);

        // Standalone filter (not wrapped; offline use goes through the C API directly) -----------

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_filter_params_init_sized")]
        internal static extern Result sh_filter_params_init_sized(out FilterParams p, uint structSize);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_filter_params_init")]
        internal static extern Result sh_filter_params_init(out FilterParams p);

        // The cube task (docs/cube-task.md) ------------------------------------------------------

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_cube_task_desc_init_sized")]
        internal static extern Result sh_cube_task_desc_init_sized(ref CubeTaskDesc desc, uint struct_size);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_cube_task_create")]
        internal static extern Result sh_cube_task_create(ref CubeTaskDesc desc, out IntPtr task);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_cube_task_destroy")]
        internal static extern void sh_cube_task_destroy(IntPtr task);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_cube_task_update")]
        internal static extern Result sh_cube_task_update(IntPtr task, ref HandPose pose);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_cube_task_handle_event")]
        internal static extern Result sh_cube_task_handle_event(IntPtr task, ref TrackerEvent e);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_cube_task_get_state")]
        internal static extern Result sh_cube_task_get_state(IntPtr task, ref CubeTaskState state);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_cube_task_get_trial")]
        internal static extern Result sh_cube_task_get_trial(IntPtr task, uint index, ref CubeTrial trial);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_cube_task_get_summary")]
        internal static extern Result sh_cube_task_get_summary(IntPtr task, ref CubeSummary summary);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_cube_task_write_csv")]
        internal static extern Result sh_cube_task_write_csv(IntPtr task, byte[] results_csv_path,
                                                             byte[] table1_csv_path);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_cube_name")]
        internal static extern IntPtr sh_cube_name(int red_cube);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_filter_create")]
        internal static extern Result sh_filter_create(ref FilterParams p, out IntPtr filter);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_filter_destroy")]
        internal static extern void sh_filter_destroy(IntPtr filter);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_filter_update")]
        internal static extern Result sh_filter_update(IntPtr filter, float[] gyro_rad_s,
                                                       float[] accel_m_s2, float[] mag_uT,
                                                       double dt_s);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_filter_update_batch")]
        internal static extern Result sh_filter_update_batch(IntPtr filter, uint count,
                                                             float[] gyro_rad_s,
                                                             float[] accel_m_s2, float[] mag_uT,
                                                             double[] dt_s, double fixed_dt_s,
                                                             [Out] Quat[] out_orientation,
                                                             out uint out_processed);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_filter_get_orientation")]
        internal static extern Result sh_filter_get_orientation(IntPtr filter, out Quat q);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_filter_get_params")]
        internal static extern Result sh_filter_get_params(IntPtr filter, ref FilterParams p);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_filter_set_params")]
        internal static extern Result sh_filter_set_params(IntPtr filter, ref FilterParams p);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_filter_get_state")]
        internal static extern Result sh_filter_get_state(IntPtr filter, ref FilterState state);

        [DllImport(Lib, CallingConvention = Cc, EntryPoint = "sh_filter_reset")]
        internal static extern Result sh_filter_reset(IntPtr filter);
    }
}
