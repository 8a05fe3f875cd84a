// The decisions of the Unity components, tested here because the components themselves need
// UnityEngine and are never compiled here: each decision lives in the plain C# layer
// (unity_plugin/Runtime/Core) and its component only asks it. Same runner as BindingTests.cs
// (this is the same partial class); every test fails on the component's old behaviour.
using System;
using System.Collections.Generic;
using System.IO;
using System.Linq;
using System.Runtime.InteropServices;
using Steadyhand;

public static partial class BindingTests
{
    // SteadyhandHand: bones are set parents first --------------------------------------------

    public static void TestHandHierarchyMatchesTheLibrarysJointNames()
    {
        // The parent table is mirrored as data (the C API has none): check it against the
        // library's own joint names, "<finger>_<joint>" along each finger.
        string[] chain = { "metacarpal", "proximal", "intermediate", "distal", "tip" };
        Check.Equal(Segment.None, HandHierarchy.Parent(Segment.Wrist), "the wrist is the root");
        Check.Equal(Segment.Wrist, HandHierarchy.Parent(Segment.Palm), "the palm is a child of the wrist");
        for (int i = 0; i < HandPose.SegmentCount; ++i)
        {
            var s = (Segment)i;
            if (s == Segment.Wrist || s == Segment.Palm)
                continue;
            string[] name = Library.SegmentName(s).Split('_');
            Segment parent = HandHierarchy.Parent(s);
            if (name[1] == "metacarpal")
            {
                Check.Equal(Segment.Wrist, parent, name[0] + " metacarpal's parent");
                continue;
            }
            string[] p = Library.SegmentName(parent).Split('_');
            Check.Equal(name[0], p[0], Library.SegmentName(s) + "'s parent is on the same finger");
            int at = Array.IndexOf(chain, name[1]);
            int prev = name[0] == "thumb" && name[1] == "distal" ? 1 : at - 1;  // no thumb intermediate
            Check.Equal(chain[prev], p[1], Library.SegmentName(s) + "'s parent");
        }
        Check.Throws<ArgumentOutOfRangeException>(() => HandHierarchy.Parent(Segment.None), "no parent of None");
    }

    public static void TestHandBonesAreSetParentsFirst()
    {
        var order = HandHierarchy.ApplyOrder;
        Check.Equal(HandPose.SegmentCount, order.Count, "every joint once");
        Check.Equal(HandPose.SegmentCount, order.Distinct().Count(), "no joint twice");
        Check.True(IndexIn(order, Segment.Wrist) < IndexIn(order, Segment.Palm), "the wrist before the palm");
        for (int k = 0; k < order.Count; ++k)
        {
            Segment parent = HandHierarchy.Parent(order[k]);
            if (parent != Segment.None)
                Check.True(IndexIn(order, parent) < k, order[k] + " after its parent " + parent);
        }

        // A rig parented like the OpenXR joints, setting world positions the way Transform does
        // (a node's world position = its parent's + its local offset; setting it keeps the
        // children's local offsets, so they move along). Targets: the simulated glove's pose.
        var targets = new Vec3[HandPose.SegmentCount];
        using (var t = new Tracker(new TrackerOptions { Convention = Convention.Unity }))
        {
            t.AddSource("sim:?motion=static&rate_hz=200");
            t.Start();
            HandPose hp = default(HandPose);
            Check.True(WaitFor(() => t.TryGetHandPose(Hand.Right, out hp) &&
                                     hp.GetSegment(Segment.Palm).IsPositionValid, 20), "hand pose");
            for (int i = 0; i < targets.Length; ++i)
                targets[i] = hp.GetSegment((Segment)i).PositionM;
        }
        var rig = new TranslationRig();
        foreach (var s in order)
            rig.SetWorld(s, targets[(int)s]);
        for (int i = 0; i < targets.Length; ++i)
            Check.Near(0, rig.Distance((Segment)i, targets[i]), 1e-5, (Segment)i + " stays where it was put");

        // The old loop (Segment order: palm 0 before wrist 1) drags the palm off its pose.
        var old = new TranslationRig();
        for (int i = 0; i < HandPose.SegmentCount; ++i)
            old.SetWorld((Segment)i, targets[i]);
        Check.True(old.Distance(Segment.Palm, targets[(int)Segment.Palm]) > 1e-3,
                   "the enum order moves the palm (the defect this order fixes)");

        // Only the assigned bones, still parents first, into a caller's buffer.
        var assigned = new bool[HandPose.SegmentCount];
        assigned[(int)Segment.IndexTip] = assigned[(int)Segment.Palm] = assigned[(int)Segment.Wrist] = true;
        assigned[(int)Segment.IndexProximal] = true;
        var buffer = new Segment[HandPose.SegmentCount];
        int n = HandHierarchy.FillApplyOrder(assigned, buffer);
        Check.Equal(4, n, "four assigned");
        Check.Equal("Wrist Palm IndexProximal IndexTip", string.Join(" ", buffer.Take(n)), "their order");
        Check.Equal(0, HandHierarchy.FillApplyOrder(new bool[3], buffer), "none assigned");
    }

    private static int IndexIn(IReadOnlyList<Segment> order, Segment s)
    {
        for (int k = 0; k < order.Count; ++k)
            if (order[k] == s)
                return k;
        return -1;
    }

    /// Positions only: enough to show a child carried along by its parent.
    private sealed class TranslationRig
    {
        private readonly double[,] _local = new double[HandPose.SegmentCount, 3];

        private double World(Segment s, int axis)
        {
            double w = 0;
            for (; s != Segment.None; s = HandHierarchy.Parent(s))
                w += _local[(int)s, axis];
            return w;
        }

        public void SetWorld(Segment s, Vec3 p)
        {
            Segment parent = HandHierarchy.Parent(s);
            double[] target = { p.X, p.Y, p.Z };
            for (int a = 0; a < 3; ++a)
                _local[(int)s, a] = target[a] - (parent == Segment.None ? 0 : World(parent, a));
        }

        public double Distance(Segment s, Vec3 p)
        {
            double dx = World(s, 0) - p.X, dy = World(s, 1) - p.Y, dz = World(s, 2) - p.Z;
            return Math.Sqrt(dx * dx + dy * dy + dz * dz);
        }
    }

    // SteadyhandSegmentFollower: renderers touched only when visibility changes ---------------

    public static void TestFollowerTouchesRenderersOnlyWhenVisibilityChanges()
    {
        // Follow runs twice a frame (Update and onBeforeRender); the old code collected the
        // renderers (GetComponentsInChildren, an array each time) on every call.
        var v = new VisibilitySwitch();
        bool[] valid = { false, false, true, true, true, false, true };
        int applied = 0;
        foreach (bool frame in valid)
            for (int call = 0; call < 2; ++call)
                if (v.ShouldApply(frame))
                    ++applied;
        Check.Equal(4, applied, "hidden once, shown, hidden, shown: 4 of 14 calls");
        Check.True(v.Visible, "last applied: shown");
        Check.True(!v.ShouldApply(true), "unchanged: nothing to do");
        v.Invalidate();  // the renderers were collected again (children changed)
        Check.True(v.ShouldApply(true), "applied again after a refresh");
    }

    // The editor's play-mode hook: only trackers nobody will dispose -------------------------

    public static void TestPlayModeExitLeavesComponentTrackersToTheirComponents()
    {
        // What the editor does on leaving play mode: ExitingPlayMode, then the scene's
        // components are disabled (each disposes its tracker), then EnteredEditMode.
        Func<PlayModeTransition, bool> policy = EditorLifecyclePolicy.DisposesOn;
        var lines = PlayModeExit(policy, scriptTrackers: 0);
        Check.Equal(0, lines.Count, "component trackers only: nothing disposed twice, nothing said: " +
                                    string.Join(" | ", lines));
        lines = PlayModeExit(policy, scriptTrackers: 2);
        Check.Equal(1, lines.Count, "a leaked script tracker is reported once");
        Check.True(lines[0].Contains("stopped 2 tracker(s)"), "counts the leaked ones only: " + lines[0]);

        // The old hook (ExitingPlayMode too) disposed the component's tracker and said so.
        lines = PlayModeExit(c => c == PlayModeTransition.ExitingPlayMode || c == PlayModeTransition.EnteredEditMode,
                             scriptTrackers: 0);
        Check.Equal(1, lines.Count, "the old hook's misleading line (sanity check of this test)");
        foreach (PlayModeTransition c in Enum.GetValues(typeof(PlayModeTransition)))
            Check.Equal(c == PlayModeTransition.EnteredEditMode, EditorLifecyclePolicy.DisposesOn(c), c.ToString());
        Check.True(EditorLifecyclePolicy.Report(0, "x") == null, "nothing to say for 0");
    }

    private static List<string> PlayModeExit(Func<PlayModeTransition, bool> disposesOn, int scriptTrackers)
    {
        var lines = new List<string>();
        Action<PlayModeTransition> hook = c =>
        {
            if (disposesOn(c))
            {
                string line = EditorLifecyclePolicy.Report(Tracker.DisposeAll(), "play mode ended");
                if (line != null)
                    lines.Add(line);
            }
        };
        var component = new Tracker();  // what a SteadyhandTracker owns
        component.AddSource("sim:");
        component.Start();
        var leaked = new List<Tracker>();
        for (int i = 0; i < scriptTrackers; ++i)
            leaked.Add(new Tracker());
        hook(PlayModeTransition.ExitingPlayMode);
        component.Dispose();  // the component's OnDisable
        hook(PlayModeTransition.EnteredEditMode);
        Check.Equal(0, Tracker.LiveCount, "no tracker left");
        Check.True(leaked.All(t => t.IsDisposed), "leaked trackers disposed");
        return lines;
    }

    // SteadyhandTracker: the automatic tare retries on an interval and logs once --------------

    public static void TestAutoCalibrationRetriesOnAnIntervalAndLogsOnce()
    {
        // A running tracker without a glove: every tare fails (no palm orientation), as while a
        // real glove is still connecting. 90 frames a second for 10 s, first try after 2 s.
        using (var t = new Tracker())
        {
            t.Start();
            var auto = new AutoCalibration(2.0, 0.5);
            auto.Restart(100.0);
            int tries = 0, logs = 0;
            string firstError = null;
            for (int frame = 0; frame <= 900; ++frame)
            {
                double now = 100.0 + frame / 90.0;
                if (!auto.ShouldTry(now))
                    continue;
                Check.True(now >= 102.0 - 1e-9, "not before the delay");
                ++tries;
                string error;
                if (t.TryCalibrateFlatHand(Hand.Right, true, out error))
                    auto.Succeeded();
                else if (auto.Failed(now))
                {
                    ++logs;
                    firstError = error;
                }
            }
            // The old Update tried (and built an error string) on each of the 720 frames after 2 s.
            Check.True(tries >= 16 && tries <= 17, "one try per 0.5 s over 8 s, got " + tries);
            Check.Equal(tries, auto.Attempts, "attempts counted");
            Check.Equal(1, logs, "the failure is logged once");
            Check.True(firstError != null && firstError.StartsWith("SH_ERROR_NOT_READY", StringComparison.Ordinal),
                       "the logged reason: " + firstError);
            Check.True(!auto.IsDone, "still trying");
            auto.Succeeded();
            Check.True(auto.IsDone && !auto.ShouldTry(1e6), "no try after a success");
            auto.Restart(200.0);  // the component re-enabled: start over, may log again
            Check.True(!auto.ShouldTry(201.9) && auto.ShouldTry(202.0), "delay from the restart");
            Check.True(auto.Failed(202.0), "a new session logs its first failure");
        }
        var never = new AutoCalibration(-1, 0.5);
        never.Restart(0);
        Check.True(!never.Enabled && !never.ShouldTry(1e6), "a negative delay never tries");
        var tight = new AutoCalibration(0, 0);
        Check.Near(0.05, tight.RetryIntervalS, 1e-12, "the interval has a floor");
    }

    // The inspector: missing and stale libraries caught, probed and reported once -------------

    [DllImport("steadyhand_not_installed", EntryPoint = "sh_get_api_version")]
    private static extern uint MissingLibraryApiVersion();

    [DllImport("steadyhand", EntryPoint = "sh_function_of_a_newer_build")]
    private static extern uint StaleLibraryFunction();

    public static void TestInspectorLibraryCheckCatchesMissingAndStaleOnce()
    {
        int calls = 0;
        var missing = new LibraryCheck((out string m) =>
        {
            ++calls;
            m = "v" + MissingLibraryApiVersion();
            return true;
        });
        var stale = new LibraryCheck((out string m) =>
        {
            ++calls;
            m = "v" + StaleLibraryFunction();
            return true;
        });
        int reports = 0;
        for (int repaint = 0; repaint < 100; ++repaint)
        {
            // What the inspector does on every repaint (the old one caught DllNotFoundException
            // only and called the library on every repaint).
            foreach (var c in new[] { missing, stale })
            {
                Check.True(c.Message.Length > 0 && !c.IsCompatible, "a message to show");
                if (c.TakeReport())
                    ++reports;
            }
        }
        Check.Equal(LibraryState.Missing, missing.State, "DllNotFoundException: missing");
        Check.Equal(LibraryState.Stale, stale.State, "EntryPointNotFoundException: stale");
        Check.True(missing.IsUnusable && stale.IsUnusable, "neither can be called");
        Check.True(missing.Message.Contains("missing from Runtime/Plugins"), missing.Message);
        Check.True(stale.Message.Contains("older than this package") && stale.Message.Contains("sh_function_of_a_newer_build"),
                   stale.Message);
        Check.Equal(2, calls, "each probed once in 100 repaints");
        Check.Equal(2, reports, "each reported once");
        stale.Recheck();
        Check.True(stale.TakeReport(), "after a recheck a problem still there is reported again");
        Check.Equal(3, calls, "the recheck probed again");

        var real = new LibraryCheck();
        Check.Equal(LibraryState.Compatible, real.State, "the freshly built library: " + real.Message);
        Check.True(!real.TakeReport(), "nothing to report");
        Check.True(real.Message.Contains(Library.BindingVersion), "the versions: " + real.Message);
        var older = new LibraryCheck((out string m) => { m = "API 9.0"; return false; });
        Check.Equal(LibraryState.Incompatible, older.State, "a false probe: incompatible");
        Check.True(!older.IsUnusable && older.TakeReport() && !older.TakeReport(), "reported once");
        Check.Throws<InvalidOperationException>(
            () => Console.WriteLine(new LibraryCheck((out string m) => { throw new InvalidOperationException("bug"); }).State),
            "other exceptions are not swallowed");
    }

    // SteadyhandTracker.calibrationFile: persistentDataPath, not the working directory -------

    public static void TestCalibrationFileResolvesAgainstTheBaseFolderNotTheWorkingDirectory()
    {
        string root = Path.Combine(Path.GetTempPath(), "sh-cs-calpath-" + Guid.NewGuid().ToString("N"));
        string persistent = Path.Combine(root, "persistent");
        string streaming = Path.Combine(root, "streaming");
        string cwd = Path.Combine(root, "cwd");
        string previousCwd = Directory.GetCurrentDirectory();
        Directory.CreateDirectory(persistent);
        Directory.CreateDirectory(streaming);
        Directory.CreateDirectory(cwd);
        try
        {
            var bases = new[] { persistent, streaming };
            using (var t = new Tracker())
            {
                t.AddSource("sim:?motion=static");
                t.SaveCalibration(Path.Combine(persistent, "glove.json"));
                t.SaveCalibration(Path.Combine(streaming, "shipped.json"));
            }
            // The working directory holds a broken file of the same name: the old component
            // (LoadCalibration of the name as given) would read it and fail to start.
            File.WriteAllText(Path.Combine(cwd, "glove.json"), "{ not calibration");
            Directory.SetCurrentDirectory(cwd);

            Check.Equal(Path.Combine(persistent, "glove.json"), CalibrationFile.Resolve("glove.json", bases),
                        "relative: in persistentDataPath");
            Check.Equal(Path.Combine(streaming, "shipped.json"), CalibrationFile.Resolve("shipped.json", bases),
                        "relative, only in StreamingAssets: there");
            Check.Equal(Path.Combine(persistent, "new.json"), CalibrationFile.Resolve("new.json", bases),
                        "relative, nowhere: where it would be saved");
            string absolute = Path.Combine(streaming, "shipped.json");
            Check.Equal(absolute, CalibrationFile.Resolve(absolute, bases), "absolute: as given");
            Check.True(CalibrationFile.Resolve("", bases) == null && CalibrationFile.Resolve(null, bases) == null,
                       "not set");
            Check.Throws<ArgumentException>(() => CalibrationFile.Resolve("x.json", new string[0]), "no base folder");

            using (var t = new Tracker())
            {
                t.AddSource("sim:?motion=static");
                var r = CalibrationFile.Load(t, "glove.json", bases);
                Check.Equal(CalibrationFileStatus.Loaded, r.Status, "loaded from persistentDataPath: " + r.Message);
                Check.Equal(Path.Combine(persistent, "glove.json"), r.Path, "the file used");
                Check.Equal("", r.Message, "nothing to say");
            }
            using (var t = new Tracker())
            {
                t.AddSource("sim:?motion=static");
                var r = CalibrationFile.Load(t, "gone.json", bases);
                Check.Equal(CalibrationFileStatus.Missing, r.Status, "missing");
                Check.True(r.Message.Contains("not found") && r.Message.Contains(persistent), r.Message);
                t.Start();  // the component starts the tracker anyway
                Check.True(t.IsRunning, "a missing file does not stop the tracker");
            }
            using (var t = new Tracker())
            {
                t.AddSource("sim:?motion=static");
                var r = CalibrationFile.Load(t, Path.Combine(cwd, "glove.json"), bases);
                Check.Equal(CalibrationFileStatus.Rejected, r.Status, "not calibration JSON");
                Check.True(r.Message.Contains("SH_ERROR_FORMAT"), r.Message);
                t.Start();
                Check.True(t.IsRunning, "a rejected file does not stop the tracker either");
                Check.Equal(CalibrationFileStatus.NotSet, CalibrationFile.Load(t, "", bases).Status, "not set");
            }
        }
        finally
        {
            Directory.SetCurrentDirectory(previousCwd);
            Directory.Delete(root, true);
        }
    }
}
