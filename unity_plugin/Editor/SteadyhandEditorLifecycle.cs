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
            // from scripts and never disposed: on EnteredEditMode only (EditorLifecyclePolicy
            // says why), after the play-mode scene and its components are gone.
            if (EditorLifecyclePolicy.DisposesOn(Map(change)))
                Report(Tracker.DisposeAll(), "play mode ended");
        }

        private static PlayModeTransition Map(PlayModeStateChange change)
        {
            switch (change)
            {
                case PlayModeStateChange.EnteredEditMode: return PlayModeTransition.EnteredEditMode;
                case PlayModeStateChange.ExitingEditMode: return PlayModeTransition.ExitingEditMode;
                case PlayModeStateChange.EnteredPlayMode: return PlayModeTransition.EnteredPlayMode;
                default: return PlayModeTransition.ExitingPlayMode;
            }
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
            string line = EditorLifecyclePolicy.Report(n, why);
            if (line != null)
                Debug.Log(line);
        }
    }
}
