// steadyhand — which editor moments stop trackers left running, and what is said about it.
// SPDX-License-Identifier: MIT
// Plain C# (C# 7.2, no UnityEngine): compiled by Unity and by Mono's mcs in CI. The editor
// hook (Editor/SteadyhandEditorLifecycle.cs) maps UnityEditor's PlayModeStateChange onto
// PlayModeTransition by name and asks this class.
namespace Steadyhand
{
    /// <summary>UnityEditor.PlayModeStateChange, mirrored so that the decision is testable.</summary>
    public enum PlayModeTransition
    {
        EnteredEditMode,
        ExitingEditMode,
        EnteredPlayMode,
        ExitingPlayMode,
    }

    public static class EditorLifecyclePolicy
    {
        /// <summary>
        /// Whether this play-mode change disposes every live tracker. Only EnteredEditMode: at
        /// ExitingPlayMode the scene is still loaded and every component still owns its tracker
        /// (it disposes it in OnDisable, which runs after); disposing there would dispose trackers
        /// that are about to be disposed and report them as left running. At EnteredEditMode the
        /// components are gone, so whatever is still live was created by a script and never
        /// disposed.
        /// </summary>
        public static bool DisposesOn(PlayModeTransition change)
        {
            return change == PlayModeTransition.EnteredEditMode;
        }

        /// <summary>The console line for <paramref name="stopped"/> trackers, or null (say nothing).</summary>
        public static string Report(int stopped, string why)
        {
            if (stopped <= 0)
                return null;
            return string.Format("steadyhand: stopped {0} tracker(s) created by scripts and never disposed ({1}).",
                                 stopped, why);
        }
    }
}
