// steadyhand — play-mode/runtime tests inside Unity (NUnit, Unity Test Framework).
// SPDX-License-Identifier: MIT
// Uses only [Test] and Assert members common to NUnit 2.6 and 3, and no UnityEngine API, so
// the same checks also run outside Unity (CI runs the fuller tests/bindings/csharp suite).
using System.Threading;
using NUnit.Framework;

namespace Steadyhand.Tests
{
    public class TrackerRuntimeTests
    {
        [Test]
        public void NativeLibraryIsCompatible()
        {
            string message;
            Assert.IsTrue(Library.IsCompatible(out message), message);
        }

        [Test]
        public void DefaultOptionsRunInTheLibrarysDefaultMode()
        {
            Assert.AreEqual(CorrectionMode.Default, new TrackerOptions().CorrectionMode);
            using (var t = new Tracker())
                Assert.AreEqual(Tracker.DefaultFilterParams().Mode, t.GetFilterParams().Mode);
        }

        [Test]
        public void SimulatedGloveGivesEverySegmentInUnityConvention()
        {
            using (var t = new Tracker(new TrackerOptions { Convention = Convention.Unity }))
            {
                uint src = t.AddSource("sim:?motion=static&realtime=0&duration_s=3&heading_deg=90");
                t.Start();
                SourceStatus s;
                for (int i = 0; i < 2000 && !(t.TryGetSourceStatus(src, out s) && s.State == SourceState.Finished); ++i)
                    Thread.Sleep(5);
                HandPose hand;
                Assert.IsTrue(t.TryGetHandPose(Hand.Right, out hand));
                for (int i = 0; i < HandPose.SegmentCount; ++i)
                    Assert.IsTrue(hand.GetSegment((Segment)i).IsOrientationValid, ((Segment)i).ToString());
                // Pointing west: in Unity a -90 degree turn about +Y, (0, -sin 45, 0, cos 45).
                SegmentPose truth;
                Assert.IsTrue(t.TryGetSegmentTruth(Hand.Right, Segment.Palm, out truth));
                Assert.AreEqual(-0.70711f, truth.Orientation.Y * System.Math.Sign(truth.Orientation.W), 1e-3f);
            }
        }

        [Test]
        public void BadUriThrowsWithTheNativeMessage()
        {
            using (var t = new Tracker())
            {
                var e = Assert.Throws<SteadyhandException>(() => t.AddSource("sim:?rate_hz=0"));
                Assert.AreEqual(Result.ErrorUri, e.Result);
                StringAssert.Contains("rate_hz", e.NativeMessage);
            }
        }
    }
}
