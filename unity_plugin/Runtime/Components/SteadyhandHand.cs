// steadyhand — drives up to 26 Transforms (a hand rig's bones) from one snapshot per frame.
// SPDX-License-Identifier: MIT
// UnityEngine code: compiled by Unity only (not in CI; see the package README).
using UnityEngine;

namespace Steadyhand
{
    /// <summary>
    /// One P/Invoke per frame for a whole hand: assign a Transform to each OpenXR joint you want
    /// driven (index = Segment value; leave the others empty). Bones are placed in the tracker
    /// Transform's space. A rig whose bones do not follow OpenXR's joint axes (-Z toward the
    /// fingertip in OpenXR, +Z in Unity after mirroring; +Y out of the back of the hand) needs
    /// a child object per bone carrying the rig's own rotation offset. Bones are set parents
    /// first (<see cref="HandHierarchy.ApplyOrder"/>: wrist, palm, metacarpals, ...), so a rig
    /// parented like the OpenXR joints keeps every bone on its pose.
    /// </summary>
    [AddComponentMenu("Steadyhand/Steadyhand Hand")]
    public sealed class SteadyhandHand : MonoBehaviour
    {
        [SerializeField] private SteadyhandTracker tracker;
        [SerializeField] private Hand hand = Hand.Right;
        [Tooltip("Indexed by Segment (0 palm, 1 wrist, 2 thumb metacarpal ... 25 little tip).")]
        [SerializeField] private Transform[] bones = new Transform[HandPose.SegmentCount];
        [SerializeField] private bool applyPositions = true;

        private HandPose _pose;
        private bool _valid;

        public Transform[] Bones
        {
            get { return bones; }
        }

        public Hand Hand
        {
            get { return hand; }
            set { hand = value; }
        }

        public bool IsValid
        {
            get { return _valid; }
        }

        /// <summary>Whether the index finger is flexed (the flex events' hysteresis state).</summary>
        public bool IsIndexFlexed
        {
            get { return _valid && _pose.IsIndexFlexed; }
        }

        public float IndexFlexionRad
        {
            get { return _pose.IndexFlexionRad; }
        }

        public SegmentPose GetSegment(Segment s)
        {
            return _pose.GetSegment(s);
        }

        private void OnEnable()
        {
            if (tracker == null)
                tracker = SteadyhandTracker.FindInScene();
            Application.onBeforeRender += Follow;
        }

        private void OnDisable()
        {
            Application.onBeforeRender -= Follow;
        }

        private void Update()
        {
            Follow();
        }

        private void Follow()
        {
            var t = tracker != null ? tracker.Tracker : null;
            _valid = t != null && t.TryGetHandPose(hand, out _pose);
            if (!_valid || bones == null)
                return;
            Transform space = tracker.transform;
            // Parents before children (the wrist before the palm): setting a bone's world pose
            // moves its children, so a child set first would be carried off its pose.
            var order = HandHierarchy.ApplyOrder;
            for (int k = 0; k < order.Count; ++k)
            {
                int i = (int)order[k];
                Transform b = i < bones.Length ? bones[i] : null;
                if (b == null)
                    continue;
                SegmentPose p = _pose.GetSegment((Segment)i);
                if ((p.Flags & PoseFlags.OrientationValid) == 0)
                    continue;
                if (applyPositions && (p.Flags & PoseFlags.PositionValid) != 0)
                    b.position = space.TransformPoint(new Vector3(p.PositionM.X, p.PositionM.Y, p.PositionM.Z));
                b.rotation = space.rotation *
                             new Quaternion(p.Orientation.X, p.Orientation.Y, p.Orientation.Z, p.Orientation.W);
            }
        }
    }
}
