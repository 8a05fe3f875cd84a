// steadyhand — is the native library there, the right one, and has that been said already.
// SPDX-License-Identifier: MIT
// Plain C# (C# 7.2, no UnityEngine): compiled by Unity and by Mono's mcs in CI.
using System;

namespace Steadyhand
{
    public enum LibraryState
    {
        /// <summary>Loaded and accepts this binding.</summary>
        Compatible = 0,
        /// <summary>Loaded, but of another major version or an older minor one.</summary>
        Incompatible = 1,
        /// <summary>Not found (DllNotFoundException): not installed into Runtime/Plugins.</summary>
        Missing = 2,
        /// <summary>Found, but a function this binding calls is not in it
        /// (EntryPointNotFoundException): a library from an older build.</summary>
        Stale = 3,
    }

    /// <summary>The probe: Library.IsCompatible or a stand-in (tests).</summary>
    public delegate bool CompatibilityProbe(out string message);

    /// <summary>
    /// Probes the native library once and keeps the answer: a library Unity has loaded stays
    /// loaded until the editor restarts, so asking again on every inspector repaint would only
    /// repeat (and, for a missing or stale library, throw) the same thing.
    /// <see cref="TakeReport"/> is true once per problem found, for one console line; the help
    /// box may show <see cref="Message"/> every time.
    /// </summary>
    public sealed class LibraryCheck
    {
        private readonly CompatibilityProbe _probe;
        private bool _probed;
        private bool _reported;
        private LibraryState _state;
        private string _message = "";
        private int _probes;

        public LibraryCheck() : this(Library.IsCompatible)
        {
        }

        public LibraryCheck(CompatibilityProbe probe)
        {
            if (probe == null)
                throw new ArgumentNullException("probe");
            _probe = probe;
        }

        /// <summary>The state (probes on first use).</summary>
        public LibraryState State
        {
            get
            {
                Probe();
                return _state;
            }
        }

        /// <summary>What to show: the versions, or what is wrong and what to do.</summary>
        public string Message
        {
            get
            {
                Probe();
                return _message;
            }
        }

        public bool IsCompatible
        {
            get { return State == LibraryState.Compatible; }
        }

        /// <summary>True when the library cannot be called at all (missing or stale).</summary>
        public bool IsUnusable
        {
            get { return State == LibraryState.Missing || State == LibraryState.Stale; }
        }

        /// <summary>How many times the probe ran (for tests).</summary>
        public int ProbeCount
        {
            get { return _probes; }
        }

        /// <summary>True once when the state is not Compatible: log it then, not again.</summary>
        public bool TakeReport()
        {
            if (State == LibraryState.Compatible || _reported)
                return false;
            _reported = true;
            return true;
        }

        /// <summary>Forget the answer (e.g. a "check again" button after installing the
        /// library); a problem found again is reported again.</summary>
        public void Recheck()
        {
            _probed = false;
            _reported = false;
        }

        private void Probe()
        {
            if (_probed)
                return;
            _probed = true;
            ++_probes;
            try
            {
                string message;
                bool ok = _probe(out message);
                _state = ok ? LibraryState.Compatible : LibraryState.Incompatible;
                _message = message ?? "";
            }
            catch (DllNotFoundException e)
            {
                _state = LibraryState.Missing;
                _message = "libsteadyhand is missing from Runtime/Plugins: run the CMake install step " +
                           "(component \"unity\") or use the release tarball. (" + e.Message + ")";
            }
            catch (EntryPointNotFoundException e)
            {
                _state = LibraryState.Stale;
                _message = "libsteadyhand in Runtime/Plugins is older than this package (a function " +
                           "is missing: " + e.Message + "): install the matching build (CMake component " +
                           "\"unity\") and restart the editor, which never unloads a loaded library.";
            }
        }
    }
}
