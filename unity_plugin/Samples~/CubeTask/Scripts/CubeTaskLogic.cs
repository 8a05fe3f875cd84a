// steadyhand sample — the paper's cube-acquisition task, as plain C# (no UnityEngine), so the
// rules are tested outside Unity (tests/bindings/csharp). CubeTaskController feeds it.
// SPDX-License-Identifier: MIT
//
// Rules: docs/cube-task.md of the steadyhand repository (shared by the demo, this sample and
// the Godot sample), in short:
//  - The origin is the touch point (the index knuckle, SH_SEGMENT_INDEX_PROXIMAL) in the first
//    valid pose. Cubes have 0.10 m edges; the blue start cube is centred on the origin, the five
//    red cubes 0.25 m away: front, left, right, up, down (Unity: +Z, -X, +X, +Y, -Y).
//  - A cube is touched while the knuckle is inside it (boundary included). A flex is a
//    FLEX_BEGIN event; a flex while touching the shown cube acquires it (a flex that began
//    before the hand arrived does not count: flex events are edges, not states).
//  - Acquiring the blue cube starts a trial's clock; each red cube's time runs from the previous
//    acquisition. After the fifth the blue cube is shown again; after Trials trials the task is
//    finished. Times come from the events' timestamps (tracker clock).
using System;
using System.Collections.Generic;
using System.Globalization;
using System.Text;

namespace Steadyhand.Samples.CubeTask
{
    public enum CubeTaskPhase
    {
        WaitingForStart,
        Reaching,
        Finished,
    }

    public sealed class CubeTaskLogic
    {
        public static readonly string[] CubeNames = { "front", "left", "right", "up", "down" };

        // Unit directions in Unity's convention (left-handed, Y up, +Z forward).
        private static readonly float[,] Directions =
            { { 0, 0, 1 }, { -1, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, -1, 0 } };

        public float CubeDistanceM = 0.25f;
        /// <summary>Edge length of every cube (docs/cube-task.md: 0.10 m).</summary>
        public float CubeSizeM = 0.10f;
        public int Trials = 3;

        private Vec3 _origin;
        private Vec3 _touch;
        private bool _hasTouch;
        private readonly List<double[]> _results = new List<double[]>();
        private double[] _current;
        private int _cube;
        private double _lastTime;

        public CubeTaskLogic(Vec3 origin)
        {
            _origin = origin;
            Phase = CubeTaskPhase.WaitingForStart;
        }

        public CubeTaskPhase Phase { get; private set; }

        /// <summary>The red cube shown now (0..4), or -1 while the blue cube is shown / finished.</summary>
        public int CurrentCube
        {
            get { return Phase == CubeTaskPhase.Reaching ? _cube : -1; }
        }

        public int CompletedTrials
        {
            get { return _results.Count; }
        }

        /// <summary>Per completed trial, the five cube times in seconds.</summary>
        public IList<double[]> Results
        {
            get { return _results.AsReadOnly(); }
        }

        /// <summary>The time of the red cube acquired last, seconds.</summary>
        public double LastCubeTimeS { get; private set; }

        public Vec3 Origin
        {
            get { return _origin; }
        }

        public Vec3 CubeCenter(int cube)
        {
            return new Vec3(_origin.X + CubeDistanceM * Directions[cube, 0],
                            _origin.Y + CubeDistanceM * Directions[cube, 1],
                            _origin.Z + CubeDistanceM * Directions[cube, 2]);
        }

        /// <summary>True if p is inside the cube centred at c (boundary included).</summary>
        public bool Touches(Vec3 c, Vec3 p)
        {
            float h = CubeSizeM * 0.5f;
            return Math.Abs(p.X - c.X) <= h && Math.Abs(p.Y - c.Y) <= h && Math.Abs(p.Z - c.Z) <= h;
        }

        /// <summary>Every frame, first: the newest touch point (the index knuckle's position).</summary>
        public void OnPose(Vec3 knuckle)
        {
            _touch = knuckle;
            _hasTouch = true;
        }

        /// <summary>
        /// Then for every FLEX_BEGIN event of the task's hand, with its timestamp in seconds.
        /// Returns -2 if the blue cube was acquired (a trial starts), the red cube's index (0..4)
        /// if one was acquired, -1 if the flex touched nothing shown.
        /// </summary>
        public int OnFlexBegin(double timeS)
        {
            if (!_hasTouch)
                return -1;
            switch (Phase)
            {
                case CubeTaskPhase.WaitingForStart:
                    if (!Touches(_origin, _touch))
                        return -1;
                    Phase = CubeTaskPhase.Reaching;
                    _cube = 0;
                    _current = new double[CubeNames.Length];
                    _lastTime = timeS;
                    return -2;
                case CubeTaskPhase.Reaching:
                    if (!Touches(CubeCenter(_cube), _touch))
                        return -1;
                    _current[_cube] = timeS - _lastTime;
                    LastCubeTimeS = _current[_cube];
                    _lastTime = timeS;
                    int acquired = _cube++;
                    if (_cube == CubeNames.Length)
                    {
                        _results.Add(_current);
                        _current = null;
                        Phase = _results.Count >= Trials ? CubeTaskPhase.Finished : CubeTaskPhase.WaitingForStart;
                    }
                    return acquired;
                default:
                    return -1;
            }
        }

        /// <summary>
        /// Table 1: rows n, mean, sd (sample, n - 1), min, max; columns front, left, right, up,
        /// down, total (seconds). NaN where there are no trials.
        /// </summary>
        public double[,] Table()
        {
            int cols = CubeNames.Length + 1;
            var t = new double[5, cols];
            int n = _results.Count;
            for (int c = 0; c < cols; ++c)
            {
                double mean = 0, min = double.MaxValue, max = double.MinValue;
                foreach (var trial in _results)
                {
                    double x = Column(trial, c);
                    mean += x;
                    min = Math.Min(min, x);
                    max = Math.Max(max, x);
                }
                mean = n > 0 ? mean / n : double.NaN;
                double ss = 0;
                foreach (var trial in _results)
                    ss += (Column(trial, c) - mean) * (Column(trial, c) - mean);
                t[0, c] = n;
                t[1, c] = mean;
                t[2, c] = n > 1 ? Math.Sqrt(ss / (n - 1)) : (n == 1 ? 0.0 : double.NaN);
                t[3, c] = n > 0 ? min : double.NaN;
                t[4, c] = n > 0 ? max : double.NaN;
            }
            return t;
        }

        private static double Column(double[] trial, int c)
        {
            if (c < trial.Length)
                return trial[c];
            double sum = 0;
            foreach (var x in trial)
                sum += x;
            return sum;
        }

        /// <summary>The results CSV of docs/cube-task.md: one row per completed trial.</summary>
        public string ResultsCsv(string subject)
        {
            var ci = CultureInfo.InvariantCulture;
            string id = (subject ?? "").Replace(',', '_').Replace('\n', '_').Replace('\r', '_');
            var sb = new StringBuilder("subject_id,trial,front_s,left_s,right_s,up_s,down_s,total_s\n");
            for (int i = 0; i < _results.Count; ++i)
            {
                sb.Append(id).Append(',').Append((i + 1).ToString(ci));
                for (int c = 0; c <= CubeNames.Length; ++c)
                    sb.Append(',').Append(Column(_results[i], c).ToString("F3", ci));
                sb.Append('\n');
            }
            return sb.ToString();
        }

        /// <summary>Table 1 as CSV (header statistic,front_s,...,total_s; rows n, mean, sd, min, max).</summary>
        public string TableCsv()
        {
            var ci = CultureInfo.InvariantCulture;
            var t = Table();
            string[] rows = { "n", "mean", "sd", "min", "max" };
            var sb = new StringBuilder("statistic,front_s,left_s,right_s,up_s,down_s,total_s\n");
            for (int r = 0; r < rows.Length; ++r)
            {
                sb.Append(rows[r]);
                for (int c = 0; c <= CubeNames.Length; ++c)
                    sb.Append(',').Append(r == 0 ? ((int)t[r, c]).ToString(ci) : t[r, c].ToString("F3", ci));
                sb.Append('\n');
            }
            return sb.ToString();
        }
    }
}
