// steadyhand — editor tests (NUnit, Unity Test Framework; Editor only).
// SPDX-License-Identifier: MIT
// UnityEditor/NUnit code: compiled by Unity only (not in CI; see the package README).
using NUnit.Framework;
using UnityEditor.PackageManager;
using UnityEngine;
using UnityEngine.TestTools;

namespace Steadyhand.Tests.Editor
{
    public class EditorLifecycleTests
    {
        private static readonly LibraryCheck s_library = new LibraryCheck();

        // Needs the native library: only in the Linux editor (the one binary the package ships),
        // and ignored, saying why, when it was never installed into Runtime/Plugins.
        [Test]
        [UnityPlatform(RuntimePlatform.LinuxEditor)]
        public void DisposeAllStopsTrackersCreatedFromScripts()
        {
            if (s_library.IsUnusable)
                Assert.Ignore(s_library.Message);
            var t = new Tracker();
            t.AddSource("sim:");
            t.Start();
            Assert.IsTrue(t.IsRunning);
            // What the editor hook runs on play-mode exit and before a domain reload.
            Assert.GreaterOrEqual(Tracker.DisposeAll(), 1);
            Assert.IsTrue(t.IsDisposed);
            Assert.AreEqual(0, Tracker.LiveCount);
        }

        [Test]
        public void PlayModeExitLeavesComponentTrackersToTheirComponents()
        {
            Assert.IsFalse(EditorLifecyclePolicy.DisposesOn(PlayModeTransition.ExitingPlayMode));
            Assert.IsTrue(EditorLifecyclePolicy.DisposesOn(PlayModeTransition.EnteredEditMode));
        }

        [Test]
        public void PackageVersionEqualsBindingVersion()
        {
            var info = PackageInfo.FindForAssembly(typeof(Tracker).Assembly);
            Assert.IsNotNull(info, "the runtime assembly belongs to the package");
            Assert.AreEqual(info.version, Library.BindingVersion);
        }
    }
}
