// steadyhand — the C API's enums and boundary structs, blittable, in the C layout.
// SPDX-License-Identifier: MIT
//
// Field names are the C names in PascalCase (position_m -> PositionM), so the layout test can
// match them against tests/api/abi_layout.h by rule. Every enum is 32 bits, as in C.
// Plain C# (C# 7.2, no UnityEngine): compiled by Unity and by Mono's mcs in CI.
using System;
using System.Runtime.InteropServices;
using System.Text;

namespace Steadyhand
{
    /// <summary>sh_result: SH_OK = 0, errors negative, a few success codes positive.</summary>
    public enum Result : int
    {
        Ok = 0,
        EventUnavailable = 1,
        ErrorInvalidArgument = -1,
        ErrorInvalidHandle = -2,
        ErrorStructSize = -3,
        ErrorVersionMismatch = -4,
        ErrorNotFound = -5,
        ErrorSizeInsufficient = -6,
        ErrorUnsupported = -7,
        ErrorDevice = -8,
        ErrorOutOfMemory = -9,
        ErrorInternal = -10,
        ErrorInvalidState = -11,
        ErrorUri = -12,
        ErrorUnknownScheme = -13,
        ErrorIo = -14,
        ErrorFormat = -15,
        ErrorTimeout = -16,
        ErrorNotReady = -17,
        ErrorLimit = -18,
    }

    public enum Hand : int
    {
        Left = 0,
        Right = 1,
    }

    /// <summary>The OpenXR hand joints (palm = 0 ... little tip = 25).</summary>
    public enum Segment : int
    {
        None = -1,
        Palm = 0,
        Wrist = 1,
        ThumbMetacarpal = 2,
        ThumbProximal = 3,
        ThumbDistal = 4,
        ThumbTip = 5,
        IndexMetacarpal = 6,
        IndexProximal = 7,
        IndexIntermediate = 8,
        IndexDistal = 9,
        IndexTip = 10,
        MiddleMetacarpal = 11,
        MiddleProximal = 12,
        MiddleIntermediate = 13,
        MiddleDistal = 14,
        MiddleTip = 15,
        RingMetacarpal = 16,
        RingProximal = 17,
        RingIntermediate = 18,
        RingDistal = 19,
        RingTip = 20,
        LittleMetacarpal = 21,
        LittleProximal = 22,
        LittleIntermediate = 23,
        LittleDistal = 24,
        LittleTip = 25,
    }

    /// <summary>Output conventions. Unity components always use <see cref="Unity"/>.</summary>
    public enum Convention : int
    {
        /// <summary>Right-handed, Y up: x east, y up, z south (Godot, OpenXR, Motive).</summary>
        RightHandedYUp = 0,
        /// <summary>Unity: left-handed, Y up; position (x, y, -z), quaternion (-x, -y, z, w).</summary>
        Unity = 1,
        /// <summary>ENU earth frame (x east, y north, z up).</summary>
        Enu = 2,
    }

    /// <summary>sh_filter_mode, plus <see cref="Default"/> for the binding's options.</summary>
    public enum CorrectionMode : int
    {
        /// <summary>
        /// Not a native value, only for <see cref="TrackerOptions"/> and the tracker component:
        /// they leave the mode sh_tracker_desc_init gives (the library's default, Improved
        /// today). A tracker reports the mode it runs in (<see cref="Tracker.GetFilterParams"/>).
        /// </summary>
        Default = -1,
        Off = 0,
        Paper = 1,
        Improved = 2,
    }

    public enum LogLevel : int
    {
        Debug = 0,
        Info = 1,
        Warning = 2,
        Error = 3,
        None = 4,
    }

    [Flags]
    public enum PoseFlags : uint
    {
        None = 0,
        OrientationValid = 1u << 0,
        PositionValid = 1u << 1,
        OrientationTracked = 1u << 2,
        PositionTracked = 1u << 3,
        Inferred = 1u << 4,
        Stale = 1u << 5,
    }

    [Flags]
    public enum HandFlags : uint
    {
        None = 0,
        IndexFlexed = 1u << 0,
        Active = 1u << 1,
    }

    public enum ChannelKind : int
    {
        Imu = 0,
        Position = 1,
        RigidBody = 2,
    }

    [Flags]
    public enum ChannelStateFlags : uint
    {
        None = 0,
        Valid = 1u << 0,
        Stale = 1u << 1,
        HasTruth = 1u << 2,
        Still = 1u << 3,
        Occluded = 1u << 4,
    }

    public enum SourceState : int
    {
        Stopped = 0,
        Connecting = 1,
        Connected = 2,
        Disconnected = 3,
        Failed = 4,
        Finished = 5,
    }

    public enum TrackerEventType : int
    {
        None = 0,
        FlexBegin = 1,
        FlexEnd = 2,
        SourceConnected = 3,
        SourceDisconnected = 4,
        SourceFinished = 5,
        SourceError = 6,
        CalibrationDone = 7,
        ChannelAdded = 8,
        /// <summary>The recording stopped on a write error (Result holds the code).</summary>
        RecordingError = 9,
    }

    public enum BiasAverage : int
    {
        Run = 0,
        Window = 1,
    }

    [Flags]
    public enum FilterStateFlags : uint
    {
        None = 0,
        Initialised = 1u << 0,
        Still = 1u << 1,
        BiasValid = 1u << 2,
    }

    /// <summary>sh_struct_type, for sh_get_struct_size.</summary>
    public enum StructType : int
    {
        Pose = 0,
        HandPose = 1,
        TrackerDesc = 2,
        ChannelInfo = 3,
        ChannelState = 4,
        SourceStatus = 5,
        TrackerEvent = 6,
        FilterParams = 7,
        FilterState = 8,
        RecordingStatus = 9,
        ChannelStatistics = 10,
        OutputStatus = 11,
        RecordingInfo = 12,
        RecordedImuSample = 13,
        RecordedPositionSample = 14,
        RecordingDamage = 15,
        CubeTaskDesc = 16,
        CubeTaskState = 17,
        CubeTrial = 18,
        CubeSummary = 19,
        SerialPortInfo = 20,
    }

    public enum RecordingState : int
    {
        Idle = 0,
        Active = 1,
        Failed = 2,
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct Vec3
    {
        public float X, Y, Z;

        public Vec3(float x, float y, float z)
        {
            X = x;
            Y = y;
            Z = z;
        }

        public override string ToString()
        {
            return string.Format("({0:F4}, {1:F4}, {2:F4})", X, Y, Z);
        }
    }

    /// <summary>Hamilton quaternion, stored x, y, z, w as in C.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct Quat
    {
        public float X, Y, Z, W;

        public Quat(float x, float y, float z, float w)
        {
            X = x;
            Y = y;
            Z = z;
            W = w;
        }

        public static Quat Identity
        {
            get { return new Quat(0f, 0f, 0f, 1f); }
        }

        public override string ToString()
        {
            return string.Format("({0:F4}, {1:F4}, {2:F4}, {3:F4})", X, Y, Z, W);
        }
    }

    /// <summary>sh_pose: one segment's pose, 48 bytes.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct SegmentPose
    {
        /// <summary>Joint origin in metres, in the tracker's convention.</summary>
        public Vec3 PositionM;
        /// <summary>Joint frame to reference frame, in the tracker's convention.</summary>
        public Quat Orientation;
        public PoseFlags Flags;
        /// <summary>Sample time on the tracker clock (ns).</summary>
        public long TimestampNs;
        public ulong Sequence;

        public bool IsOrientationValid
        {
            get { return (Flags & PoseFlags.OrientationValid) != 0; }
        }

        public bool IsPositionValid
        {
            get { return (Flags & PoseFlags.PositionValid) != 0; }
        }
    }

    /// <summary>sh_hand_pose: all 26 segments from one snapshot, 1264 bytes.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public unsafe struct HandPose
    {
        public const int SegmentCount = 26;
        public const int PoseSize = 48;

        /// <summary>26 sh_pose values (26 x 48 bytes); read them with <see cref="GetSegment"/>.</summary>
        public fixed byte Segments[SegmentCount * PoseSize];
        public long TimestampNs;
        public float IndexFlexionRad;
        public HandFlags Flags;

        /// <summary>Copies one segment's pose out (no allocation). Throws on an index out of range.</summary>
        public SegmentPose GetSegment(Segment segment)
        {
            int i = (int)segment;
            if (i < 0 || i >= SegmentCount)
                throw new ArgumentOutOfRangeException("segment");
            fixed (byte* p = Segments)
            {
                return ((SegmentPose*)p)[i];
            }
        }

        public bool IsIndexFlexed
        {
            get { return (Flags & HandFlags.IndexFlexed) != 0; }
        }
    }

    /// <summary>sh_tracker_flags, of <see cref="TrackerDesc.Flags"/>.</summary>
    [Flags]
    public enum TrackerFlags : uint
    {
        None = 0,
        /// <summary>
        /// Every IMU channel also runs the other corrected mode alongside (the uncorrected one
        /// always runs), so <see cref="Tracker.GetHandPoseInMode"/> shows the hand in any mode.
        /// Costs two more filter updates per IMU sample.
        /// </summary>
        CompareModes = 1u << 0,
    }

    /// <summary>sh_tracker_desc, 40 bytes on 64-bit platforms.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct TrackerDesc
    {
        public uint StructSize;
        public uint ApiVersion;
        public Convention Convention;
        public CorrectionMode FilterMode;
        public TrackerFlags Flags;
        public LogLevel LogLevel;
        /// <summary>sh_log_fn; a pointer obtained from Marshal.GetFunctionPointerForDelegate.</summary>
        public IntPtr LogCallback;
        public IntPtr LogUser;
    }

    /// <summary>sh_channel_info, 120 bytes.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public unsafe struct ChannelInfo
    {
        public uint StructSize;
        public uint Id;
        public uint Source;
        public ChannelKind Kind;
        /// <summary>Bound hand; 2 (SH_HAND_COUNT) when unbound.</summary>
        public Hand Hand;
        public Segment Segment;
        public fixed byte Name[64];
        public fixed byte Serial[32];

        public bool IsBound
        {
            get { return Segment != Segment.None && (int)Hand < 2; }
        }

        public string GetName()
        {
            fixed (byte* p = Name) return Utf8.FromFixed(p, 64);
        }

        public string GetSerial()
        {
            fixed (byte* p = Serial) return Utf8.FromFixed(p, 32);
        }
    }

    /// <summary>sh_channel_state, 184 bytes.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public unsafe struct ChannelState
    {
        public uint StructSize;
        public uint Id;
        public ChannelKind Kind;
        public ChannelStateFlags Flags;
        public long TimestampNs;
        public ulong Samples;
        public Quat Orientation;
        public Quat OrientationUncorrected;
        public Quat OrientationTruth;
        public Vec3 PositionM;
        public Vec3 PositionTruthM;
        public Vec3 GyroBiasRadS;
        public Vec3 GyroBiasTruthRadS;
        public Vec3 GyroRadS;
        public Vec3 AccelMS2;
        public Vec3 MagUT;
        public float StillnessAlpha;
        public float CorrectionGravityRad;
        public float CorrectionMagRad;
        public fixed uint Reserved[2];
    }

    /// <summary>sh_source_status, 736 bytes.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public unsafe struct SourceStatus
    {
        public uint StructSize;
        public uint Id;
        public SourceState State;
        public uint ChannelCount;
        public double SampleRateHz;
        public ulong Packets;
        public ulong Errors;
        public ulong ChecksumErrors;
        public ulong Resyncs;
        public ulong DroppedBytes;
        public ulong DroppedFrames;
        public ulong MalformedPackets;
        public ulong Reconnects;
        public long LastSampleNs;
        public fixed byte Uri[256];
        public fixed byte Device[64];
        public fixed byte Firmware[64];
        public fixed byte LastError[256];

        public string GetUri()
        {
            fixed (byte* p = Uri) return Utf8.FromFixed(p, 256);
        }

        public string GetDevice()
        {
            fixed (byte* p = Device) return Utf8.FromFixed(p, 64);
        }

        public string GetFirmware()
        {
            fixed (byte* p = Firmware) return Utf8.FromFixed(p, 64);
        }

        public string GetLastError()
        {
            fixed (byte* p = LastError) return Utf8.FromFixed(p, 256);
        }
    }

    /// <summary>sh_event, 40 bytes.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct TrackerEvent
    {
        public TrackerEventType Type;
        public Hand Hand;
        public uint Source;
        public uint Channel;
        public long TimestampNs;
        /// <summary>Flex events: index flexion in rad.</summary>
        public float Value;
        public Result Result;
        public ulong Sequence;
    }

    /// <summary>sh_filter_params, 64 bytes (standalone filter).</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct FilterParams
    {
        public uint StructSize;
        public CorrectionMode Mode;
        public Convention EarthFrame;
        public BiasAverage BiasAverage;
        public float BiasWindowS;
        public float StillGyroThresholdRadS;
        public float StillAccelThresholdMS2;
        public float AlphaStill;
        public float AlphaMoving;
        public float AlphaGyroScaleRadS;
        public float AlphaAccelScaleMS2;
        public float GravityMS2;
        public float InitTimeoutS;
        public float ImprovedTiltTauS;
        public float ImprovedHeadingTauS;
        public float ImprovedBiasTauS;
        public float ImprovedAccLowpassTauS;
        public float ImprovedMotionBiasTauS;
        public float ImprovedAccRejectMS2;
        public float ImprovedAccRejectMaxS;
        public float ImprovedMagNormTolerance;
        public float ImprovedMagDipToleranceRad;
        public float ImprovedMagRejectMaxS;
        public float ImprovedStillGainBoost;
    }

    /// <summary>sh_filter_state, 128 bytes (standalone filter).</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct FilterState
    {
        public uint StructSize;
        public FilterStateFlags Flags;
        public ulong Samples;
        public Quat Orientation;
        public Quat OrientationGyro;
        public Quat CorrectionGravity;
        public Quat CorrectionMag;
        public Vec3 GyroBiasRadS;
        public float StillnessAlpha;
        public float CorrectionGravityRad;
        public float CorrectionMagRad;
        public Vec3 GravityRefMS2;
        public Vec3 MagRefUT;
    }

    /// <summary>sh_latency_stats, 40 bytes: one stage of a channel's latency, in ns.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct LatencyStats
    {
        public ulong Count;
        public long LastNs;
        public long P50Ns;
        public long P99Ns;
        public long MaxNs;
    }

    /// <summary>sh_channel_statistics, 280 bytes: how old a channel's data is, and why.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct ChannelStatistics
    {
        public uint StructSize;
        public uint Id;
        public ulong Samples;
        public ulong SequenceGaps;
        public long LastSampleNs;
        public long LastPublishedNs;
        public LatencyStats TransportWait;
        public LatencyStats Decode;
        public LatencyStats Filter;
        public LatencyStats Solve;
        public LatencyStats Publish;
        public LatencyStats Total;
    }

    /// <summary>sh_recording_status, 568 bytes.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public unsafe struct RecordingStatus
    {
        public uint StructSize;
        public RecordingState State;
        public Result Error;
        public uint Reserved;
        public ulong Records;
        public ulong Samples;
        public ulong DroppedSamples;
        public ulong BytesWritten;
        public long StartedNs;
        public fixed byte Path[256];
        public fixed byte LastError[256];

        public string GetPath()
        {
            fixed (byte* p = Path) return Utf8.FromFixed(p, 256);
        }

        public string GetLastError()
        {
            fixed (byte* p = LastError) return Utf8.FromFixed(p, 256);
        }
    }

    /// <summary>sh_output_status, 600 bytes: a pose output's counters (docs/vmc.md).</summary>
    [StructLayout(LayoutKind.Sequential)]
    public unsafe struct OutputStatus
    {
        public uint StructSize;
        public uint Id;
        public Result LastResult;
        public uint Reserved;
        public double RateHz;
        public ulong Ticks;
        public ulong MissedTicks;
        public ulong Messages;
        public ulong Datagrams;
        public ulong Bytes;
        public ulong SendErrors;
        public long StartedNs;
        public long LastSendNs;
        public fixed byte Uri[256];
        public fixed byte LastError[256];

        public string GetUri()
        {
            fixed (byte* p = Uri) return Utf8.FromFixed(p, 256);
        }

        public string GetLastError()
        {
            fixed (byte* p = LastError) return Utf8.FromFixed(p, 256);
        }
    }

    /// <summary>sh_recording_info, 64 bytes: what a recording holds.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct RecordingInfo
    {
        public uint StructSize;
        public uint FormatVersion;
        public uint ChannelCount;
        public uint DamageCount;
        public ulong Records;
        public ulong ImuSamples;
        public ulong PositionSamples;
        public ulong DamagedBytes;
        public ulong MalformedSamples;
        public uint Complete;
        public uint Reserved;
    }

    /// <summary>sh_recorded_imu_sample, 104 bytes: one raw IMU sample as recorded.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct RecordedImuSample
    {
        public long TimeNs;
        public long DeviceTimeNs;
        public long ArrivalNs;
        public ulong DeviceSequence;
        public Vec3 GyroRadS;
        public Vec3 AccelMS2;
        public Vec3 MagUT;
        public uint Flags;
        public Quat Truth;
        public Vec3 BiasTruthRadS;
        public uint Reserved;
    }

    /// <summary>sh_recorded_position_sample, 80 bytes: one optical frame as recorded.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct RecordedPositionSample
    {
        public long TimeNs;
        public long DeviceTimeNs;
        public long ArrivalNs;
        public ulong DeviceSequence;
        public Vec3 PositionM;
        public uint Flags;
        public Quat Orientation;
        public Vec3 PositionTruthM;
        public uint Reserved;
    }

    /// <summary>sh_recording_damage, 24 bytes: a damaged region the reader skipped.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct RecordingDamage
    {
        public ulong Offset;
        public ulong Length;
        public uint AtEnd;
        public uint Reserved;
    }

    /// <summary>sh_cube_phase: where a cube task is (docs/cube-task.md).</summary>
    public enum CubePhase : int
    {
        WaitingForHand = 0,
        Blue = 1,
        Red = 2,
        Done = 3,
    }

    /// <summary>sh_cube_role: what the shown cube is, for its colour.</summary>
    public enum CubeRole : int
    {
        None = 0,
        /// <summary>The blue start cube.</summary>
        Start = 1,
        /// <summary>A red cube.</summary>
        Target = 2,
    }

    /// <summary>sh_cube_task_flags.</summary>
    [Flags]
    public enum CubeTaskFlags : uint
    {
        None = 0,
        Touching = 1u << 0,
        Flexed = 1u << 1,
    }

    /// <summary>sh_cube_task_desc, 88 bytes: a cube task's settings (growable, input).</summary>
    [StructLayout(LayoutKind.Sequential)]
    public unsafe struct CubeTaskDesc
    {
        public uint StructSize;
        public uint Trials;
        public Hand Hand;
        public Convention Convention;
        public float CubeEdgeM;
        public float CubeDistanceM;
        public fixed byte SubjectId[64];

        public string GetSubjectId()
        {
            fixed (byte* p = SubjectId) return Utf8.FromFixed(p, 64);
        }

        /// <summary>Sets the subject id (UTF-8, truncated to 63 bytes).</summary>
        public void SetSubjectId(string id)
        {
            byte[] b = Utf8.ToNative(id ?? "");
            fixed (byte* p = SubjectId)
            {
                int n = Math.Min(b.Length - 1, 63);
                for (int i = 0; i < 64; ++i)
                    p[i] = i < n ? b[i] : (byte)0;
            }
        }
    }

    /// <summary>sh_cube_task_state, 272 bytes: what a front end renders of a cube task.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public unsafe struct CubeTaskState
    {
        public uint StructSize;
        public CubePhase Phase;
        /// <summary>0 - 4 while a red cube is shown, else -1.</summary>
        public int RedCube;
        public uint Trial;
        public uint Trials;
        public uint TrialsDone;
        public uint Acquisitions;
        public uint FlexEvents;
        public CubeTaskFlags Flags;
        public CubeRole CubeRole;
        /// <summary>The shown cube's centre, in the tracker's convention.</summary>
        public Vec3 CubeCentreM;
        public float CubeEdgeM;
        public Vec3 OriginM;
        public Vec3 TouchPointM;
        public uint TimesCount;
        public uint Reserved;
        public fixed double TimesS[5];
        public double LastTimeS;
        public long LastAcquiredNs;
        public fixed byte Prompt[128];

        public bool IsTouching
        {
            get { return (Flags & CubeTaskFlags.Touching) != 0; }
        }

        public bool IsFlexed
        {
            get { return (Flags & CubeTaskFlags.Flexed) != 0; }
        }

        /// <summary>What to tell the participant.</summary>
        public string GetPrompt()
        {
            fixed (byte* p = Prompt) return Utf8.FromFixed(p, 128);
        }

        public double GetTime(int redCube)
        {
            fixed (double* p = TimesS) return redCube >= 0 && redCube < 5 ? p[redCube] : 0.0;
        }
    }

    /// <summary>sh_cube_trial, 72 bytes: one completed trial.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public unsafe struct CubeTrial
    {
        public uint StructSize;
        public uint Trial;
        public fixed double TimeS[5];
        public double TotalS;
        public long StartedNs;
        public long FinishedNs;

        public double GetTime(int redCube)
        {
            fixed (double* p = TimeS) return redCube >= 0 && redCube < 5 ? p[redCube] : 0.0;
        }
    }

    /// <summary>sh_cube_stat, 40 bytes: one column of Table 1.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct CubeStat
    {
        public uint N;
        public uint Reserved;
        public double MeanS;
        public double SdS;
        public double MinS;
        public double MaxS;
    }

    /// <summary>sh_cube_summary, 248 bytes: the paper's Table 1 over the completed trials.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct CubeSummary
    {
        public uint StructSize;
        public uint Trials;
        /// <summary>Per red cube: front, left, right, up, down.</summary>
        [MarshalAs(UnmanagedType.ByValArray, SizeConst = 5)]
        public CubeStat[] Cube;
        public CubeStat Total;
    }

    /// <summary>sh_serial_port_flags.</summary>
    [Flags]
    public enum SerialPortFlags : uint
    {
        None = 0,
        /// <summary>A USB device: UsbVid and UsbPid are known.</summary>
        Usb = 1u << 0,
        /// <summary>Yost Labs' USB vendor id (0x2476): a 3-Space sensor.</summary>
        Yost = 1u << 1,
        /// <summary>A Yost 3-Space 3.0 device (docs/yost.md): this library cannot drive it.</summary>
        YostV3 = 1u << 2,
    }

    /// <summary>sh_serial_port_info, 464 bytes: one serial port of this machine (growable).</summary>
    [StructLayout(LayoutKind.Sequential)]
    public unsafe struct SerialPortInfo
    {
        public uint StructSize;
        public SerialPortFlags Flags;
        public ushort UsbVid;
        public ushort UsbPid;
        public uint Reserved;
        public fixed byte Path[256];
        public fixed byte Description[128];
        public fixed byte SerialNumber[64];

        /// <summary>"/dev/ttyACM0", "COM3": the PATH of "yost:PATH?segment=..".</summary>
        public string GetPath()
        {
            fixed (byte* p = Path) return Utf8.FromFixed(p, 256);
        }

        public string GetDescription()
        {
            fixed (byte* p = Description) return Utf8.FromFixed(p, 128);
        }

        public string GetSerialNumber()
        {
            fixed (byte* p = SerialNumber) return Utf8.FromFixed(p, 64);
        }
    }

    /// <summary>UTF-8 helpers for the C strings that cross the ABI.</summary>
    internal static unsafe class Utf8
    {
        /// <summary>A NUL-terminated UTF-8 byte array for a C string argument.</summary>
        public static byte[] ToNative(string s)
        {
            if (s == null)
                return null;
            int n = Encoding.UTF8.GetByteCount(s);
            var bytes = new byte[n + 1];
            Encoding.UTF8.GetBytes(s, 0, s.Length, bytes, 0);
            return bytes;
        }

        public static string FromPtr(IntPtr p)
        {
            if (p == IntPtr.Zero)
                return null;
            byte* b = (byte*)p;
            int n = 0;
            while (b[n] != 0)
                ++n;
            return new string((sbyte*)b, 0, n, Encoding.UTF8);
        }

        public static string FromFixed(byte* b, int capacity)
        {
            int n = 0;
            while (n < capacity && b[n] != 0)
                ++n;
            return new string((sbyte*)b, 0, n, Encoding.UTF8);
        }
    }
}
