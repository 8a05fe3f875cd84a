// steadyhand — the one SafeHandle: owns an sh_tracker* and the GCHandle its log callback uses.
// SPDX-License-Identifier: MIT
// Plain C# (C# 7.2, no UnityEngine): compiled by Unity and by Mono's mcs in CI.
using System;
using System.Runtime.InteropServices;
using Microsoft.Win32.SafeHandles;

namespace Steadyhand.Interop
{
    internal sealed class TrackerHandle : SafeHandleZeroOrMinusOneIsInvalid
    {
        // The log queue handed to native code as log_user; freed only after sh_tracker_destroy
        // returned, when the library guarantees the callback is never called again.
        private GCHandle _logUser;

        internal TrackerHandle(IntPtr tracker, GCHandle logUser) : base(true)
        {
            SetHandle(tracker);
            _logUser = logUser;
        }

        /// <summary>sh_tracker_destroy: stops every source and joins every thread.</summary>
        protected override bool ReleaseHandle()
        {
            NativeMethods.sh_tracker_destroy(handle);
            if (_logUser.IsAllocated)
                _logUser.Free();
            return true;
        }
    }
}
