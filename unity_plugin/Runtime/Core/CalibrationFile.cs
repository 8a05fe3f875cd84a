// steadyhand — where a configured calibration file is, and loading it without stopping the tracker.
// SPDX-License-Identifier: MIT
// Plain C# (C# 7.2, no UnityEngine): compiled by Unity and by Mono's mcs in CI.
using System;
using System.Collections.Generic;
using System.IO;

namespace Steadyhand
{
    public enum CalibrationFileStatus
    {
        /// <summary>No file configured; nothing done.</summary>
        NotSet = 0,
        /// <summary>Loaded and applied.</summary>
        Loaded = 1,
        /// <summary>No such file: the tracker starts uncalibrated (a warning).</summary>
        Missing = 2,
        /// <summary>The file exists but the library refused it (unreadable or not calibration
        /// JSON; nothing applied): the tracker starts uncalibrated (an error).</summary>
        Rejected = 3,
    }

    public struct CalibrationFileResult
    {
        public CalibrationFileStatus Status;
        /// <summary>The resolved path ("" when not set).</summary>
        public string Path;
        /// <summary>What to tell the user ("" when loaded or not set).</summary>
        public string Message;
    }

    /// <summary>
    /// A calibration file name as configured on a component: an absolute path is used as it is;
    /// a relative one is looked up in each base folder in turn (the component passes
    /// Application.persistentDataPath, then Application.streamingAssetsPath) — never against the
    /// process's working directory, which in the editor is the project folder and in a player is
    /// wherever it was launched from.
    /// </summary>
    public static class CalibrationFile
    {
        /// <summary>
        /// The path to load: absolute unchanged; relative: in the first base folder that holds
        /// it, else in the first base folder (where it would be saved). Null for null/empty.
        /// </summary>
        public static string Resolve(string configured, IList<string> baseFolders)
        {
            if (string.IsNullOrEmpty(configured))
                return null;
            if (Path.IsPathRooted(configured))
                return configured;
            string first = null;
            if (baseFolders != null)
            {
                foreach (var folder in baseFolders)
                {
                    if (string.IsNullOrEmpty(folder))
                        continue;
                    string candidate = Path.Combine(folder, configured);
                    if (first == null)
                        first = candidate;
                    if (File.Exists(candidate))
                        return candidate;
                }
            }
            if (first == null)
                throw new ArgumentException("a relative calibration file needs a base folder", "baseFolders");
            return first;
        }

        /// <summary>
        /// Resolves <paramref name="configured"/> and loads it into <paramref name="tracker"/>.
        /// Never throws for a missing or rejected file: the result says what happened and the
        /// caller starts the tracker anyway.
        /// </summary>
        public static CalibrationFileResult Load(Tracker tracker, string configured, IList<string> baseFolders)
        {
            if (tracker == null)
                throw new ArgumentNullException("tracker");
            var r = new CalibrationFileResult { Status = CalibrationFileStatus.NotSet, Path = "", Message = "" };
            string path = Resolve(configured, baseFolders);
            if (path == null)
                return r;
            r.Path = path;
            if (!File.Exists(path))
            {
                r.Status = CalibrationFileStatus.Missing;
                r.Message = "calibration file \"" + path + "\" not found" +
                            (Path.IsPathRooted(configured) ? "" : " (a relative name is looked up in " +
                             string.Join(", ", Folders(baseFolders)) + ")") +
                            "; the tracker starts uncalibrated";
                return r;
            }
            try
            {
                tracker.LoadCalibration(path);
                r.Status = CalibrationFileStatus.Loaded;
            }
            catch (SteadyhandException e)
            {
                r.Status = CalibrationFileStatus.Rejected;
                r.Message = "calibration file \"" + path + "\" not loaded: " + e.Message +
                            "; the tracker starts uncalibrated";
            }
            return r;
        }

        private static string[] Folders(IList<string> baseFolders)
        {
            var list = new List<string>();
            if (baseFolders != null)
                foreach (var f in baseFolders)
                    if (!string.IsNullOrEmpty(f))
                        list.Add(f);
            return list.ToArray();
        }
    }
}
