// steadyhand — the tracker's inspector: the serialized settings, then each source's live status.
// SPDX-License-Identifier: MIT
// UnityEditor code: compiled by Unity only (not in CI; see the package README).
using UnityEditor;
using UnityEngine;

namespace Steadyhand.Editor
{
    [CustomEditor(typeof(SteadyhandTracker))]
    internal sealed class SteadyhandTrackerEditor : UnityEditor.Editor
    {
        // One probe per editor session (a loaded native library stays loaded until the editor
        // restarts), one console line per problem; the help box shows it on every repaint.
        private static readonly LibraryCheck s_library = new LibraryCheck();

        public override bool RequiresConstantRepaint()
        {
            return Application.isPlaying;
        }

        public override void OnInspectorGUI()
        {
            DrawDefaultInspector();
            var component = (SteadyhandTracker)target;
            EditorGUILayout.Space();
            EditorGUILayout.LabelField("Native library", EditorStyles.boldLabel);
            // Missing (DllNotFoundException) and stale (EntryPointNotFoundException) libraries
            // are both caught inside LibraryCheck, once.
            EditorGUILayout.HelpBox(s_library.Message, s_library.IsCompatible ? MessageType.None : MessageType.Error);
            if (s_library.TakeReport())
                Debug.LogError("steadyhand: " + s_library.Message, target);
            if (!s_library.IsCompatible && GUILayout.Button("Check the native library again"))
                s_library.Recheck();
            if (s_library.IsUnusable)
                return;
            if (!string.IsNullOrEmpty(component.LastError))
                EditorGUILayout.HelpBox(component.LastError, MessageType.Warning);

            var tracker = component.Tracker;
            EditorGUILayout.LabelField("Sources", EditorStyles.boldLabel);
            if (tracker == null || tracker.IsDisposed)
            {
                EditorGUILayout.LabelField(Application.isPlaying ? "not running" : "starts in play mode");
                return;
            }
            foreach (uint id in tracker.Sources)
            {
                SourceStatus s;
                if (!tracker.TryGetSourceStatus(id, out s))
                    continue;
                EditorGUILayout.LabelField(s.GetUri(), EditorStyles.miniBoldLabel);
                EditorGUI.indentLevel++;
                EditorGUILayout.LabelField("state", Library.SourceStateName(s.State));
                EditorGUILayout.LabelField("rate", string.Format("{0:F1} Hz per channel, {1} channels", s.SampleRateHz, s.ChannelCount));
                EditorGUILayout.LabelField("packets / errors", string.Format("{0} / {1} (checksum {2}, dropped frames {3}, reconnects {4})",
                                                                             s.Packets, s.Errors, s.ChecksumErrors, s.DroppedFrames, s.Reconnects));
                string device = s.GetDevice();
                if (device.Length > 0)
                    EditorGUILayout.LabelField("device", device + " " + s.GetFirmware());
                string error = s.GetLastError();
                if (error.Length > 0)
                    EditorGUILayout.HelpBox(error, s.State == SourceState.Failed ? MessageType.Error : MessageType.Warning);
                EditorGUI.indentLevel--;
            }
            HandPose hand;
            for (int h = 0; h < 2; ++h)
            {
                if (!tracker.TryGetHandPose((Hand)h, out hand))
                    continue;
                EditorGUILayout.LabelField(((Hand)h) + " hand",
                                           string.Format("index flexion {0:F2} rad{1}", hand.IndexFlexionRad,
                                                         hand.IsIndexFlexed ? " (flexed)" : ""));
            }
            if (Application.isPlaying && GUILayout.Button("Calibrate flat hand (right)"))
                component.CalibrateFlatHand(Hand.Right);
        }
    }
}
