// steadyhand — the tracker: sources, start/stop, calibration, poses, events, status, log.
// SPDX-License-Identifier: MIT
//
// A thin wrapper over sh_tracker. It converts result codes into exceptions (configuration
// calls) or bools (Try-methods, per-frame reads); it does no pose math: the core hands out
// poses in the convention asked for (Unity components use Convention.Unity).
// Plain C# (C# 7.2, no UnityEngine): compiled by Unity and by Mono's mcs in CI.
using System;
using System.Collections.Generic;
using System.Runtime.InteropServices;
using System.Threading;
using AOT;
using Steadyhand.Interop;

namespace Steadyhand
{
    /// <summary>How a tracker is created.</summary>
    public sealed class TrackerOptions
    {
        public Convention Convention = Convention.Unity;
        /// <summary>
        /// <see cref="CorrectionMode.Default"/>: the library's default (sh_tracker_desc_init);
        /// anything else is the caller's explicit choice. The tracker's mode reads back through
        /// <see cref="Tracker.GetFilterParams"/>.
        /// </summary>
        public CorrectionMode CorrectionMode = CorrectionMode.Default;
        /// <summary>
        /// Runs every correction mode alongside the tracker's own on the same samples
        /// (SH_TRACKER_COMPARE_MODES), so <see cref="Tracker.GetHandPoseInMode"/> can show the
        /// hand in any of them at once. Costs two more filter updates per IMU sample. Without it
        /// only the tracker's own mode and the uncorrected one can be read.
        /// </summary>
        public bool CompareModes;
        /// <summary>Least severe native log level queued for <see cref="Tracker.TryDequeueLog"/>.</summary>
        public LogLevel LogLevel = LogLevel.Warning;
        /// <summary>Log messages kept until dequeued; beyond it the oldest are dropped and counted.</summary>
        public int LogCapacity = 256;
    }

    /// <summary>One native log message, queued on the thread that logged it.</summary>
    public struct LogMessage
    {
        public LogLevel Level;
        public string Text;
        /// <summary>Managed id of the thread that logged (a driver thread, or the caller's).</summary>
        public int ThreadId;
        /// <summary>The tracker clock when it was queued.</summary>
        public long TimeNs;
    }

    /// <summary>Log messages from native threads; the callback only enqueues here.</summary>
    internal sealed class LogQueue
    {
        private readonly object _lock = new object();
        private readonly Queue<LogMessage> _queue;
        private readonly int _capacity;
        private long _dropped;

        public LogQueue(int capacity)
        {
            _capacity = Math.Max(1, capacity);
            _queue = new Queue<LogMessage>(_capacity);
        }

        public long Dropped
        {
            get { return Interlocked.Read(ref _dropped); }
        }

        public void Enqueue(LogLevel level, string text)
        {
            var m = new LogMessage
            {
                Level = level,
                Text = text ?? string.Empty,
                ThreadId = Thread.CurrentThread.ManagedThreadId,
                TimeNs = NativeMethods.sh_get_time_ns(),
            };
            lock (_lock)
            {
                if (_queue.Count >= _capacity)
                {
                    _queue.Dequeue();
                    Interlocked.Increment(ref _dropped);
                }
                _queue.Enqueue(m);
            }
        }

        public bool TryDequeue(out LogMessage m)
        {
            lock (_lock)
            {
                if (_queue.Count == 0)
                {
                    m = default(LogMessage);
                    return false;
                }
                m = _queue.Dequeue();
                return true;
            }
        }
    }

    /// <summary>
    /// An sh_tracker. Create, add sources by URI ("sim:", "yost:/dev/ttyACM0?segment=palm",
    /// "natnet://host"), Start, read poses every frame, Dispose (joins every native thread).
    /// Configuration calls must come from one thread at a time (the main thread in Unity);
    /// pose, status and event reads may come from any thread.
    /// </summary>
    public sealed class Tracker : IDisposable
    {
        // Kept in a static field for as long as native code may call it (the whole domain).
        private static readonly NativeMethods.LogCallback s_logCallback = OnNativeLog;
        private static readonly IntPtr s_logCallbackPtr =
            Marshal.GetFunctionPointerForDelegate(s_logCallback);

        private static readonly object s_liveLock = new object();
        private static readonly List<Tracker> s_live = new List<Tracker>();

        private readonly TrackerHandle _handle;
        private readonly LogQueue _log;
        private readonly List<uint> _sources = new List<uint>();
        private readonly Convention _convention;

        public Tracker() : this(new TrackerOptions())
        {
        }

        public Tracker(TrackerOptions options)
        {
            if (options == null)
                throw new ArgumentNullException("options");
            TrackerDesc desc;
            Library.Check(NativeMethods.sh_tracker_desc_init_sized(
                              out desc, (uint)Marshal.SizeOf(typeof(TrackerDesc))),
                          "sh_tracker_desc_init_sized");
            // The binding's own API version: the library refuses a binding it cannot serve.
            desc.ApiVersion = Library.BindingApiVersion;
            desc.Convention = options.Convention;
            if (options.CorrectionMode != CorrectionMode.Default)
                desc.FilterMode = options.CorrectionMode;
            if (options.CompareModes)
                desc.Flags |= TrackerFlags.CompareModes;
            desc.LogLevel = options.LogLevel;
            _log = new LogQueue(options.LogCapacity);
            GCHandle user = GCHandle.Alloc(_log);
            desc.LogCallback = s_logCallbackPtr;
            desc.LogUser = GCHandle.ToIntPtr(user);
            IntPtr raw;
            Result r = NativeMethods.sh_tracker_create(ref desc, out raw);
            if ((int)r < 0)
            {
                string message = Library.LastErrorMessage();
                user.Free();
                throw new SteadyhandException(r, "sh_tracker_create", message);
            }
            _handle = new TrackerHandle(raw, user);
            _convention = options.Convention;
            lock (s_liveLock)
                s_live.Add(this);
        }

        /// <summary>The convention every pose of this tracker is in.</summary>
        public Convention Convention
        {
            get { return _convention; }
        }

        public bool IsDisposed
        {
            get { return _handle.IsClosed; }
        }

        /// <summary>Stops and joins every native thread of this tracker and frees it. Idempotent.</summary>
        public void Dispose()
        {
            lock (s_liveLock)
                s_live.Remove(this);
            _handle.Dispose();
        }

        /// <summary>
        /// Disposes every tracker still alive in this domain: the editor calls it on play-mode
        /// exit and before a domain reload (native plugins are never unloaded, so their threads
        /// would outlive the managed objects that own them).
        /// </summary>
        public static int DisposeAll()
        {
            Tracker[] all;
            lock (s_liveLock)
            {
                all = s_live.ToArray();
                s_live.Clear();
            }
            foreach (var t in all)
                t._handle.Dispose();
            return all.Length;
        }

        /// <summary>Trackers created and not yet disposed.</summary>
        public static int LiveCount
        {
            get
            {
                lock (s_liveLock)
                    return s_live.Count;
            }
        }

        private TrackerHandle H
        {
            get
            {
                if (_handle.IsClosed)
                    throw new ObjectDisposedException("Tracker");
                return _handle;
            }
        }

        // Sources and lifecycle ---------------------------------------------------------------

        /// <summary>Opens a source from a URI (docs/uris.md). Throws with the library's message.</summary>
        public uint AddSource(string uri)
        {
            if (uri == null)
                throw new ArgumentNullException("uri");
            uint id;
            Library.Check(NativeMethods.sh_tracker_add_source(H, Utf8.ToNative(uri), out id),
                          "sh_tracker_add_source");
            _sources.Add(id);
            return id;
        }

        /// <summary>AddSource without exceptions; <paramref name="error"/> holds the library's message.</summary>
        public bool TryAddSource(string uri, out uint source, out string error)
        {
            source = 0xFFFFFFFFu;
            error = null;
            if (uri == null)
            {
                error = "uri is null";
                return false;
            }
            Result r = NativeMethods.sh_tracker_add_source(H, Utf8.ToNative(uri), out source);
            if ((int)r < 0)
            {
                error = Library.ResultName(r) + ": " + Library.LastErrorMessage();
                return false;
            }
            _sources.Add(source);
            return true;
        }

        public void RemoveSource(uint source)
        {
            Library.Check(NativeMethods.sh_tracker_remove_source(H, source), "sh_tracker_remove_source");
            _sources.Remove(source);
        }

        /// <summary>Ids of the sources added through this object (in order).</summary>
        public IList<uint> Sources
        {
            get { return _sources.AsReadOnly(); }
        }

        public void Start()
        {
            Library.Check(NativeMethods.sh_tracker_start(H), "sh_tracker_start");
        }

        public void Stop()
        {
            Library.Check(NativeMethods.sh_tracker_stop(H), "sh_tracker_stop");
        }

        /// <summary>
        /// Steps a stepped recording ("replay:FILE?speed=step") by up to maxSamples samples
        /// (sh_tracker_step_source); returns how many were pushed, 0 once it has finished.
        /// Read poses and events between steps to see every recorded sample.
        /// </summary>
        public uint StepSource(uint sourceId, uint maxSamples)
        {
            uint n;
            Library.Check(NativeMethods.sh_tracker_step_source(H, sourceId, maxSamples, out n),
                          "sh_tracker_step_source");
            return n;
        }

        public bool IsRunning
        {
            get { return !_handle.IsClosed && NativeMethods.sh_tracker_is_running(_handle) == 1; }
        }

        // Per-frame reads: no allocation, no exception ------------------------------------------

        /// <summary>
        /// Reads one segment's pose. False if the tracker is disposed, the arguments are invalid,
        /// or the pose has no valid orientation yet (then <paramref name="pose"/> has its flags).
        /// </summary>
        public bool TryGetSegmentPose(Hand hand, Segment segment, out SegmentPose pose)
        {
            if (_handle.IsClosed)
            {
                pose = default(SegmentPose);
                return false;
            }
            return NativeMethods.sh_tracker_get_segment_pose(_handle, hand, segment, out pose) ==
                       Result.Ok &&
                   (pose.Flags & PoseFlags.OrientationValid) != 0;
        }

        /// <summary>Reads all 26 segments from one snapshot. False as for TryGetSegmentPose.</summary>
        public bool TryGetHandPose(Hand hand, out HandPose handPose)
        {
            if (_handle.IsClosed)
            {
                handPose = default(HandPose);
                return false;
            }
            return NativeMethods.sh_tracker_get_hand_pose(_handle, hand, out handPose) == Result.Ok &&
                   (handPose.Flags & HandFlags.Active) != 0;
        }

        /// <summary>Reads one segment's pose; throws on an invalid argument or a disposed tracker.</summary>
        public SegmentPose GetSegmentPose(Hand hand, Segment segment)
        {
            SegmentPose p;
            Library.Check(NativeMethods.sh_tracker_get_segment_pose(H, hand, segment, out p),
                          "sh_tracker_get_segment_pose");
            return p;
        }

        public HandPose GetHandPose(Hand hand)
        {
            HandPose p;
            Library.Check(NativeMethods.sh_tracker_get_hand_pose(H, hand, out p),
                          "sh_tracker_get_hand_pose");
            return p;
        }

        /// <summary>
        /// Reads the hand as correction mode <paramref name="mode"/> sees it, from the same
        /// samples as the tracker's own mode (sh_tracker_get_hand_pose_in_mode): the tracker's own
        /// mode gives <see cref="GetHandPose"/>'s hand, the uncorrected mode always works, the
        /// other corrected mode needs <see cref="TrackerOptions.CompareModes"/> (else throws
        /// with Result.ErrorInvalidState). A hand with no data is not an error: its flags are 0.
        /// Not wait-free (it solves the hand: a few microseconds).
        /// </summary>
        public HandPose GetHandPoseInMode(Hand hand, CorrectionMode mode)
        {
            HandPose p;
            Library.Check(NativeMethods.sh_tracker_get_hand_pose_in_mode(H, hand, mode, out p),
                          "sh_tracker_get_hand_pose_in_mode");
            return p;
        }

        /// <summary>GetHandPoseInMode without exceptions. False as for TryGetHandPose, or when
        /// the mode cannot be read (see GetHandPoseInMode).</summary>
        public bool TryGetHandPoseInMode(Hand hand, CorrectionMode mode, out HandPose handPose)
        {
            if (_handle.IsClosed)
            {
                handPose = default(HandPose);
                return false;
            }
            return NativeMethods.sh_tracker_get_hand_pose_in_mode(_handle, hand, mode, out handPose) ==
                       Result.Ok &&
                   (handPose.Flags & HandFlags.Active) != 0;
        }

        /// <summary>Ground truth where the source knows it (the simulator); false otherwise.</summary>
        public bool TryGetSegmentTruth(Hand hand, Segment segment, out SegmentPose pose)
        {
            if (_handle.IsClosed)
            {
                pose = default(SegmentPose);
                return false;
            }
            return NativeMethods.sh_tracker_get_segment_truth(_handle, hand, segment, out pose) ==
                   Result.Ok;
        }

        /// <summary>All 26 segments' ground truth from one solve, where the source knows it (the
        /// simulator); false otherwise. Prefer it to 26 TryGetSegmentTruth calls, each of which
        /// solves the whole hand.</summary>
        public bool TryGetHandTruth(Hand hand, out HandPose handPose)
        {
            if (_handle.IsClosed)
            {
                handPose = default(HandPose);
                return false;
            }
            return NativeMethods.sh_tracker_get_hand_truth(_handle, hand, out handPose) == Result.Ok;
        }

        // Channels, status, events ---------------------------------------------------------------

        public ChannelInfo[] GetChannels()
        {
            uint count;
            Result r = NativeMethods.sh_tracker_enumerate_channels(H, 0, out count, null);
            if (r != Result.ErrorSizeInsufficient)
                Library.Check(r, "sh_tracker_enumerate_channels");
            while (true)
            {
                var list = new ChannelInfo[count];
                for (int i = 0; i < list.Length; ++i)
                    list[i].StructSize = (uint)Marshal.SizeOf(typeof(ChannelInfo));
                uint capacity = count;
                r = NativeMethods.sh_tracker_enumerate_channels(H, capacity, out count, list);
                if (r == Result.ErrorSizeInsufficient)
                    continue;  // a channel appeared in between
                Library.Check(r, "sh_tracker_enumerate_channels");
                if (count < capacity)
                    Array.Resize(ref list, (int)count);
                return list;
            }
        }

        public void BindChannel(uint channel, Hand hand, Segment segment)
        {
            Library.Check(NativeMethods.sh_tracker_bind_channel(H, channel, hand, segment),
                          "sh_tracker_bind_channel");
        }

        public ChannelState GetChannelState(uint channel)
        {
            var s = new ChannelState();
            s.StructSize = (uint)Marshal.SizeOf(typeof(ChannelState));
            Library.Check(NativeMethods.sh_tracker_get_channel_state(H, channel, ref s),
                          "sh_tracker_get_channel_state");
            return s;
        }

        /// <summary>How old the channel's data is and why: per-stage latency (transport wait,
        /// decode, filter, solve, publish, total) and sequence gaps. For displays, not per
        /// frame per segment (about a microsecond).</summary>
        public ChannelStatistics GetChannelStatistics(uint channel)
        {
            var s = new ChannelStatistics();
            s.StructSize = (uint)Marshal.SizeOf(typeof(ChannelStatistics));
            Library.Check(NativeMethods.sh_tracker_get_channel_statistics(H, channel, ref s),
                          "sh_tracker_get_channel_statistics");
            return s;
        }

        /// <summary>Forgets the statistics of one channel, or of all with uint.MaxValue.</summary>
        public void ResetChannelStatistics(uint channel)
        {
            Library.Check(NativeMethods.sh_tracker_reset_channel_statistics(H, channel),
                          "sh_tracker_reset_channel_statistics");
        }

        public SourceStatus GetSourceStatus(uint source)
        {
            SourceStatus s;
            if (!TryGetSourceStatus(source, out s))
                Library.Check(Result.ErrorNotFound, "sh_tracker_get_source_status");
            return s;
        }

        public bool TryGetSourceStatus(uint source, out SourceStatus status)
        {
            status = new SourceStatus();
            status.StructSize = (uint)Marshal.SizeOf(typeof(SourceStatus));
            if (_handle.IsClosed)
                return false;
            Result r = NativeMethods.sh_tracker_get_source_status(_handle, source, ref status);
            if (r == Result.Ok)
                return true;
            if (r != Result.ErrorNotFound)
                Library.Check(r, "sh_tracker_get_source_status");
            return false;
        }

        /// <summary>Takes the oldest event; false when the queue is empty (or disposed).</summary>
        public bool TryPollEvent(out TrackerEvent ev)
        {
            if (_handle.IsClosed)
            {
                ev = default(TrackerEvent);
                return false;
            }
            return NativeMethods.sh_tracker_poll_event(_handle, out ev) == Result.Ok;
        }

        // Log -------------------------------------------------------------------------------------

        /// <summary>Takes the oldest queued native log message (call from the main thread).</summary>
        public bool TryDequeueLog(out LogMessage message)
        {
            return _log.TryDequeue(out message);
        }

        /// <summary>Messages dropped because the queue was full.</summary>
        public long DroppedLogMessages
        {
            get { return _log.Dropped; }
        }

        [MonoPInvokeCallback(typeof(NativeMethods.LogCallback))]
        private static void OnNativeLog(IntPtr user, LogLevel level, IntPtr message)
        {
            // Called on driver threads: only enqueue; never let an exception unwind into C.
            try
            {
                if (user == IntPtr.Zero)
                    return;
                var queue = GCHandle.FromIntPtr(user).Target as LogQueue;
                if (queue != null)
                    queue.Enqueue(level, Utf8.FromPtr(message));
            }
            catch (Exception)
            {
            }
        }

        // Calibration and skeleton ------------------------------------------------------------

        /// <summary>Flat-hand tare (docs/calibration.md); the tracker must be running.</summary>
        public void CalibrateFlatHand(Hand hand, bool setHeading)
        {
            Library.Check(NativeMethods.sh_tracker_calibrate_flat_hand(H, hand, setHeading ? 1 : 0),
                          "sh_tracker_calibrate_flat_hand");
        }

        public bool TryCalibrateFlatHand(Hand hand, bool setHeading, out string error)
        {
            Result r = NativeMethods.sh_tracker_calibrate_flat_hand(H, hand, setHeading ? 1 : 0);
            error = (int)r < 0 ? Library.ResultName(r) + ": " + Library.LastErrorMessage() : null;
            return (int)r >= 0;
        }

        public void ResetCalibration(Hand hand)
        {
            Library.Check(NativeMethods.sh_tracker_reset_calibration(H, hand),
                          "sh_tracker_reset_calibration");
        }

        public void SetMounting(uint channel, Quat segmentToSensor)
        {
            Library.Check(NativeMethods.sh_tracker_set_mounting(H, channel, ref segmentToSensor),
                          "sh_tracker_set_mounting");
        }

        public Quat GetMounting(uint channel)
        {
            Quat q;
            Library.Check(NativeMethods.sh_tracker_get_mounting(H, channel, out q),
                          "sh_tracker_get_mounting");
            return q;
        }

        /// <summary>Heading alignment, radians CCW seen from above (IMU earth -> tracking frame).</summary>
        public float HeadingAlignmentRad
        {
            get
            {
                float yaw;
                Library.Check(NativeMethods.sh_tracker_get_heading_alignment(H, out yaw),
                              "sh_tracker_get_heading_alignment");
                return yaw;
            }
            set
            {
                Library.Check(NativeMethods.sh_tracker_set_heading_alignment(H, value),
                              "sh_tracker_set_heading_alignment");
            }
        }

        public void AlignHeadingToRigidBody(Hand hand)
        {
            Library.Check(NativeMethods.sh_tracker_align_heading_to_rigid_body(H, hand),
                          "sh_tracker_align_heading_to_rigid_body");
        }

        public void SaveCalibration(string path)
        {
            if (path == null)
                throw new ArgumentNullException("path");
            Library.Check(NativeMethods.sh_tracker_save_calibration(H, Utf8.ToNative(path)),
                          "sh_tracker_save_calibration");
        }

        public void LoadCalibration(string path)
        {
            if (path == null)
                throw new ArgumentNullException("path");
            Library.Check(NativeMethods.sh_tracker_load_calibration(H, Utf8.ToNative(path)),
                          "sh_tracker_load_calibration");
        }

        public void SetBoneLength(Hand hand, Segment segment, float lengthM)
        {
            Library.Check(NativeMethods.sh_tracker_set_bone_length(H, hand, segment, lengthM),
                          "sh_tracker_set_bone_length");
        }

        public float GetBoneLength(Hand hand, Segment segment)
        {
            float m;
            Library.Check(NativeMethods.sh_tracker_get_bone_length(H, hand, segment, out m),
                          "sh_tracker_get_bone_length");
            return m;
        }

        /// <summary>Where the wrist sits with no position channel, in this tracker's convention.</summary>
        public void SetHandAnchor(Hand hand, Vec3 positionM)
        {
            Library.Check(NativeMethods.sh_tracker_set_hand_anchor(H, hand, ref positionM),
                          "sh_tracker_set_hand_anchor");
        }

        public void SetFlexThresholds(float beginRad, float endRad)
        {
            Library.Check(NativeMethods.sh_tracker_set_flex_thresholds(H, beginRad, endRad),
                          "sh_tracker_set_flex_thresholds");
        }

        public void SetTimeouts(double staleS, double lostS)
        {
            Library.Check(NativeMethods.sh_tracker_set_timeouts(H, staleS, lostS),
                          "sh_tracker_set_timeouts");
        }

        // Filter parameters and recording --------------------------------------------------------

        /// <summary>The defaults of sh_filter_params_init (a starting point for SetFilterParams).</summary>
        public static FilterParams DefaultFilterParams()
        {
            FilterParams p;
            Library.Check(NativeMethods.sh_filter_params_init_sized(
                              out p, (uint)Marshal.SizeOf(typeof(FilterParams))),
                          "sh_filter_params_init_sized");
            return p;
        }

        public FilterParams GetFilterParams()
        {
            var p = new FilterParams();
            p.StructSize = (uint)Marshal.SizeOf(typeof(FilterParams));
            Library.Check(NativeMethods.sh_tracker_get_filter_params(H, ref p),
                          "sh_tracker_get_filter_params");
            return p;
        }

        /// <summary>Filter parameters of every IMU channel; the tracker must be stopped.</summary>
        public void SetFilterParams(FilterParams p)
        {
            p.StructSize = (uint)Marshal.SizeOf(typeof(FilterParams));
            Library.Check(NativeMethods.sh_tracker_set_filter_params(H, ref p),
                          "sh_tracker_set_filter_params");
        }

        /// <summary>Records every raw sample to <paramref name="path"/> (replay with "replay:PATH").</summary>
        public void StartRecording(string path, string metadataJson)
        {
            if (path == null)
                throw new ArgumentNullException("path");
            Library.Check(NativeMethods.sh_tracker_start_recording(H, Utf8.ToNative(path),
                                                                   Utf8.ToNative(metadataJson)),
                          "sh_tracker_start_recording");
        }

        public void StopRecording()
        {
            Library.Check(NativeMethods.sh_tracker_stop_recording(H), "sh_tracker_stop_recording");
        }

        /// <summary>Starts streaming both hands to another program over UDP from a thread of
        /// the library's ("vmc://HOST[:PORT]" for VMC receivers, "osc://HOST:PORT" for our own
        /// OSC address space; docs/uris.md, docs/vmc.md). Returns the output's id.</summary>
        public uint AddOutput(string uri)
        {
            uint id;
            Library.Check(NativeMethods.sh_tracker_add_output(H, Utf8.ToNative(uri), out id),
                          "sh_tracker_add_output");
            return id;
        }

        public void RemoveOutput(uint output)
        {
            Library.Check(NativeMethods.sh_tracker_remove_output(H, output), "sh_tracker_remove_output");
        }

        /// <summary>An output's counters: ticks, datagrams, bytes, send errors and the last one.</summary>
        public OutputStatus GetOutputStatus(uint output)
        {
            var s = new OutputStatus();
            s.StructSize = (uint)Marshal.SizeOf(typeof(OutputStatus));
            Library.Check(NativeMethods.sh_tracker_get_output_status(H, output, ref s),
                          "sh_tracker_get_output_status");
            return s;
        }

        public RecordingStatus GetRecordingStatus()
        {
            var s = new RecordingStatus();
            s.StructSize = (uint)Marshal.SizeOf(typeof(RecordingStatus));
            Library.Check(NativeMethods.sh_tracker_get_recording_status(H, ref s),
                          "sh_tracker_get_recording_status");
            return s;
        }

        public ulong GetRecordedSamples(uint source)
        {
            ulong n;
            Library.Check(NativeMethods.sh_tracker_get_recorded_samples(H, source, out n),
                          "sh_tracker_get_recorded_samples");
            return n;
        }
    }
}
