// steadyhand — the OpenXR hand-joint hierarchy as data, and the order in which a rig's bones
// are set so that no bone moves a bone already placed.
// SPDX-License-Identifier: MIT
// Plain C# (C# 7.2, no UnityEngine): compiled by Unity and by Mono's mcs in CI.
using System;
using System.Collections.Generic;

namespace Steadyhand
{
    /// <summary>
    /// The parent of each of the 26 OpenXR hand joints (XR_EXT_hand_tracking's usual hierarchy:
    /// the wrist is the root; the palm and the five metacarpals are children of the wrist; each
    /// phalanx is the child of the one before it, the tip the child of the distal; the thumb has
    /// no intermediate). The C API does not expose this; it is mirrored here as data only (no
    /// pose math) and checked against the library's joint names in CI.
    /// </summary>
    public static class HandHierarchy
    {
        private static readonly Segment[] s_parent = BuildParents();
        private static readonly Segment[] s_applyOrder = BuildApplyOrder();

        /// <summary>The parent joint, or <see cref="Segment.None"/> for the wrist (the root).</summary>
        public static Segment Parent(Segment segment)
        {
            int i = (int)segment;
            if (i < 0 || i >= HandPose.SegmentCount)
                throw new ArgumentOutOfRangeException("segment", "no such segment: " + i);
            return s_parent[i];
        }

        /// <summary>
        /// All 26 joints, every parent before its children (wrist, palm, metacarpals, proximals,
        /// ...). Setting world poses in this order leaves every joint where it was put, also in
        /// a rig whose bones are parented like the OpenXR joints: a bone set before its parent
        /// would be carried off its pose when the parent moves. Read-only, allocation-free to
        /// index.
        /// </summary>
        public static IReadOnlyList<Segment> ApplyOrder
        {
            get { return s_applyOrder; }
        }

        /// <summary>
        /// The joints to set, in <see cref="ApplyOrder"/>: those whose <paramref name="assigned"/>
        /// entry (indexed by Segment) is true. Writes them into <paramref name="order"/> (26
        /// entries are always enough) and returns how many; allocates nothing.
        /// </summary>
        public static int FillApplyOrder(IList<bool> assigned, Segment[] order)
        {
            if (assigned == null)
                throw new ArgumentNullException("assigned");
            if (order == null)
                throw new ArgumentNullException("order");
            int n = 0;
            for (int k = 0; k < s_applyOrder.Length; ++k)
            {
                int i = (int)s_applyOrder[k];
                if (i < assigned.Count && assigned[i])
                {
                    if (n == order.Length)
                        throw new ArgumentException("order is too short", "order");
                    order[n++] = s_applyOrder[k];
                }
            }
            return n;
        }

        private static Segment[] BuildParents()
        {
            var p = new Segment[HandPose.SegmentCount];
            p[(int)Segment.Wrist] = Segment.None;
            p[(int)Segment.Palm] = Segment.Wrist;
            // Each finger: metacarpal (child of the wrist), then its phalanges in enum order.
            Segment[] firsts =
            {
                Segment.ThumbMetacarpal, Segment.IndexMetacarpal, Segment.MiddleMetacarpal,
                Segment.RingMetacarpal, Segment.LittleMetacarpal,
            };
            Segment[] ends =
            {
                Segment.ThumbTip, Segment.IndexTip, Segment.MiddleTip, Segment.RingTip,
                Segment.LittleTip,
            };
            for (int f = 0; f < firsts.Length; ++f)
            {
                p[(int)firsts[f]] = Segment.Wrist;
                for (int j = (int)firsts[f] + 1; j <= (int)ends[f]; ++j)
                    p[j] = (Segment)(j - 1);
            }
            return p;
        }

        private static Segment[] BuildApplyOrder()
        {
            // Breadth-first by depth below the wrist; ties in enum order.
            var depth = new int[HandPose.SegmentCount];
            var order = new List<Segment>(HandPose.SegmentCount);
            int maxDepth = 0;
            for (int i = 0; i < depth.Length; ++i)
            {
                for (Segment s = s_parent[i]; s != Segment.None; s = s_parent[(int)s])
                    ++depth[i];
                maxDepth = Math.Max(maxDepth, depth[i]);
            }
            for (int d = 0; d <= maxDepth; ++d)
                for (int i = 0; i < depth.Length; ++i)
                    if (depth[i] == d)
                        order.Add((Segment)i);
            return order.ToArray();
        }
    }
}
