// steadyhand — play-mode/runtime tests inside Unity (NUnit, Unity Test Framework).
// SPDX-License-Identifier: MIT
// UnityEngine/NUnit code: compiled by Unity only (not in CI; see the package README). CI runs
// the same checks, and more, in tests/bindings/csharp.
using System.Threading;
using NUnit.Framework;
using UnityEngine;
using UnityEngine.TestTools;

namespace Steadyhand.Tests
{
    // Only where the package ships a binary (Linux x86_64, editor and player); elsewhere the
    // Test Runner lists the tests as skipped. Where the platform matches but the library was
    // never installed into Runtime/Plugins (a source checkout), SetUp ignores them, saying why.
    [UnityPlatform(RuntimePlatform.LinuxEditor, RuntimePlatform.LinuxPlayer)]
    public class TrackerRuntimeTests
    {
        private static readonly LibraryCheck s_library = new LibraryCheck();

        [SetUp]
        public void RequireNativeLibrary()
        {
            if (s_library.IsUnusable)
                Assert.Ignore(s_library.Message);
        }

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
