// steadyhand — drives a Transform from one segment's pose, every frame, just before rendering.
// SPDX-License-Identifier: MIT
// UnityEngine code: compiled by Unity only (not in CI; see the package README).
using UnityEngine;

namespace Steadyhand
{
    /// <summary>
    /// Puts this Transform where a hand segment is. Poses come from the core already in Unity's
    /// convention (metres, left-handed, Y up); they are relative to the tracker's Transform, so
    /// moving the tracker object moves the whole tracking space.
    /// </summary>
    [AddComponentMenu("Steadyhand/Steadyhand Segment Follower")]
    public sealed class SteadyhandSegmentFollower : MonoBehaviour
    {
        [SerializeField] private SteadyhandTracker tracker;
        [SerializeField] private Hand hand = Hand.Right;
        [SerializeField] private Segment segment = Segment.Palm;
        [SerializeField] private bool applyPosition = true;
        [SerializeField] private bool applyRotation = true;
        [Tooltip("Hide the renderers below this object while the pose is not valid.")]
        [SerializeField] private bool hideWhenInvalid = false;

        private SegmentPose _pose;
        private bool _valid;
        // Collected once (and again after RefreshRenderers / a change of children), not per frame.
        private Renderer[] _renderers;
        private readonly VisibilitySwitch _visibility = new VisibilitySwitch();

        public SteadyhandTracker Tracker
        {
            get { return tracker; }
            set { tracker = value; }
        }

        public Hand Hand
        {
            get { return hand; }
            set { hand = value; }
        }

        public Segment Segment
        {
            get { return segment; }
            set { segment = value; }
        }

        /// <summary>The last pose read (tracker convention = Unity) and whether it was valid.</summary>
        public SegmentPose LastPose
        {
            get { return _pose; }
        }

        public bool IsValid
        {
            get { return _valid; }
        }

        private void OnEnable()
        {
            if (tracker == null)
                tracker = SteadyhandTracker.FindInScene();
            RefreshRenderers();
            Application.onBeforeRender += Follow;
        }

        /// <summary>
        /// Call after adding or removing renderers below this object other than by changing its
        /// direct children (which Unity reports): the renderers are collected again when next
        /// hidden or shown.
        /// </summary>
        public void RefreshRenderers()
        {
            _renderers = null;
            _visibility.Invalidate();
        }

        private void OnTransformChildrenChanged()
        {
            RefreshRenderers();
        }

        private void OnDisable()
        {
            Application.onBeforeRender -= Follow;
        }

        // Update too, so scripts that read this Transform in LateUpdate see this frame's pose;
        // onBeforeRender then applies the newest sample right before the frame is drawn.
        private void Update()
        {
            Follow();
        }

        private void Follow()
        {
            var t = tracker != null ? tracker.Tracker : null;
            _valid = t != null && t.TryGetSegmentPose(hand, segment, out _pose);
            if (hideWhenInvalid)
                SetRenderersVisible(_valid);
            if (!_valid)
                return;
            Transform space = tracker.transform;
            if (applyPosition && (_pose.Flags & PoseFlags.PositionValid) != 0)
                transform.position = space.TransformPoint(
                    new Vector3(_pose.PositionM.X, _pose.PositionM.Y, _pose.PositionM.Z));
            if (applyRotation)
                transform.rotation = space.rotation * new Quaternion(
                    _pose.Orientation.X, _pose.Orientation.Y, _pose.Orientation.Z, _pose.Orientation.W);
        }

        // Touches the renderers only when the visibility changes (Follow runs twice a frame).
        private void SetRenderersVisible(bool visible)
        {
            if (!_visibility.ShouldApply(visible))
                return;
            if (_renderers == null)
                _renderers = GetComponentsInChildren<Renderer>(true);  // inactive ones too
            for (int i = 0; i < _renderers.Length; ++i)
            {
                Renderer r = _renderers[i];
                if (r != null && r.enabled != visible)
                    r.enabled = visible;
            }
        }
    }
}
