// The Unity package's plain C# layer and interop, compiled with mcs and run with mono against
// the freshly built libsteadyhand.so. A self-contained runner: every public static method named
// Test* is a test; it prints PASS/FAIL per test and ends with "N passed, N failed".
//
// Usage: mono csharp_binding_tests.exe --abi tests/api/abi_layout.h
//            --header native/include/steadyhand/steadyhand.h --version 0.2.0 [--only NAME]
using System;
using System.Collections.Generic;
using System.Globalization;
using System.IO;
using System.Linq;
using System.Reflection;
using System.Runtime.InteropServices;
using System.Text.RegularExpressions;
using System.Threading;
using Steadyhand;
using Steadyhand.Interop;

internal sealed class SkipException : Exception
{
    public SkipException(string why) : base(why)
    {
    }
}

internal static class Check
{
    public static void True(bool cond, string what)
    {
        if (!cond)
            throw new Exception("expected: " + what);
    }

    public static void Equal<T>(T expected, T actual, string what)
    {
        if (!EqualityComparer<T>.Default.Equals(expected, actual))
            throw new Exception(string.Format("{0}: expected {1}, got {2}", what, expected, actual));
    }

    public static void Near(double expected, double actual, double tol, string what)
    {
        if (double.IsNaN(actual) || Math.Abs(expected - actual) > tol)
            throw new Exception(string.Format(CultureInfo.InvariantCulture,
                                              "{0}: expected {1} +- {2}, got {3}", what, expected,
                                              tol, actual));
    }

    public static T Throws<T>(Action a, string what) where T : Exception
    {
        try
        {
            a();
        }
        catch (T e)
        {
            return e;
        }
        catch (Exception e)
        {
            throw new Exception(string.Format("{0}: expected {1}, got {2}: {3}", what,
                                              typeof(T).Name, e.GetType().Name, e.Message));
        }
        throw new Exception(string.Format("{0}: expected {1}, nothing thrown", what, typeof(T).Name));
    }
}

public static partial class BindingTests
{
    private static string s_abiPath;
    private static string s_headerPath;
    private static string s_version;

    public static int Main(string[] args)
    {
        string only = null;
        for (int i = 0; i + 1 < args.Length; i += 2)
        {
            if (args[i] == "--abi") s_abiPath = args[i + 1];
            else if (args[i] == "--header") s_headerPath = args[i + 1];
            else if (args[i] == "--version") s_version = args[i + 1];
            else if (args[i] == "--only") only = args[i + 1];
            else
            {
                Console.Error.WriteLine("unknown argument " + args[i]);
                return 2;
            }
        }
        if (s_abiPath == null || s_headerPath == null || s_version == null)
        {
            Console.Error.WriteLine("usage: csharp_binding_tests.exe --abi abi_layout.h --header steadyhand.h --version X.Y.Z");
            return 2;
        }
        int passed = 0, failed = 0;
        var tests = typeof(BindingTests).GetMethods(BindingFlags.Public | BindingFlags.Static)
                        .Where(m => m.Name.StartsWith("Test", StringComparison.Ordinal))
                        .OrderBy(m => m.MetadataToken);
        foreach (var m in tests)
        {
            if (only != null && m.Name != only)
                continue;
            var sw = System.Diagnostics.Stopwatch.StartNew();
            try
            {
                m.Invoke(null, null);
                ++passed;
                Console.WriteLine("PASS {0} ({1} ms)", m.Name, sw.ElapsedMilliseconds);
            }
            catch (TargetInvocationException e)
            {
                if (e.InnerException is SkipException)
                {
                    // Counted as passed but said plainly: only for parts a build leaves out.
                    ++passed;
                    Console.WriteLine("SKIP {0}: {1}", m.Name, e.InnerException.Message);
                }
                else
                {
                    ++failed;
                    Console.WriteLine("FAIL {0}: {1}", m.Name, e.InnerException);
                }
            }
            Tracker.DisposeAll();  // a failed test must not leave threads to the next one
        }
        Console.WriteLine("{0} passed, {1} failed", passed, failed);
        return failed == 0 && passed > 0 ? 0 : 1;
    }

    // Helpers -------------------------------------------------------------------------------

    /// Threads of this process named "sh-*" (the library names every thread it starts).
    private static int NativeThreadCount()
    {
        int n = 0;
        foreach (var dir in Directory.GetDirectories("/proc/self/task"))
        {
            try
            {
                if (File.ReadAllText(Path.Combine(dir, "comm")).StartsWith("sh-", StringComparison.Ordinal))
                    ++n;
            }
            catch (IOException)
            {
                // the task ended while we looked
            }
        }
        return n;
    }

    private static bool WaitFor(Func<bool> cond, double seconds)
    {
        var sw = System.Diagnostics.Stopwatch.StartNew();
        while (sw.Elapsed.TotalSeconds < seconds)
        {
            if (cond())
                return true;
            Thread.Sleep(5);
        }
        return cond();
    }

    private static void WaitForState(Tracker t, uint source, SourceState state)
    {
        SourceStatus s = default(SourceStatus);
        bool ok = WaitFor(() => t.TryGetSourceStatus(source, out s) && s.State == state, 60);
        Check.True(ok, "source " + source + " reaches " + state + " (is " + s.State + ")");
    }

    private static string Pascal(string snake)
    {
        return string.Concat(snake.Split('_').Select(p => char.ToUpperInvariant(p[0]) + p.Substring(1)));
    }

    private static double QuatNorm(Quat q)
    {
        return Math.Sqrt(q.X * q.X + q.Y * q.Y + q.Z * q.Z + q.W * q.W);
    }

    /// v' = q v q* (test-side arithmetic only, to check hand-computed directions).
    private static double[] Rotate(Quat q, double x, double y, double z)
    {
        double qx = q.X, qy = q.Y, qz = q.Z, qw = q.W;
        double tx = 2 * (qy * z - qz * y), ty = 2 * (qz * x - qx * z), tz = 2 * (qx * y - qy * x);
        return new[] { x + qw * tx + (qy * tz - qz * ty), y + qw * ty + (qz * tx - qx * tz),
                       z + qw * tz + (qx * ty - qy * tx) };
    }

    // Tests ---------------------------------------------------------------------------------

    public static void TestVersionsAgree()
    {
        Check.Equal(s_version, Library.NativeVersion, "native library version = CMake project version");
        Check.Equal(s_version, Library.BindingVersion, "binding version = CMake project version");
        string msg;
        Check.True(Library.IsCompatible(out msg), "binding compatible: " + msg);
        var parts = s_version.Split('.');
        Check.Equal(Library.MakeApiVersion(int.Parse(parts[0]), int.Parse(parts[1])),
                    Library.NativeApiVersion, "sh_get_api_version");
    }

    public static void TestEveryCFunctionIsBoundWithItsExactEntryPoint()
    {
        var header = File.ReadAllText(s_headerPath);
        var declared = new HashSet<string>();
        foreach (Match m in Regex.Matches(header, @"^SH_API\s+[^;]*?\bSH_CALL\s+(sh_\w+)\s*\(",
                                          RegexOptions.Multiline))
            declared.Add(m.Groups[1].Value);
        Check.True(declared.Count >= 40, "header parsed (" + declared.Count + " functions)");
        var bound = new HashSet<string>();
        foreach (var m in typeof(NativeMethods).GetMethods(BindingFlags.NonPublic | BindingFlags.Static))
        {
            var attr = (DllImportAttribute)Attribute.GetCustomAttribute(m, typeof(DllImportAttribute));
            if (attr == null)
                continue;
            Check.Equal(CallingConvention.Cdecl, attr.CallingConvention, m.Name + " calling convention");
            Check.Equal(m.Name, attr.EntryPoint, "entry point of " + m.Name);
            Check.Equal("steadyhand", attr.Value, "library of " + m.Name);
            // Resolves the symbol in the loaded library now (EntryPointNotFoundException if absent).
            Marshal.Prelink(m);
            bound.Add(attr.EntryPoint);
        }
        var missing = declared.Except(bound).OrderBy(s => s).ToArray();
        var extra = bound.Except(declared).OrderBy(s => s).ToArray();
        Check.True(missing.Length == 0, "every C function bound; missing: " + string.Join(", ", missing));
        Check.True(extra.Length == 0, "no binding without a C function; extra: " + string.Join(", ", extra));
        Console.WriteLine("  {0} C functions, all bound and resolved", declared.Count);
    }

    public static void TestStructLayoutsMatchTheCoresLiteralTable()
    {
        var types = new Dictionary<string, Type>
        {
            { "sh_vec3", typeof(Vec3) }, { "sh_quat", typeof(Quat) }, { "sh_pose", typeof(SegmentPose) },
            { "sh_hand_pose", typeof(HandPose) }, { "sh_tracker_desc", typeof(TrackerDesc) },
            { "sh_channel_info", typeof(ChannelInfo) }, { "sh_channel_state", typeof(ChannelState) },
            { "sh_source_status", typeof(SourceStatus) }, { "sh_event", typeof(TrackerEvent) },
            { "sh_filter_params", typeof(FilterParams) }, { "sh_filter_state", typeof(FilterState) },
            { "sh_recording_status", typeof(RecordingStatus) },
            { "sh_latency_stats", typeof(LatencyStats) },
            { "sh_channel_statistics", typeof(ChannelStatistics) },
            { "sh_output_status", typeof(OutputStatus) },
            { "sh_recording_info", typeof(RecordingInfo) },
            { "sh_recorded_imu_sample", typeof(RecordedImuSample) },
            { "sh_recorded_position_sample", typeof(RecordedPositionSample) },
            { "sh_recording_damage", typeof(RecordingDamage) },
            { "sh_cube_task_desc", typeof(CubeTaskDesc) },
            { "sh_cube_task_state", typeof(CubeTaskState) },
            { "sh_cube_trial", typeof(CubeTrial) },
            { "sh_cube_stat", typeof(CubeStat) },
            { "sh_cube_summary", typeof(CubeSummary) },
            { "sh_serial_port_info", typeof(SerialPortInfo) },
        };
        var runtime = new Dictionary<string, StructType>
        {
            { "sh_pose", StructType.Pose }, { "sh_hand_pose", StructType.HandPose },
            { "sh_tracker_desc", StructType.TrackerDesc }, { "sh_channel_info", StructType.ChannelInfo },
            { "sh_channel_state", StructType.ChannelState }, { "sh_source_status", StructType.SourceStatus },
            { "sh_event", StructType.TrackerEvent }, { "sh_filter_params", StructType.FilterParams },
            { "sh_filter_state", StructType.FilterState },
            { "sh_recording_status", StructType.RecordingStatus },
            { "sh_channel_statistics", StructType.ChannelStatistics },
            { "sh_output_status", StructType.OutputStatus },
            { "sh_recording_info", StructType.RecordingInfo },
            { "sh_recorded_imu_sample", StructType.RecordedImuSample },
            { "sh_recorded_position_sample", StructType.RecordedPositionSample },
            { "sh_recording_damage", StructType.RecordingDamage },
            { "sh_cube_task_desc", StructType.CubeTaskDesc },
            { "sh_cube_task_state", StructType.CubeTaskState },
            { "sh_cube_trial", StructType.CubeTrial },
            { "sh_cube_summary", StructType.CubeSummary },
            { "sh_serial_port_info", StructType.SerialPortInfo },
        };
        int sizes = 0, fields = 0;
        var fieldsSeen = new Dictionary<string, int>();
        foreach (var raw in File.ReadAllLines(s_abiPath))
        {
            var line = raw.Trim();
            var ms = Regex.Match(line, @"^SH_ABI_SIZE\((\w+),\s*(\d+)\)$");
            var mf = Regex.Match(line, @"^SH_ABI_FIELD\((\w+),\s*(\w+),\s*(\d+)\)$");
            if (ms.Success)
            {
                string c = ms.Groups[1].Value;
                Check.True(types.ContainsKey(c), "a C# struct for " + c);
                int expected = int.Parse(ms.Groups[2].Value);
                Check.Equal(expected, Marshal.SizeOf(types[c]), "Marshal.SizeOf(" + types[c].Name + ")");
                StructType st;
                if (runtime.TryGetValue(c, out st))
                    Check.Equal(expected, Library.NativeStructSize(st), "sh_get_struct_size(" + c + ")");
                ++sizes;
            }
            else if (mf.Success)
            {
                string c = mf.Groups[1].Value, f = Pascal(mf.Groups[2].Value);
                Type t = types[c];
                Check.True(t.GetField(f) != null, t.Name + " has field " + f);
                Check.Equal(int.Parse(mf.Groups[3].Value), (int)Marshal.OffsetOf(t, f),
                            "Marshal.OffsetOf(" + t.Name + ", " + f + ")");
                int n;
                fieldsSeen.TryGetValue(c, out n);
                fieldsSeen[c] = n + 1;
                ++fields;
            }
        }
        Check.True(sizes == types.Count, "every struct in the table (" + sizes + ")");
        // No C# field the table does not know (a field added on one side only).
        foreach (var kv in fieldsSeen)
        {
            int csFields = types[kv.Key].GetFields(BindingFlags.Public | BindingFlags.NonPublic |
                                                   BindingFlags.Instance).Length;
            Check.Equal(kv.Value, csFields, "field count of " + types[kv.Key].Name);
        }
        Console.WriteLine("  {0} sizes and {1} offsets checked", sizes, fields);
    }

    public static void TestDefaultSettingsUseTheLibrarysDefaultMode()
    {
        // The binding chooses no mode: its options say Default, and a tracker created with
        // default settings runs in sh_tracker_desc_init's mode, the library's default: IMPROVED.
        Check.Equal(CorrectionMode.Default, new TrackerOptions().CorrectionMode,
                    "TrackerOptions.CorrectionMode by default");
        TrackerDesc desc;
        Check.Equal(Result.Ok, NativeMethods.sh_tracker_desc_init(out desc), "sh_tracker_desc_init");
        Check.Equal(CorrectionMode.Improved, desc.FilterMode, "sh_tracker_desc_init's mode");
        // The sized init the binding uses: the struct as the binding declares it.
        uint descSize = (uint)Marshal.SizeOf(typeof(TrackerDesc));
        Check.Equal(Result.Ok, NativeMethods.sh_tracker_desc_init_sized(out desc, descSize),
                    "sh_tracker_desc_init_sized");
        Check.Equal(descSize, desc.StructSize, "sized init: struct_size is the binding's size");
        Check.Equal(CorrectionMode.Improved, desc.FilterMode, "sized init's mode");
        Check.Equal(Result.ErrorStructSize, NativeMethods.sh_tracker_desc_init_sized(out desc, 8),
                    "sized init below the first released layout");
        FilterParams fp;
        uint paramsSize = (uint)Marshal.SizeOf(typeof(FilterParams));
        Check.Equal(Result.Ok, NativeMethods.sh_filter_params_init_sized(out fp, paramsSize),
                    "sh_filter_params_init_sized");
        Check.Equal(paramsSize, fp.StructSize, "sized params init: struct_size");
        Check.Equal(CorrectionMode.Improved, Tracker.DefaultFilterParams().Mode,
                    "sh_filter_params_init's mode");
        using (var t = new Tracker())
            Check.Equal(CorrectionMode.Improved, t.GetFilterParams().Mode, "mode of new Tracker()");
        using (var t = new Tracker(new TrackerOptions { Convention = Convention.Unity }))
            Check.Equal(CorrectionMode.Improved, t.GetFilterParams().Mode,
                        "mode of a tracker with only a convention given (as the component does)");
        // An explicit choice stays the caller's.
        foreach (var m in new[] { CorrectionMode.Off, CorrectionMode.Paper, CorrectionMode.Improved })
        {
            using (var t = new Tracker(new TrackerOptions { CorrectionMode = m }))
                Check.Equal(m, t.GetFilterParams().Mode, "mode of a tracker asked for " + m);
        }
    }

    public static void TestSimGloveEverySegmentForHundredsOfFrames()
    {
        using (var t = new Tracker(new TrackerOptions { Convention = Convention.Unity }))
        {
            uint src = t.AddSource("sim:?motion=demo&rate_hz=200");
            t.Start();
            Check.True(t.IsRunning, "running");
            SegmentPose p;
            Check.True(WaitFor(() => t.TryGetSegmentPose(Hand.Right, Segment.IndexDistal, out p), 20),
                       "index distal becomes valid");
            const int frames = 300;
            long firstStamp = 0, lastStamp = 0, reads = 0;
            var distinct = new HashSet<long>();
            HandPose hp;
            for (int f = 0; f < frames; ++f)
            {
                Check.True(t.TryGetHandPose(Hand.Right, out hp), "hand pose frame " + f);
                for (int s = 0; s < HandPose.SegmentCount; ++s)
                {
                    var seg = (Segment)s;
                    Check.True(t.TryGetSegmentPose(Hand.Right, seg, out p), "segment " + seg + " frame " + f);
                    Check.True(p.IsPositionValid, "position valid " + seg);
                    Check.Near(1.0, QuatNorm(p.Orientation), 1e-4, "unit quaternion " + seg);
                    Check.True(Math.Abs(p.PositionM.X) < 5 && Math.Abs(p.PositionM.Y) < 5 &&
                                   Math.Abs(p.PositionM.Z) < 5, "plausible position " + seg);
                    var fromHand = hp.GetSegment(seg);
                    Check.True((fromHand.Flags & PoseFlags.OrientationValid) != 0, "hand-pose segment valid " + seg);
                    Check.True(p.TimestampNs >= fromHand.TimestampNs, "time never goes back " + seg);
                    ++reads;
                }
                if (f == 0) firstStamp = hp.TimestampNs;
                lastStamp = hp.TimestampNs;
                distinct.Add(hp.TimestampNs);
                Thread.Sleep(4);
            }
            Check.True(lastStamp > firstStamp, "live data: the hand's timestamp advances");
            Check.True(distinct.Count > frames / 4, "fresh samples on most frames (" + distinct.Count + ")");
            // Measured segments vs inferred ones, as documented.
            var hp2 = t.GetHandPose(Hand.Right);
            Check.True((hp2.GetSegment(Segment.IndexProximal).Flags & PoseFlags.OrientationTracked) != 0,
                       "index proximal tracked");
            Check.True((hp2.GetSegment(Segment.IndexDistal).Flags & PoseFlags.Inferred) != 0,
                       "index distal inferred");
            // The left hand has nothing bound: not an error, just no flags.
            Check.True(!t.TryGetSegmentPose(Hand.Left, Segment.Palm, out p), "left hand has no data");
            Check.Equal(PoseFlags.None, p.Flags, "left palm flags");
            var status = t.GetSourceStatus(src);
            Check.Equal(SourceState.Connected, status.State, "source state");
            Check.Equal("sim:?motion=demo&rate_hz=200", status.GetUri(), "status uri");
            Check.True(status.Packets > 0, "packets counted");
            var channels = t.GetChannels();
            Check.Equal(4, channels.Length, "sim glove channels");
            Check.Equal(Segment.Palm, channels[0].Segment, "channel 0 binds the palm");
            Check.True(channels[0].GetSerial().Length > 0, "channel 0 has a serial");
            Check.Equal(ChannelKind.Position, channels[3].Kind, "channel 3 is the wrist marker");
            // How old the palm's data is, and why: every stage measured, in order of size.
            var stats = t.GetChannelStatistics(channels[0].Id);
            Check.True(stats.Samples > 0 && stats.Total.Count > 0, "palm statistics measured");
            Check.True(stats.Total.MaxNs >= stats.Solve.MaxNs && stats.Total.P50Ns > 0,
                       "the total latency holds the solve");
            Check.Equal(0UL, stats.SequenceGaps, "no sequence gaps");
            t.ResetChannelStatistics(uint.MaxValue);
            // A pose output to a loopback port nobody listens on: its counters and its end.
            uint output = t.AddOutput("osc://127.0.0.1:9?rate_hz=200");
            System.Threading.Thread.Sleep(100);
            var os = t.GetOutputStatus(output);
            Check.Equal(output, os.Id, "output status id");
            Check.Equal("osc://127.0.0.1:9?rate_hz=200", os.GetUri(), "output status uri");
            // A bundle of 27 messages a tick (the status may be read in the middle of a send).
            Check.True(os.Ticks > 0 && os.Datagrams > 0 &&
                       (os.Messages == os.Datagrams * 27 || os.Messages == (os.Datagrams + 1) * 27),
                       "the output sends a bundle of 27 messages a tick");
            t.RemoveOutput(output);
            Check.Throws<SteadyhandException>(() => t.GetOutputStatus(output), "removed output");
            Check.Throws<SteadyhandException>(() => t.AddOutput("vmc://127.0.0.1:9?colour=red"),
                                              "bad output URI");
            Console.WriteLine("  {0} frames, {1} segment reads, {2} distinct hand timestamps, {3:F0} Hz",
                              frames, reads, distinct.Count, status.SampleRateHz);
        }
    }

    public static void TestARecordingReadsBackItsChannelsAndSamples()
    {
        string path = Path.Combine(Path.GetTempPath(), "sh-cs-" + Guid.NewGuid().ToString("N") + ".shrec");
        try
        {
            using (var t = new Tracker())
            {
                uint src = t.AddSource("sim:?realtime=0&duration_s=1&rate_hz=100");
                t.StartRecording(path, "{\"subject\":\"C#\"}");
                t.Start();
                var deadline = DateTime.UtcNow.AddSeconds(20);
                while (t.GetSourceStatus(src).State != SourceState.Finished && DateTime.UtcNow < deadline)
                    System.Threading.Thread.Sleep(10);
                t.StopRecording();
            }
            using (var r = new Recording(path))
            {
                var info = r.GetInfo();
                Check.Equal(4u, info.ChannelCount, "channels recorded");
                Check.Equal(1u, info.Complete, "a clean stop");
                Check.Equal(0u, info.DamageCount, "no damage");
                var channels = r.GetChannels();
                Check.Equal(ChannelKind.Imu, channels[0].Kind, "channel 0 is an IMU");
                var imu = r.GetImuSamples(channels[0].Id);
                Check.True(imu.Length >= 99 && (ulong)imu.Length * 3 == info.ImuSamples,
                           "every IMU sample, " + imu.Length + " on channel 0");
                Check.True(imu[1].TimeNs > imu[0].TimeNs, "samples in file order");
                var a = imu[0].AccelMS2;
                Check.True(Math.Sqrt(a.X * a.X + a.Y * a.Y + a.Z * a.Z) > 5.0, "a sample holds its data");
                var marker = r.GetPositionSamples(channels[3].Id);
                Check.Equal((ulong)marker.Length, info.PositionSamples, "every optical frame");
                Check.True(r.GetMetadataJson().Contains("\"subject\":\"C#\""), "the metadata");
                Check.Throws<SteadyhandException>(() => r.GetImuSamples(channels[3].Id), "the wrong kind");
                Check.Throws<SteadyhandException>(() => r.GetDamage(0), "no damage 0");
            }
            Check.Throws<SteadyhandException>(() => new Recording(path + ".missing"), "a missing file");
        }
        finally
        {
            File.Delete(path);
        }
    }

    public static void TestUnityConventionEqualsHandComputedValues()
    {
        // A still glove turned 90 deg CCW (seen from above) from magnetic north: it points west.
        // Right-handed Y-up (x east, y up, z south): a rotation of +90 deg about +Y,
        //   q_rh = (0, sin 45, 0, cos 45); the fingers (-Z of the joint) point to -X (west).
        // Unity (z mirrored): q_u = (-qx, -qy, qz, qw) = (0, -sin 45, 0, cos 45); fingers are +Z of
        //   a Unity joint and point to -X as well.
        const string uri = "sim:?motion=static&realtime=0&duration_s=4&heading_deg=90&seed=7";
        double s45 = Math.Sqrt(0.5);
        using (var rh = new Tracker(new TrackerOptions { Convention = Convention.RightHandedYUp }))
        using (var u = new Tracker(new TrackerOptions { Convention = Convention.Unity }))
        {
            uint a = rh.AddSource(uri), b = u.AddSource(uri);
            rh.Start();
            u.Start();
            WaitForState(rh, a, SourceState.Finished);
            WaitForState(u, b, SourceState.Finished);

            SegmentPose tr, tu;
            Check.True(rh.TryGetSegmentTruth(Hand.Right, Segment.Palm, out tr), "right-handed truth");
            Check.True(u.TryGetSegmentTruth(Hand.Right, Segment.Palm, out tu), "Unity truth");
            var qr = tr.Orientation;
            var qu = tu.Orientation;
            double sign = qr.W < 0 ? -1 : 1;  // q and -q are the same rotation
            Check.Near(0, sign * qr.X, 1e-4, "rh qx");
            Check.Near(s45, sign * qr.Y, 1e-4, "rh qy");
            Check.Near(0, sign * qr.Z, 1e-4, "rh qz");
            Check.Near(s45, sign * qr.W, 1e-4, "rh qw");
            sign = qu.W < 0 ? -1 : 1;
            Check.Near(0, sign * qu.X, 1e-4, "unity qx");
            Check.Near(-s45, sign * qu.Y, 1e-4, "unity qy");
            Check.Near(0, sign * qu.Z, 1e-4, "unity qz");
            Check.Near(s45, sign * qu.W, 1e-4, "unity qw");
            var fr = Rotate(qr, 0, 0, -1);
            var fu = Rotate(qu, 0, 0, 1);
            Check.Near(-1, fr[0], 1e-4, "rh fingers point west (-x)");
            Check.Near(-1, fu[0], 1e-4, "Unity fingers point west (-x)");
            // Positions: the same point with z negated.
            Check.Near(tr.PositionM.X, tu.PositionM.X, 1e-6, "wrist x");
            Check.Near(tr.PositionM.Y, tu.PositionM.Y, 1e-6, "wrist y");
            Check.Near(-tr.PositionM.Z, tu.PositionM.Z, 1e-6, "wrist z mirrored");

            // The filtered estimate agrees with the truth after 4 s of stillness (within 3 deg).
            var er = rh.GetSegmentPose(Hand.Right, Segment.Palm).Orientation;
            double dot = Math.Abs(er.X * qr.X + er.Y * qr.Y + er.Z * qr.Z + er.W * qr.W);
            double errDeg = 2 * Math.Acos(Math.Min(1.0, dot)) * 180 / Math.PI;
            Check.True(errDeg < 3, "estimate within 3 deg of truth (" + errDeg.ToString("F2") + ")");

            // Every segment, estimated, from the same seeded run: exactly mirrored.
            var hr = rh.GetHandPose(Hand.Right);
            var hu = u.GetHandPose(Hand.Right);
            for (int s = 0; s < HandPose.SegmentCount; ++s)
            {
                var y = hr.GetSegment((Segment)s);
                var x = hu.GetSegment((Segment)s);
                string n = ((Segment)s).ToString();
                Check.Equal(y.PositionM.X, x.PositionM.X, n + " px");
                Check.Equal(y.PositionM.Y, x.PositionM.Y, n + " py");
                Check.Equal(-y.PositionM.Z, x.PositionM.Z, n + " pz");
                Check.Equal(-y.Orientation.X, x.Orientation.X, n + " qx");
                Check.Equal(-y.Orientation.Y, x.Orientation.Y, n + " qy");
                Check.Equal(y.Orientation.Z, x.Orientation.Z, n + " qz");
                Check.Equal(y.Orientation.W, x.Orientation.W, n + " qw");
                Check.Equal(y.Flags, x.Flags, n + " flags");
                Check.Equal(y.TimestampNs, x.TimestampNs, n + " time");
            }
            Console.WriteLine("  palm truth rh {0} unity {1}; estimate error {2:F2} deg", qr, qu, errDeg);
        }
    }

    public static void TestErrorsSurfaceWithTheNativeMessage()
    {
        using (var t = new Tracker())
        {
            var e = Check.Throws<SteadyhandException>(() => t.AddSource("bogus:thing"), "unknown scheme");
            Check.Equal(Result.ErrorUnknownScheme, e.Result, "result");
            Check.Equal("sh_tracker_add_source", e.Operation, "operation");
            Check.True(e.NativeMessage.Length > 0, "a native message");
            Check.True(e.Message.Contains("SH_ERROR_UNKNOWN_SCHEME") && e.Message.Contains(e.NativeMessage),
                       "the exception message names the code and carries the native text: " + e.Message);
            e = Check.Throws<SteadyhandException>(() => t.AddSource("sim:?rate_hz=0"), "bad value");
            Check.Equal(Result.ErrorUri, e.Result, "result");
            Check.True(e.NativeMessage.Contains("rate_hz"), "message names the key: " + e.NativeMessage);
            e = Check.Throws<SteadyhandException>(() => t.Stop(), "stop while stopped");
            Check.Equal(Result.ErrorInvalidState, e.Result, "result");
            e = Check.Throws<SteadyhandException>(() => t.CalibrateFlatHand(Hand.Right, true), "calibrate stopped");
            Check.Equal(Result.ErrorInvalidState, e.Result, "result");
            e = Check.Throws<SteadyhandException>(() => t.SetFlexThresholds(0.5f, 0.9f), "end >= begin");
            Check.Equal(Result.ErrorInvalidArgument, e.Result, "result");
            e = Check.Throws<SteadyhandException>(() => t.GetSegmentPose(Hand.Right, (Segment)40), "bad segment");
            Check.Equal(Result.ErrorInvalidArgument, e.Result, "result");
            uint id;
            string err;
            Check.True(!t.TryAddSource("sim:?motion=sideways", out id, out err), "TryAddSource fails");
            Check.True(err.StartsWith("SH_ERROR_URI: ", StringComparison.Ordinal) && err.Contains("motion"),
                       "Try error text: " + err);
            Check.Equal(0, t.Sources.Count, "failed sources are not listed");
            Check.Throws<ArgumentOutOfRangeException>(() => Library.SegmentName((Segment)99), "segment name");
            Check.Equal("index_proximal", Library.SegmentName(Segment.IndexProximal), "segment name");
            Check.Equal("connected", Library.SourceStateName(SourceState.Connected), "source state name");
            Check.Equal("99", Library.SourceStateName((SourceState)99), "unknown source state");
            Segment seg;
            Check.True(Library.TryParseSegment("little_tip", out seg) && seg == Segment.LittleTip, "parse name");
            Check.True(!Library.TryParseSegment("pinky", out seg), "unknown name");
            string path = Path.Combine(Path.GetTempPath(), "sh-cs-bad-" + Guid.NewGuid().ToString("N") + ".json");
            File.WriteAllText(path, "{ not json");
            try
            {
                e = Check.Throws<SteadyhandException>(() => t.LoadCalibration(path), "bad calibration file");
                Check.Equal(Result.ErrorFormat, e.Result, "result");
                Check.True(e.NativeMessage.Length > 0, "message: " + e.NativeMessage);
            }
            finally
            {
                File.Delete(path);
            }
            t.Dispose();
            Check.Throws<ObjectDisposedException>(() => t.AddSource("sim:"), "use after dispose");
            SegmentPose p;
            Check.True(!t.TryGetSegmentPose(Hand.Right, Segment.Palm, out p), "Try read after dispose is false");
        }
        // The library refuses a binding of another major version, with its message.
        TrackerDesc d;
        Check.Equal(Result.Ok, NativeMethods.sh_tracker_desc_init(out d), "desc init");
        d.ApiVersion = Library.MakeApiVersion(Library.BindingVersionMajor + 1, 0);
        IntPtr raw;
        Check.Equal(Result.ErrorVersionMismatch, NativeMethods.sh_tracker_create(ref d, out raw), "version check");
        Check.True(raw == IntPtr.Zero, "no tracker on failure");
        Check.True(Library.LastErrorMessage().Length > 0, "version message: " + Library.LastErrorMessage());
    }

    public static void TestLogCallbackWorksFromANativeThread()
    {
        const string uri = "yost:/dev/steadyhand-no-such-port?segment=palm";
        int main = Thread.CurrentThread.ManagedThreadId;
        using (var t = new Tracker(new TrackerOptions { LogLevel = LogLevel.Debug }))
        {
            uint id;
            string err;
            if (!t.TryAddSource(uri, out id, out err))
            {
                if (err.StartsWith("SH_ERROR_UNKNOWN_SCHEME", StringComparison.Ordinal))  // STEADYHAND_WITH_YOST=OFF
                    throw new SkipException("this build has no yost driver: " + err);
                throw new Exception(err);
            }
            // A message logged on the calling thread first (the source was added).
            LogMessage m;
            Check.True(t.TryDequeueLog(out m), "a message from add_source");
            Check.Equal(main, m.ThreadId, "add_source logs on the caller's thread");
            t.Start();
            var fromDriver = new List<LogMessage>();
            bool ok = WaitFor(() =>
            {
                GC.Collect();  // the callback delegate must survive collections
                LogMessage x;
                while (t.TryDequeueLog(out x))
                    if (x.ThreadId != main)
                        fromDriver.Add(x);
                return fromDriver.Count > 0;
            }, 20);
            Check.True(ok, "a log message from the driver thread");
            var first = fromDriver[0];
            Check.True(first.Text.Contains("steadyhand-no-such-port"), "it names the port: " + first.Text);
            Check.True(first.Level >= LogLevel.Warning, "a warning or error (" + first.Level + ")");
            Console.WriteLine("  driver thread {0} logged: [{1}] {2}", first.ThreadId, first.Level, first.Text);
        }
    }

    public static void TestDisposeStopsThreads()
    {
        int before = NativeThreadCount();
        var t = new Tracker();
        t.AddSource("sim:?rate_hz=100");
        t.AddSource("sim:?hand=left&rate_hz=100");
        t.AddSource("sim:?motion=flex&rate_hz=100");
        t.Start();
        Check.Equal(before + 3, NativeThreadCount(), "one sh-* thread per source while running");
        t.Stop();
        Check.Equal(before, NativeThreadCount(), "Stop joins them");
        t.Start();
        Check.Equal(before + 3, NativeThreadCount(), "restarted");
        t.Dispose();
        Check.Equal(before, NativeThreadCount(), "Dispose joins them");
        t.Dispose();  // idempotent

        // What the editor does on play-mode exit and before a domain reload.
        var a = new Tracker();
        var b = new Tracker();
        a.AddSource("sim:");
        b.AddSource("sim:");
        a.Start();
        b.Start();
        Check.Equal(before + 2, NativeThreadCount(), "two trackers running");
        Check.True(Tracker.DisposeAll() >= 2, "DisposeAll found them");
        Check.Equal(0, Tracker.LiveCount, "no live tracker left");
        Check.Equal(before, NativeThreadCount(), "DisposeAll joined every thread");
        Check.True(a.IsDisposed && b.IsDisposed, "both disposed");
        Console.WriteLine("  sh-* threads: {0} before, 3 while running, {0} after Dispose", before);
    }

    public static void TestPoseReadsAllocateNothing()
    {
        // Mono 6.8 has GC.GetAllocatedBytesForCurrentThread (a per-thread byte counter), so the
        // measure is exact for this thread; GC.CollectionCount(0) is checked as well.
        using (var t = new Tracker(new TrackerOptions { Convention = Convention.Unity }))
        {
            t.AddSource("sim:?motion=demo&rate_hz=500");
            t.Start();
            SegmentPose p;
            Check.True(WaitFor(() => t.TryGetSegmentPose(Hand.Right, Segment.Palm, out p), 20), "valid data");
            HandPose hp;
            for (int i = 0; i < 200; ++i)  // warm up: JIT, marshalling stubs
            {
                t.TryGetSegmentPose(Hand.Right, (Segment)(i % 26), out p);
                t.TryGetHandPose(Hand.Right, out hp);
                hp.GetSegment(Segment.IndexTip);
            }
            const int n = 10000;
            int valid = 0;
            int gc0 = GC.CollectionCount(0);
            long before = GC.GetAllocatedBytesForCurrentThread();
            for (int i = 0; i < n; ++i)
            {
                if (t.TryGetSegmentPose(Hand.Right, (Segment)(i % 26), out p))
                    ++valid;
            }
            long afterSegments = GC.GetAllocatedBytesForCurrentThread();
            for (int i = 0; i < n; ++i)
            {
                if (t.TryGetHandPose(Hand.Right, out hp) && hp.GetSegment(Segment.IndexTip).IsOrientationValid)
                    ++valid;
            }
            long afterHands = GC.GetAllocatedBytesForCurrentThread();
            int gc1 = GC.CollectionCount(0);
            // Positive control: the same counter sees a small allocation per iteration.
            object sink = null;
            long c0 = GC.GetAllocatedBytesForCurrentThread();
            for (int i = 0; i < n; ++i)
                sink = i;  // boxes
            long c1 = GC.GetAllocatedBytesForCurrentThread();
            GC.KeepAlive(sink);
            Console.WriteLine("  {0} segment reads: {1} bytes; {0} hand reads: {2} bytes; gen0 collections {3}; control (boxing): {4} bytes",
                              n, afterSegments - before, afterHands - afterSegments, gc1 - gc0, c1 - c0);
            Check.True(c1 - c0 >= n * 8, "the counter detects allocations");
            Check.Equal(2 * n, valid, "every read valid");
            Check.Equal(0L, afterSegments - before, "bytes allocated by 10,000 segment reads");
            Check.Equal(0L, afterHands - afterSegments, "bytes allocated by 10,000 hand reads");
            Check.Equal(gc0, gc1, "no collection during the reads");
        }
    }

    public static void TestFlexAndSourceEvents()
    {
        using (var t = new Tracker())
        {
            uint src = t.AddSource("sim:?motion=flex&realtime=0&duration_s=12");
            t.Start();
            WaitForState(t, src, SourceState.Finished);
            int begins = 0, ends = 0, finished = 0;
            ulong lastSeq = 0;
            TrackerEvent e;
            while (t.TryPollEvent(out e))
            {
                Check.True(e.Sequence > lastSeq, "sequence increases");
                lastSeq = e.Sequence;
                if (e.Type == TrackerEventType.FlexBegin)
                {
                    ++begins;
                    Check.Equal(Hand.Right, e.Hand, "flex hand");
                    Check.True(e.Value > 0.9f, "flexion past the begin threshold (" + e.Value + ")");
                }
                else if (e.Type == TrackerEventType.FlexEnd)
                {
                    ++ends;
                }
                else if (e.Type == TrackerEventType.SourceFinished)
                {
                    Check.Equal(src, e.Source, "finished source");
                    ++finished;
                }
            }
            // 10 s of flexing after the 2 s lead-in, one flex every 4 s.
            Check.True(begins >= 2 && begins <= 3, "flex begins: " + begins);
            Check.True(ends >= begins - 1 && ends <= begins, "flex ends: " + ends);
            Check.Equal(1, finished, "one finished event");
            Console.WriteLine("  {0} flex begins, {1} ends", begins, ends);
        }
    }

    public static void TestCalibrationRoundTrip()
    {
        string path = Path.Combine(Path.GetTempPath(), "sh-cs-cal-" + Guid.NewGuid().ToString("N") + ".json");
        try
        {
            using (var t = new Tracker())
            {
                t.AddSource("sim:?motion=static&rate_hz=200&heading_deg=30&mount_error_deg=10");
                t.Start();
                SegmentPose p;
                Check.True(WaitFor(() => t.TryGetSegmentPose(Hand.Right, Segment.Palm, out p), 20), "palm valid");
                string err = null;
                Check.True(WaitFor(() => t.TryCalibrateFlatHand(Hand.Right, true, out err), 20),
                           "flat-hand tare: " + err);
                bool done = false;
                TrackerEvent e;
                while (t.TryPollEvent(out e))
                    done |= e.Type == TrackerEventType.CalibrationDone;
                Check.True(done, "calibration-done event");
                float yaw = t.HeadingAlignmentRad;
                Check.True(yaw != 0f, "a heading alignment was set");
                var palm = t.GetChannels()[0];
                var mount = t.GetMounting(palm.Id);
                Check.Near(1.0, QuatNorm(mount), 1e-4, "mounting is a unit quaternion");
                t.SaveCalibration(path);
                using (var t2 = new Tracker())
                {
                    t2.AddSource("sim:?motion=static&rate_hz=200&heading_deg=30&mount_error_deg=10");
                    t2.LoadCalibration(path);
                    Check.Near(yaw, t2.HeadingAlignmentRad, 1e-4, "heading restored");
                    var m2 = t2.GetMounting(t2.GetChannels()[0].Id);
                    Check.Near(mount.W, m2.W, 1e-4, "mounting restored (w)");
                    Check.Near(mount.X, m2.X, 1e-4, "mounting restored (x)");
                }
            }
        }
        finally
        {
            if (File.Exists(path))
                File.Delete(path);
        }
    }
    public static void TestCubeTaskMisuseThroughTheBinding()
    {
        // The rules are the library's; the binding passes its errors on.
        Check.Throws<SteadyhandException>(() => new CubeTask(trials: 0), "zero trials");
        Check.Throws<SteadyhandException>(() => new CubeTask(cubeEdgeM: -1f), "negative edge");
        Check.Equal("front", CubeTask.CubeName(0), "cube 0");
        Check.Equal("down", CubeTask.CubeName(4), "cube 4");
        Check.True(CubeTask.CubeName(5) == null, "no cube 5");
        var task = new CubeTask(trials: 2);
        CubeTaskState s = task.GetState();
        Check.Equal(CubePhase.WaitingForHand, s.Phase, "waits for the hand");
        Check.Equal(CubeRole.None, s.CubeRole, "no cube shown");
        Check.Equal(2u, s.Trials, "trials");
        Check.True(s.GetPrompt().Length > 0, "a prompt");
        Check.Throws<SteadyhandException>(() => task.GetTrial(0), "no trial yet");
        Check.Equal(0u, task.GetSummary().Trials, "an empty Table 1");
        task.Dispose();
        Check.Throws<ObjectDisposedException>(() => task.GetState(), "disposed");
        task.Dispose();  // twice: nothing
    }

    public static void TestFilterBatchEqualsSingleUpdates()
    {
        // sh_filter_update_batch through the binding: arrays in, one orientation per sample out,
        // the same bits as one sh_filter_update + sh_filter_get_orientation per sample.
        const int n = 400;
        var gyro = new float[3 * n];
        var accel = new float[3 * n];
        var mag = new float[3 * n];
        for (int k = 0; k < n; ++k)
        {
            float turn = k > 150 ? 0.4f * (float)Math.Sin(0.03 * k) : 0.0f;
            gyro[3 * k] = 0.01f; gyro[3 * k + 1] = -0.02f + turn; gyro[3 * k + 2] = 0.005f;
            accel[3 * k + 2] = 9.81f;
            mag[3 * k + 1] = 24.0f; mag[3 * k + 2] = -41.6f;
        }
        FilterParams fp = Tracker.DefaultFilterParams();
        IntPtr single, batch;
        Check.Equal(Result.Ok, NativeMethods.sh_filter_create(ref fp, out single), "create");
        Check.Equal(Result.Ok, NativeMethods.sh_filter_create(ref fp, out batch), "create");
        var want = new Quat[n];
        for (int k = 0; k < n; ++k)
        {
            var g = new[] { gyro[3 * k], gyro[3 * k + 1], gyro[3 * k + 2] };
            var a = new[] { accel[3 * k], accel[3 * k + 1], accel[3 * k + 2] };
            var m = new[] { mag[3 * k], mag[3 * k + 1], mag[3 * k + 2] };
            Check.Equal(Result.Ok, NativeMethods.sh_filter_update(single, g, a, m, 0.01), "update");
            Quat q;
            if (NativeMethods.sh_filter_get_orientation(single, out q) != Result.Ok)
                q = new Quat(0, 0, 0, 0);
            want[k] = q;
        }
        var got = new Quat[n];
        uint processed;
        Check.Equal(Result.Ok, NativeMethods.sh_filter_update_batch(batch, n, gyro, accel, mag, null,
                                                                    0.01, got, out processed),
                    "sh_filter_update_batch");
        Check.Equal((uint)n, processed, "samples processed");
        int initialised = 0;
        for (int k = 0; k < n; ++k)
        {
            Check.True(want[k].X == got[k].X && want[k].Y == got[k].Y && want[k].Z == got[k].Z &&
                           want[k].W == got[k].W,
                       "sample " + k + ": batch orientation equals the single update's");
            if (got[k].W != 0) ++initialised;
        }
        Check.True(initialised > n / 2, "the filter initialised (" + initialised + " samples)");
        NativeMethods.sh_filter_destroy(single);
        NativeMethods.sh_filter_destroy(batch);
    }

    public static void TestCubeTaskOnTheSimulatedParticipant()
    {
        // The library's task through the binding on sim:?motion=cube_task in simulated time,
        // driven like the sample's controller: each frame the hand pose, then every event.
        using (var t = new Tracker(new TrackerOptions { Convention = Convention.Unity }))
        using (var task = new CubeTask(trials: 2, convention: t.Convention, subjectId: "S,01"))
        {
            t.AddSource("sim:?motion=cube_task&realtime=0&duration_s=60&speed=10&seed=3");
            t.Start();
            var sw = System.Diagnostics.Stopwatch.StartNew();
            CubeTaskState s = task.GetState();
            bool sawStart = false, sawTarget = false;
            while (sw.Elapsed.TotalSeconds < 60 && s.Phase != CubePhase.Done)
            {
                task.Update(t.GetHandPose(Hand.Right));
                TrackerEvent e;
                while (t.TryPollEvent(out e))
                    task.HandleEvent(e);
                s = task.GetState();
                sawStart |= s.CubeRole == CubeRole.Start;
                sawTarget |= s.CubeRole == CubeRole.Target;
                Thread.Sleep(2);
            }
            Check.Equal(CubePhase.Done, s.Phase, "the participant finished both trials: " + s.GetPrompt());
            Check.True(sawStart && sawTarget, "the blue and the red cubes were shown");
            Check.Equal(2u, s.TrialsDone, "two trials");
            Check.Equal(12u, s.Acquisitions, "the blue cube and five red ones, twice");
            double totals = 0;
            for (int i = 0; i < 2; ++i)
            {
                CubeTrial trial = task.GetTrial(i);
                Check.Equal((uint)(i + 1), trial.Trial, "trial number");
                double sum = 0;
                for (int c = 0; c < CubeTask.RedCubeCount; ++c)
                {
                    Check.True(trial.GetTime(c) > 1.0 && trial.GetTime(c) < 8.0, "plausible cube time " + trial.GetTime(c));
                    sum += trial.GetTime(c);
                }
                Check.Near(sum, trial.TotalS, 1e-9, "the total is the sum");
                totals += trial.TotalS;
            }
            CubeSummary table = task.GetSummary();
            Check.Equal(2u, table.Trials, "Table 1 over two trials");
            Check.Equal(2u, table.Total.N, "n");
            Check.Near(totals / 2, table.Total.MeanS, 1e-9, "mean total");
            Check.Equal(5, table.Cube.Length, "five columns");
            string dir = Path.Combine(Path.GetTempPath(), "steadyhand-cs-cube-" + Guid.NewGuid().ToString("N"));
            Directory.CreateDirectory(dir);
            try
            {
                string results = Path.Combine(dir, "results.csv"), t1 = Path.Combine(dir, "table1.csv");
                task.WriteCsv(results, t1);
                string csv = File.ReadAllText(results);
                Check.True(csv.StartsWith("subject_id,trial,front_s,left_s,right_s,up_s,down_s,total_s\n", StringComparison.Ordinal),
                           "results header");
                Check.True(csv.Contains("\nS_01,2,"), "the second trial's row, the comma replaced: " + csv);
                Check.True(File.ReadAllText(t1).StartsWith("statistic,front_s,left_s,right_s,up_s,down_s,total_s\nn,2,2,2,2,2,2\n", StringComparison.Ordinal),
                           "Table 1 CSV");
            }
            finally
            {
                Directory.Delete(dir, true);
            }
            Console.WriteLine("  {0}; {1:F1} s wall", s.GetPrompt(), sw.Elapsed.TotalSeconds);
        }
    }

    // Compare modes and serial ports ------------------------------------------------------------

    private static bool SameOrientations(HandPose a, HandPose b)
    {
        for (int s = 0; s < HandPose.SegmentCount; ++s)
        {
            Quat p = a.GetSegment((Segment)s).Orientation, q = b.GetSegment((Segment)s).Orientation;
            if (p.X != q.X || p.Y != q.Y || p.Z != q.Z || p.W != q.W)
                return false;
        }
        return true;
    }

    private static double PalmErrorDeg(Tracker t, HandPose hp)
    {
        SegmentPose truth;
        Check.True(t.TryGetSegmentTruth(Hand.Right, Segment.Palm, out truth), "the simulator's truth");
        Quat a = hp.GetSegment(Segment.Palm).Orientation, b = truth.Orientation;
        double d = Math.Abs((double)a.X * b.X + (double)a.Y * b.Y + (double)a.Z * b.Z + (double)a.W * b.W);
        return 2.0 * Math.Acos(Math.Min(1.0, d)) * 180.0 / Math.PI;
    }

    private static void RunToEnd(Tracker t, string uri)
    {
        uint src = t.AddSource(uri);
        t.Start();
        WaitForState(t, src, SourceState.Finished);
    }

    public static void TestCompareModesShowEveryModeFromOneTracker()
    {
        // A minute of simulated time with every gyro biased by 2 deg/s, as fast as possible (one
        // seed: the same samples in both trackers).
        const string sim = "sim:?realtime=0&duration_s=60&bias_dps=2&motion=demo&seed=4";
        Check.True(!new TrackerOptions().CompareModes, "compare modes is off by default");
        using (var both = new Tracker(new TrackerOptions { CompareModes = true }))
        {
            RunToEnd(both, sim);
            CorrectionMode own = both.GetFilterParams().Mode;
            CorrectionMode other = own == CorrectionMode.Improved ? CorrectionMode.Paper : CorrectionMode.Improved;
            HandPose ownHand = both.GetHandPose(Hand.Right);
            HandPose inOwn = both.GetHandPoseInMode(Hand.Right, own);
            HandPose inOther = both.GetHandPoseInMode(Hand.Right, other);
            HandPose inOff = both.GetHandPoseInMode(Hand.Right, CorrectionMode.Off);
            foreach (var h in new[] { inOwn, inOther, inOff })
            {
                Check.True((h.Flags & HandFlags.Active) != 0, "the hand is active in every mode");
                Check.Equal(ownHand.TimestampNs, h.TimestampNs, "every mode from the same last sample");
            }
            Check.True(SameOrientations(inOwn, ownHand), "the tracker's own mode is the hand GetHandPose gives");
            Check.True(!SameOrientations(inOther, inOwn), "the other corrected mode differs");
            HandPose viaTry;
            Check.True(both.TryGetHandPoseInMode(Hand.Right, other, out viaTry), "TryGetHandPoseInMode");
            Check.True(SameOrientations(viaTry, inOther), "Try and Get read the same hand");
            // The other mode alongside is, bit for bit, what a tracker of that mode alone gives.
            using (var alone = new Tracker(new TrackerOptions { CorrectionMode = other }))
            {
                RunToEnd(alone, sim);
                Check.True(SameOrientations(inOther, alone.GetHandPose(Hand.Right)),
                           other + " alongside = a tracker in " + other);
            }
            // After a minute of bias the gyro alone has drifted far; both corrections hold.
            double eOff = PalmErrorDeg(both, inOff), eOwn = PalmErrorDeg(both, inOwn),
                   eOther = PalmErrorDeg(both, inOther);
            Check.True(eOff > 30.0, "uncorrected palm drifts (" + eOff.ToString("F1") + " deg)");
            Check.True(eOwn < 10.0 && eOther < 10.0,
                       "corrected palms hold (" + eOwn.ToString("F1") + ", " + eOther.ToString("F1") + " deg)");
            Check.Throws<SteadyhandException>(() => both.GetHandPoseInMode(Hand.Right, (CorrectionMode)7),
                                              "a mode that does not exist");
            Check.Throws<SteadyhandException>(() => both.GetHandPoseInMode((Hand)5, CorrectionMode.Off),
                                              "a hand that does not exist");
            Console.WriteLine("  palm error after 60 s: Off {0:F2}, {1} {2:F2}, {3} {4:F2} deg", eOff, own,
                              eOwn, other, eOther);
        }
    }

    public static void TestHandTruthIsEverySegmentsTruthFromOneCall()
    {
        using (var t = new Tracker())
        {
            HandPose hp;
            Check.True(!t.TryGetHandTruth(Hand.Right, out hp), "no source: no truth");
            RunToEnd(t, "sim:?realtime=0&duration_s=4&motion=flex");
            Check.True(t.TryGetHandTruth(Hand.Right, out hp), "the simulator's truth of the hand");
            for (int s = 0; s < HandPose.SegmentCount; ++s)
            {
                SegmentPose one;
                Check.True(t.TryGetSegmentTruth(Hand.Right, (Segment)s, out one), "segment truth " + s);
                SegmentPose inHand = hp.GetSegment((Segment)s);
                Check.True(one.Orientation.X == inHand.Orientation.X && one.Orientation.Y == inHand.Orientation.Y &&
                               one.Orientation.Z == inHand.Orientation.Z && one.Orientation.W == inHand.Orientation.W &&
                               one.PositionM.X == inHand.PositionM.X && one.PositionM.Y == inHand.PositionM.Y &&
                               one.PositionM.Z == inHand.PositionM.Z,
                           "segment " + (Segment)s + ": the hand's truth is the segment's");
            }
            Check.True(!t.TryGetHandTruth(Hand.Left, out hp), "the other hand has no truth");
            t.Dispose();
            Check.True(!t.TryGetHandTruth(Hand.Right, out hp), "disposed: Try says no");
        }
    }

    public static void TestWithoutCompareModesOnlyTheOwnModeAndOffAreThere()
    {
        using (var t = new Tracker())
        {
            CorrectionMode own = t.GetFilterParams().Mode;
            CorrectionMode other = own == CorrectionMode.Improved ? CorrectionMode.Paper : CorrectionMode.Improved;
            // No source yet: no data, not an error.
            Check.Equal(HandFlags.None, t.GetHandPoseInMode(Hand.Right, CorrectionMode.Off).Flags, "no data yet");
            Check.Equal(HandFlags.None, t.GetHandPoseInMode(Hand.Right, own).Flags, "own mode, no data yet");
            var e = Check.Throws<SteadyhandException>(() => t.GetHandPoseInMode(Hand.Right, other),
                                                      "the other corrected mode without CompareModes");
            Check.Equal(Result.ErrorInvalidState, e.Result, "its result");
            Check.True(e.NativeMessage.Contains("SH_TRACKER_COMPARE_MODES"), "the message says why: " + e.Message);
            HandPose hp;
            Check.True(!t.TryGetHandPoseInMode(Hand.Right, other, out hp), "Try says no");
            t.Dispose();
            Check.Throws<ObjectDisposedException>(() => t.GetHandPoseInMode(Hand.Right, own), "disposed");
            Check.True(!t.TryGetHandPoseInMode(Hand.Right, own, out hp), "disposed: Try says no");
        }
    }

    [DllImport("libc.so.6", EntryPoint = "posix_openpt", SetLastError = true)]
    private static extern int posix_openpt(int flags);
    [DllImport("libc.so.6", EntryPoint = "grantpt")]
    private static extern int grantpt(int fd);
    [DllImport("libc.so.6", EntryPoint = "unlockpt")]
    private static extern int unlockpt(int fd);
    [DllImport("libc.so.6", EntryPoint = "ptsname")]
    private static extern IntPtr ptsname(int fd);
    [DllImport("libc.so.6", EntryPoint = "close")]
    private static extern int close(int fd);

    public static void TestSerialPortsAreListedAsTheCApiListsThem()
    {
        // What ports this machine has is not known here: the binding's list must be the C API's,
        // entry for entry, and well formed; a pseudo-terminal (the emulator's kind) never shows.
        int master = posix_openpt(2 /* O_RDWR */);
        Check.True(master >= 0 && grantpt(master) == 0 && unlockpt(master) == 0, "a pseudo-terminal");
        string pty = Marshal.PtrToStringAnsi(ptsname(master));
        try
        {
            SerialPort[] ports = SerialPorts.Enumerate();
            uint count;
            Result r = NativeMethods.sh_enumerate_serial_ports(0, out count, null);
            Check.Equal(count == 0 ? Result.Ok : Result.ErrorSizeInsufficient, r, "the counting call");
            Check.Equal((int)count, ports.Length, "as many ports as the C API counts");
            var raw = new SerialPortInfo[count + 2];
            for (int i = 0; i < raw.Length; ++i)
                raw[i].StructSize = (uint)Marshal.SizeOf(typeof(SerialPortInfo));
            Check.Equal(Result.Ok, NativeMethods.sh_enumerate_serial_ports((uint)raw.Length, out count, raw),
                        "the listing call");
            for (int i = 0; i < ports.Length; ++i)
            {
                SerialPort p = ports[i];
                Check.Equal(raw[i].GetPath(), p.Path, "port " + i + " path");
                Check.Equal(raw[i].GetDescription(), p.Description, "port " + i + " description");
                Check.Equal(raw[i].GetSerialNumber(), p.SerialNumber, "port " + i + " serial number");
                Check.Equal(raw[i].UsbVid, p.UsbVid, "port " + i + " vendor id");
                Check.Equal(raw[i].UsbPid, p.UsbPid, "port " + i + " product id");
                Check.True(p.Path.Length > 0, "port " + i + " has a path");
                Check.True(p.Path != pty, "the pseudo-terminal " + pty + " is not listed");
                if (p.IsYost)
                    Check.True(p.IsUsb && p.UsbVid == 0x2476, p.Path + ": a Yost port has Yost's vendor id");
                if (!p.IsUsb)
                    Check.True(p.UsbVid == 0 && p.UsbPid == 0, p.Path + ": no USB ids without USB");
                Console.WriteLine("  port {0}  vid {1:x4} pid {2:x4}  yost {3}", p, p.UsbVid, p.UsbPid, p.IsYost);
            }
            Console.WriteLine("  {0} serial ports; {1} not among them", ports.Length, pty);
        }
        finally
        {
            close(master);
        }
    }
}
