// steadyhand — stops every native thread when play mode ends and before a domain reload.
// SPDX-License-Identifier: MIT
// The editor never unloads native plugins: a tracker left running would keep its driver
// threads (and serial ports) alive across play sessions and script recompiles.
// UnityEditor code: compiled by Unity only (not in CI; see the package README).
using UnityEditor;
using UnityEngine;

namespace Steadyhand.Editor
{
    [InitializeOnLoad]
    internal static class SteadyhandEditorLifecycle
    {
        static SteadyhandEditorLifecycle()
        {
            EditorApplication.playModeStateChanged += OnPlayModeChanged;
            AssemblyReloadEvents.beforeAssemblyReload += OnBeforeAssemblyReload;
            EditorApplication.quitting += OnQuitting;
        }

        private static void OnPlayModeChanged(PlayModeStateChange change)
        {
            // Components dispose their trackers in OnDisable; this catches trackers created
            // from scripts and never disposed.
            if (change == PlayModeStateChange.ExitingPlayMode || change == PlayModeStateChange.EnteredEditMode)
                Report(Tracker.DisposeAll(), "play mode ended");
        }

        private static void OnBeforeAssemblyReload()
        {
            Report(Tracker.DisposeAll(), "domain reload");
        }

        private static void OnQuitting()
        {
            Tracker.DisposeAll();
        }

        private static void Report(int n, string why)
        {
            if (n > 0)
                Debug.Log(string.Format("steadyhand: stopped {0} tracker(s) still running ({1}).", n, why));
        }
    }
}
