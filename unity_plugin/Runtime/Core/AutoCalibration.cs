// steadyhand — when the tracker component tries its automatic flat-hand tare, and when it says so.
// SPDX-License-Identifier: MIT
// Plain C# (C# 7.2, no UnityEngine): compiled by Unity and by Mono's mcs in CI.
using System;

namespace Steadyhand
{
    /// <summary>
    /// The automatic flat-hand tare's schedule: the first try <see cref="DelayS"/> after the
    /// tracker starts, then one try every <see cref="RetryIntervalS"/> until one succeeds (a tare
    /// fails while the palm has no valid orientation yet, e.g. before a glove connects); the
    /// first failure is reported, the following ones are not. Times are any monotonic clock in
    /// seconds (the component passes Time.realtimeSinceStartup).
    /// </summary>
    public sealed class AutoCalibration
    {
        /// <summary>The retry interval when none is given, s.</summary>
        public const double DefaultRetryIntervalS = 0.5;

        private readonly double _delayS;
        private readonly double _retryIntervalS;
        private double _nextS;
        private bool _done;
        private bool _reported;
        private int _attempts;

        /// <param name="delayS">Seconds from the start to the first try; negative: never.</param>
        /// <param name="retryIntervalS">Seconds between tries after a failure (at least 0.05).</param>
        public AutoCalibration(double delayS, double retryIntervalS)
        {
            if (double.IsNaN(delayS) || double.IsNaN(retryIntervalS))
                throw new ArgumentException("NaN time");
            _delayS = delayS;
            _retryIntervalS = Math.Max(0.05, retryIntervalS);
            _done = true;  // until Restart
        }

        public double DelayS
        {
            get { return _delayS; }
        }

        public double RetryIntervalS
        {
            get { return _retryIntervalS; }
        }

        /// <summary>False when the delay is negative: no automatic tare.</summary>
        public bool Enabled
        {
            get { return _delayS >= 0; }
        }

        /// <summary>True once a try succeeded (or when disabled): no more tries.</summary>
        public bool IsDone
        {
            get { return _done; }
        }

        /// <summary>Tries made since the last <see cref="Restart"/>.</summary>
        public int Attempts
        {
            get { return _attempts; }
        }

        /// <summary>The tracker (re)started at <paramref name="nowS"/>: schedule the first try.</summary>
        public void Restart(double nowS)
        {
            _done = !Enabled;
            _reported = false;
            _attempts = 0;
            _nextS = nowS + Math.Max(0, _delayS);
        }

        /// <summary>Whether to try the tare now (the caller then reports the outcome).</summary>
        public bool ShouldTry(double nowS)
        {
            return !_done && nowS >= _nextS;
        }

        /// <summary>The try succeeded: no more tries until the next <see cref="Restart"/>.</summary>
        public void Succeeded()
        {
            ++_attempts;
            _done = true;
        }

        /// <summary>
        /// The try failed at <paramref name="nowS"/>: the next one is an interval later. Returns
        /// true for the first failure only (log it; the later ones would repeat it every interval).
        /// </summary>
        public bool Failed(double nowS)
        {
            ++_attempts;
            _nextS = nowS + _retryIntervalS;
            if (_reported)
                return false;
            _reported = true;
            return true;
        }
    }
}
