// steadyhand — editor tests (NUnit, Unity Test Framework; Editor only).
// SPDX-License-Identifier: MIT
using NUnit.Framework;
using UnityEditor.PackageManager;

namespace Steadyhand.Tests.Editor
{
    public class EditorLifecycleTests
    {
        [Test]
        public void DisposeAllStopsTrackersCreatedFromScripts()
        {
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
        public void PackageVersionEqualsBindingVersion()
        {
            var info = PackageInfo.FindForAssembly(typeof(Tracker).Assembly);
            Assert.IsNotNull(info, "the runtime assembly belongs to the package");
            Assert.AreEqual(info.version, Library.BindingVersion);
        }
    }
}
