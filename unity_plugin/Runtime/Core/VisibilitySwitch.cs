// steadyhand — when a follower touches its renderers to hide or show them.
// SPDX-License-Identifier: MIT
// Plain C# (C# 7.2, no UnityEngine): compiled by Unity and by Mono's mcs in CI.

namespace Steadyhand
{
    /// <summary>
    /// Says when shown/hidden has to be applied: the first time, whenever it changes, and after
    /// <see cref="Invalidate"/> (the renderers were collected again). Between those, a caller
    /// asked every frame does nothing — no renderer lookup, no loop.
    /// </summary>
    public sealed class VisibilitySwitch
    {
        private bool _known;
        private bool _visible;

        /// <summary>The last state applied (meaningless before the first).</summary>
        public bool Visible
        {
            get { return _visible; }
        }

        /// <summary>True when <paramref name="visible"/> must be applied now; then remembered.</summary>
        public bool ShouldApply(bool visible)
        {
            if (_known && _visible == visible)
                return false;
            _known = true;
            _visible = visible;
            return true;
        }

        /// <summary>Forget the applied state: the next <see cref="ShouldApply"/> is true.</summary>
        public void Invalidate()
        {
            _known = false;
        }
    }
}
