// steadyhand — the paper's cube task (docs/cube-task.md) over the library's sh_cube_task_*.
// SPDX-License-Identifier: MIT
//
// The rules (targets, touch test, flex acquisition, times, Table 1) live in the native library,
// once for every front end; this class only owns the handle and passes structs across. Feed it
// every frame the hand pose (Update) and then every event of that frame (HandleEvent); render
// GetState(). Positions are in the convention given (the tracker's: Convention.Unity in Unity).
// Plain C# (C# 7.2, no UnityEngine): compiled by Unity and by Mono's mcs in CI.
using System;
using System.Runtime.InteropServices;
using Steadyhand.Interop;

namespace Steadyhand
{
    public sealed class CubeTask : IDisposable
    {
        /// <summary>Red cubes a trial (front, left, right, up, down).</summary>
        public const int RedCubeCount = 5;

        private IntPtr _task;

        /// <summary>Creates a task waiting for the hand. Throws SteadyhandException on a bad
        /// setting (the library's message names it).</summary>
        public CubeTask(int trials = 3, Hand hand = Hand.Right, Convention convention = Convention.Unity,
                        string subjectId = "subject", float cubeEdgeM = 0.10f, float cubeDistanceM = 0.25f)
        {
            var d = new CubeTaskDesc();
            uint size = (uint)Marshal.SizeOf(typeof(CubeTaskDesc));
            Library.Check(NativeMethods.sh_cube_task_desc_init_sized(ref d, size), "sh_cube_task_desc_init_sized");
            d.Trials = trials < 0 ? 0u : (uint)trials;
            d.Hand = hand;
            d.Convention = convention;
            d.CubeEdgeM = cubeEdgeM;
            d.CubeDistanceM = cubeDistanceM;
            d.SetSubjectId(subjectId);
            Library.Check(NativeMethods.sh_cube_task_create(ref d, out _task), "sh_cube_task_create");
            Hand = hand;
        }

        ~CubeTask()
        {
            Dispose();
        }

        public Hand Hand { get; private set; }

        public bool IsDisposed
        {
            get { return _task == IntPtr.Zero; }
        }

        public void Dispose()
        {
            IntPtr t = _task;
            _task = IntPtr.Zero;
            if (t != IntPtr.Zero)
                NativeMethods.sh_cube_task_destroy(t);
            GC.SuppressFinalize(this);
        }

        private IntPtr H
        {
            get
            {
                if (_task == IntPtr.Zero)
                    throw new ObjectDisposedException("CubeTask");
                return _task;
            }
        }

        /// <summary>"front", "left", "right", "up", "down" for 0 - 4; null otherwise.</summary>
        public static string CubeName(int redCube)
        {
            return Utf8.FromPtr(NativeMethods.sh_cube_name(redCube));
        }

        /// <summary>Every frame, first: the task hand's pose (Tracker.GetHandPose).</summary>
        public void Update(HandPose pose)
        {
            Library.Check(NativeMethods.sh_cube_task_update(H, ref pose), "sh_cube_task_update");
        }

        /// <summary>Then every event of the frame (only FLEX_BEGIN of the task's hand acts).</summary>
        public void HandleEvent(TrackerEvent e)
        {
            Library.Check(NativeMethods.sh_cube_task_handle_event(H, ref e), "sh_cube_task_handle_event");
        }

        public CubeTaskState GetState()
        {
            var s = new CubeTaskState();
            s.StructSize = (uint)Marshal.SizeOf(typeof(CubeTaskState));
            Library.Check(NativeMethods.sh_cube_task_get_state(H, ref s), "sh_cube_task_get_state");
            return s;
        }

        /// <summary>Completed trial index (0 .. TrialsDone - 1).</summary>
        public CubeTrial GetTrial(int index)
        {
            var t = new CubeTrial();
            t.StructSize = (uint)Marshal.SizeOf(typeof(CubeTrial));
            Library.Check(NativeMethods.sh_cube_task_get_trial(H, index < 0 ? uint.MaxValue : (uint)index, ref t),
                          "sh_cube_task_get_trial");
            return t;
        }

        /// <summary>Table 1 over the completed trials.</summary>
        public CubeSummary GetSummary()
        {
            var s = new CubeSummary();
            s.Cube = new CubeStat[RedCubeCount];
            s.StructSize = (uint)Marshal.SizeOf(typeof(CubeSummary));
            Library.Check(NativeMethods.sh_cube_task_get_summary(H, ref s), "sh_cube_task_get_summary");
            return s;
        }

        /// <summary>Writes the results CSV and Table 1 as CSV (either path may be null).</summary>
        public void WriteCsv(string resultsCsvPath, string table1CsvPath)
        {
            Library.Check(NativeMethods.sh_cube_task_write_csv(H, Utf8.ToNative(resultsCsvPath),
                                                               Utf8.ToNative(table1CsvPath)),
                          "sh_cube_task_write_csv");
        }
    }
}
