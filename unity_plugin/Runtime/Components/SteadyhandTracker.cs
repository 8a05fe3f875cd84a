// steadyhand — the tracker component: owns a Tracker in Unity's convention, started with the
// component, stopped (threads joined) when it is disabled or destroyed.
// SPDX-License-Identifier: MIT
// UnityEngine code: compiled by Unity only (not in CI; see the package README).
using System;
using System.Collections.Generic;
using UnityEngine;
using UnityEngine.Events;

namespace Steadyhand
{
    [Serializable]
    public class HandFlexEvent : UnityEvent<Hand, float>
    {
    }

    [Serializable]
    public class SourceEvent : UnityEvent<uint>
    {
    }

    [Serializable]
    public class HandEvent : UnityEvent<Hand>
    {
    }

    /// <summary>
    /// Put one in the scene. It opens its sources when enabled and stops them when disabled.
    /// Followers read poses from it; flex and source events are raised as UnityEvents in Update.
    /// </summary>
    [AddComponentMenu("Steadyhand/Steadyhand Tracker")]
    [DefaultExecutionOrder(-1000)]
    [DisallowMultipleComponent]
    public sealed class SteadyhandTracker : MonoBehaviour
    {
        [Tooltip("Source URIs (see Documentation~): \"sim:\", \"yost:/dev/ttyACM0?segment=palm\", \"natnet://127.0.0.1?rigid_body=Hand\".")]
        [SerializeField] private List<string> sources = new List<string> { "sim:" };

        [Tooltip("Orientation correction: Default (the library's, Improved today), or explicitly Off (gyro only), Paper (the seed paper), Improved.")]
        [SerializeField] private CorrectionMode correctionMode = CorrectionMode.Default;

        [Tooltip("Least severe native message written to the Console.")]
        [SerializeField] private LogLevel logLevel = LogLevel.Warning;

        [Tooltip("Optional calibration file (JSON) loaded after the sources are added. A relative name is looked up in Application.persistentDataPath, then in StreamingAssets; a missing file is a warning and the tracker starts uncalibrated.")]
        [SerializeField] private string calibrationFile = "";

        [Tooltip("Flat-hand tare of this hand this many seconds after start (negative: never).")]
        [SerializeField] private float autoCalibrateAfterSeconds = -1f;
        [SerializeField] private Hand autoCalibrateHand = Hand.Right;
        [Tooltip("Seconds between automatic tare tries while it cannot succeed yet (no valid palm orientation); the first failure is logged once.")]
        [SerializeField] private float autoCalibrateRetrySeconds = (float)AutoCalibration.DefaultRetryIntervalS;

        [Header("Events (raised in Update, on the main thread)")]
        public HandFlexEvent onFlexBegin = new HandFlexEvent();
        public HandFlexEvent onFlexEnd = new HandFlexEvent();
        public SourceEvent onSourceConnected = new SourceEvent();
        public SourceEvent onSourceDisconnected = new SourceEvent();
        public SourceEvent onSourceError = new SourceEvent();
        public HandEvent onCalibrationDone = new HandEvent();

        private Tracker _tracker;
        private TrackerEvent _event;
        private AutoCalibration _autoCalibration;
        private string _lastError = "";

        /// <summary>The running tracker, or null while disabled (or after a failed start).</summary>
        public Tracker Tracker
        {
            get { return _tracker; }
        }

        public IList<string> SourceUris
        {
            get { return sources; }
        }

        /// <summary>The event being dispatched (valid inside a UnityEvent listener): its timestamp,
        /// source, value.</summary>
        public TrackerEvent CurrentEvent
        {
            get { return _event; }
        }

        /// <summary>The last error of starting the tracker ("" if none); shown by the inspector.</summary>
        public string LastError
        {
            get { return _lastError; }
        }

        private void OnEnable()
        {
            _lastError = "";
            try
            {
                _tracker = new Tracker(new TrackerOptions
                {
                    Convention = Convention.Unity,
                    CorrectionMode = correctionMode,
                    LogLevel = logLevel,
                });
                foreach (var uri in sources)
                {
                    if (string.IsNullOrEmpty(uri))
                        continue;
                    uint id;
                    string error;
                    if (!_tracker.TryAddSource(uri, out id, out error))
                    {
                        _lastError = error;
                        Debug.LogError("steadyhand: cannot add source \"" + uri + "\": " + error, this);
                    }
                }
                var calibration = CalibrationFile.Load(
                    _tracker, calibrationFile,
                    new[] { Application.persistentDataPath, Application.streamingAssetsPath });
                if (calibration.Status == CalibrationFileStatus.Missing)
                    Debug.LogWarning("steadyhand: " + calibration.Message, this);
                else if (calibration.Status == CalibrationFileStatus.Rejected)
                    Debug.LogError("steadyhand: " + calibration.Message, this);
                if (calibration.Message.Length > 0)
                    _lastError = calibration.Message;
                _tracker.Start();
                _autoCalibration = new AutoCalibration(autoCalibrateAfterSeconds, autoCalibrateRetrySeconds);
                _autoCalibration.Restart(Time.realtimeSinceStartup);
            }
            catch (Exception e)
            {
                // DllNotFoundException lands here too when the native plugin is missing.
                _lastError = e.Message;
                Debug.LogException(e, this);
                Shutdown();
            }
        }

        private void OnDisable()
        {
            Shutdown();
        }

        private void OnDestroy()
        {
            Shutdown();
        }

        private void Shutdown()
        {
            if (_tracker == null)
                return;
            DrainLog();
            _tracker.Dispose();  // stops and joins every native thread
            _tracker = null;
        }

        private void Update()
        {
            if (_tracker == null)
                return;
            // One try per retry interval, not per frame (a failed try formats an error string).
            double now = Time.realtimeSinceStartup;
            if (_autoCalibration != null && _autoCalibration.ShouldTry(now))
            {
                string error;
                if (_tracker.TryCalibrateFlatHand(autoCalibrateHand, true, out error))
                    _autoCalibration.Succeeded();
                else if (_autoCalibration.Failed(now))
                    Debug.LogWarning(string.Format(
                        "steadyhand: automatic flat-hand tare not possible yet ({0}); retrying every {1:F1} s " +
                        "without logging again", error, _autoCalibration.RetryIntervalS), this);
            }
            TrackerEvent e;
            while (_tracker != null && _tracker.TryPollEvent(out e))
            {
                _event = e;
                switch (e.Type)
                {
                    case TrackerEventType.FlexBegin: onFlexBegin.Invoke(e.Hand, e.Value); break;
                    case TrackerEventType.FlexEnd: onFlexEnd.Invoke(e.Hand, e.Value); break;
                    case TrackerEventType.SourceConnected: onSourceConnected.Invoke(e.Source); break;
                    case TrackerEventType.SourceDisconnected: onSourceDisconnected.Invoke(e.Source); break;
                    case TrackerEventType.SourceError: onSourceError.Invoke(e.Source); break;
                    case TrackerEventType.CalibrationDone: onCalibrationDone.Invoke(e.Hand); break;
                }
            }
            DrainLog();
        }

        private void DrainLog()
        {
            if (_tracker == null)
                return;
            LogMessage m;
            while (_tracker.TryDequeueLog(out m))
            {
                string text = "steadyhand: " + m.Text;
                if (m.Level >= LogLevel.Error) Debug.LogError(text, this);
                else if (m.Level == LogLevel.Warning) Debug.LogWarning(text, this);
                else Debug.Log(text, this);
            }
        }

        /// <summary>
        /// A tracker component of the open scenes (any one if there are several; null if none),
        /// for followers left without one. Unity 2023.1 made FindObjectOfType obsolete (it sorts
        /// by instance ID); FindAnyObjectByType (no sorting) replaces it there. Both are compiled
        /// by Unity only: the #if picks by the editor's version define.
        /// </summary>
        public static SteadyhandTracker FindInScene()
        {
#if UNITY_2023_1_OR_NEWER
            return FindAnyObjectByType<SteadyhandTracker>();
#else
            return FindObjectOfType<SteadyhandTracker>();
#endif
        }

        /// <summary>Flat-hand tare now (hand flat, palm down, pointing forward = +Z in Unity).</summary>
        public bool CalibrateFlatHand(Hand hand)
        {
            if (_tracker == null)
                return false;
            string error;
            bool ok = _tracker.TryCalibrateFlatHand(hand, true, out error);
            if (!ok)
                Debug.LogWarning("steadyhand: calibration failed: " + error, this);
            return ok;
        }
    }
}
