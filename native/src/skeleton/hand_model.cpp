#include "skeleton/hand_model.hpp"

#include <algorithm>
#include <cmath>

namespace steadyhand::skeleton {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

// Finger chains: joint ids from the metacarpal to the tip.
struct Chain {
  int joints[5];
  int count;
};
constexpr Chain kChains[5] = {
    {{SH_SEGMENT_THUMB_METACARPAL, SH_SEGMENT_THUMB_PROXIMAL, SH_SEGMENT_THUMB_DISTAL,
      SH_SEGMENT_THUMB_TIP, -1},
     4},
    {{SH_SEGMENT_INDEX_METACARPAL, SH_SEGMENT_INDEX_PROXIMAL, SH_SEGMENT_INDEX_INTERMEDIATE,
      SH_SEGMENT_INDEX_DISTAL, SH_SEGMENT_INDEX_TIP},
     5},
    {{SH_SEGMENT_MIDDLE_METACARPAL, SH_SEGMENT_MIDDLE_PROXIMAL, SH_SEGMENT_MIDDLE_INTERMEDIATE,
      SH_SEGMENT_MIDDLE_DISTAL, SH_SEGMENT_MIDDLE_TIP},
     5},
    {{SH_SEGMENT_RING_METACARPAL, SH_SEGMENT_RING_PROXIMAL, SH_SEGMENT_RING_INTERMEDIATE,
      SH_SEGMENT_RING_DISTAL, SH_SEGMENT_RING_TIP},
     5},
    {{SH_SEGMENT_LITTLE_METACARPAL, SH_SEGMENT_LITTLE_PROXIMAL, SH_SEGMENT_LITTLE_INTERMEDIATE,
      SH_SEGMENT_LITTLE_DISTAL, SH_SEGMENT_LITTLE_TIP},
     5},
};

double side(sh_hand hand) { return hand == SH_HAND_LEFT ? 1.0 : -1.0; }  // thumb side (x)

}  // namespace

HandGeometry default_geometry(sh_hand hand) {
  HandGeometry g;
  auto& l = g.bone_length_m;
  l.fill(0.0);
  // Adult hand (about the 50th percentile), metres; docs/skeleton.md.
  l[SH_SEGMENT_PALM] = 0.0;
  l[SH_SEGMENT_WRIST] = 0.0;
  l[SH_SEGMENT_THUMB_METACARPAL] = 0.046;
  l[SH_SEGMENT_THUMB_PROXIMAL] = 0.032;
  l[SH_SEGMENT_THUMB_DISTAL] = 0.027;
  l[SH_SEGMENT_INDEX_METACARPAL] = 0.068;
  l[SH_SEGMENT_INDEX_PROXIMAL] = 0.040;
  l[SH_SEGMENT_INDEX_INTERMEDIATE] = 0.024;
  l[SH_SEGMENT_INDEX_DISTAL] = 0.020;
  l[SH_SEGMENT_MIDDLE_METACARPAL] = 0.065;
  l[SH_SEGMENT_MIDDLE_PROXIMAL] = 0.044;
  l[SH_SEGMENT_MIDDLE_INTERMEDIATE] = 0.028;
  l[SH_SEGMENT_MIDDLE_DISTAL] = 0.021;
  l[SH_SEGMENT_RING_METACARPAL] = 0.058;
  l[SH_SEGMENT_RING_PROXIMAL] = 0.041;
  l[SH_SEGMENT_RING_INTERMEDIATE] = 0.027;
  l[SH_SEGMENT_RING_DISTAL] = 0.021;
  l[SH_SEGMENT_LITTLE_METACARPAL] = 0.053;
  l[SH_SEGMENT_LITTLE_PROXIMAL] = 0.032;
  l[SH_SEGMENT_LITTLE_INTERMEDIATE] = 0.019;
  l[SH_SEGMENT_LITTLE_DISTAL] = 0.019;
  g.anchor_m = Vector3d(hand == SH_HAND_LEFT ? -0.15 : 0.15, 1.0, -0.3);
  return g;
}

Quaterniond rest_relative_to_palm(sh_hand hand, int segment) {
  if (segment >= SH_SEGMENT_THUMB_METACARPAL && segment <= SH_SEGMENT_THUMB_TIP) {
    // The thumb points 45 degrees outward and rolls 60 degrees toward the palm.
    double s = side(hand) > 0 ? -1.0 : 1.0;
    return Quaterniond(Eigen::AngleAxisd(s * M_PI / 4.0, Vector3d::UnitY()) *
                       Eigen::AngleAxisd(s * -M_PI / 3.0, Vector3d::UnitZ()));
  }
  return Quaterniond::Identity();
}

Vector3d joint_offset_in_wrist(sh_hand hand, int segment) {
  double s = side(hand);
  switch (segment) {
    case SH_SEGMENT_PALM: return Vector3d(s * 0.008, 0.0, -0.04);
    case SH_SEGMENT_THUMB_METACARPAL: return Vector3d(s * 0.025, -0.012, -0.015);
    case SH_SEGMENT_INDEX_METACARPAL: return Vector3d(s * 0.022, 0.0, -0.005);
    case SH_SEGMENT_MIDDLE_METACARPAL: return Vector3d(s * 0.005, 0.0, -0.005);
    case SH_SEGMENT_RING_METACARPAL: return Vector3d(-s * 0.011, 0.0, -0.005);
    case SH_SEGMENT_LITTLE_METACARPAL: return Vector3d(-s * 0.025, 0.0, -0.008);
    default: return Vector3d::Zero();
  }
}

double flexion_angle(const Quaterniond& parent, const Quaterniond& child) {
  Quaterniond rel = parent.conjugate() * child;
  // Twist about x: keep the x part of the vector. Flexion is about -x.
  double angle = 2.0 * std::atan2(rel.x(), rel.w());
  if (angle > M_PI) angle -= 2.0 * M_PI;
  if (angle < -M_PI) angle += 2.0 * M_PI;
  return -angle;
}

Quaterniond flexion_rotation(double angle_rad) {
  return Quaterniond(Eigen::AngleAxisd(-angle_rad, Vector3d::UnitX()));
}

void solve_hand(const HandInput& in, HandOutput& out) {
  const auto& seg = in.segments;
  bool any_imu = false;
  for (const auto& s : seg) any_imu = any_imu || s.valid;
  out = HandOutput{};
  if (!any_imu && !in.position.valid) return;
  out.active = true;

  // Palm orientation.
  const SegmentInput& palm_in = seg[SH_SEGMENT_PALM];
  Quaterniond palm = palm_in.valid ? palm_in.orientation : Quaterniond::Identity();
  uint32_t palm_flags =
      SH_POSE_ORIENTATION_VALID |
      (palm_in.valid ? uint32_t{SH_POSE_ORIENTATION_TRACKED} : uint32_t{SH_POSE_INFERRED}) |
      (palm_in.stale ? uint32_t{SH_POSE_STALE} : 0u);
  if (!any_imu) palm_flags = 0;  // position only: no orientation at all

  // Wrist position.
  const PositionInput& pos = in.position;
  Vector3d wrist = pos.valid ? pos.wrist_m : in.geometry.anchor_m;
  uint32_t pos_flags = SH_POSE_POSITION_VALID |
                       (pos.valid && pos.tracked ? uint32_t{SH_POSE_POSITION_TRACKED} : 0u) |
                       (pos.valid && pos.stale ? uint32_t{SH_POSE_STALE} : 0u);

  int64_t t_common = std::max(palm_in.timestamp_ns, pos.timestamp_ns);
  uint64_t seq_common = palm_in.sequence + pos.sequence;
  // Which inputs' staleness reaches each joint: the palm's and the position's reach all.
  const uint32_t pos_inputs = pos.valid ? 1u << kPositionInput : 0u;
  const uint32_t palm_inputs = palm_in.valid ? 1u << SH_SEGMENT_PALM : 0u;

  auto set = [&](int j, const Vector3d& p, const Quaterniond& q, uint32_t oflags, int64_t t,
                 uint64_t sq, uint32_t inputs) {
    JointPose& jp = out.joints[j];
    jp.position_m = p;
    jp.orientation = q.normalized();
    jp.flags = oflags | pos_flags;
    jp.stale_inputs = inputs | pos_inputs;
    jp.timestamp_ns = t;
    jp.sequence = sq;
  };

  set(SH_SEGMENT_WRIST, wrist, palm, palm_flags, t_common, seq_common, palm_inputs);
  set(SH_SEGMENT_PALM, wrist + palm * joint_offset_in_wrist(in.hand, SH_SEGMENT_PALM), palm,
      palm_flags, t_common, seq_common, palm_inputs);

  constexpr uint32_t kTracked = SH_POSE_ORIENTATION_VALID | SH_POSE_ORIENTATION_TRACKED;
  constexpr uint32_t kInferred = SH_POSE_ORIENTATION_VALID | SH_POSE_INFERRED;
  for (const Chain& c : kChains) {
    int mc = c.joints[0];
    Vector3d p = wrist + palm * joint_offset_in_wrist(in.hand, mc);
    Quaterniond parent = palm * rest_relative_to_palm(in.hand, mc);
    Quaterniond grandparent = palm;
    uint32_t parent_stale = palm_flags & SH_POSE_STALE;
    uint32_t parent_inputs = palm_inputs;
    int64_t t = t_common;
    uint64_t sq = seq_common;
    for (int k = 0; k < c.count; ++k) {
      int j = c.joints[k];
      const SegmentInput& si = seg[j];
      bool is_tip = k == c.count - 1;
      bool is_distal = !is_tip && k == c.count - 2 && c.count == 5;
      Quaterniond q;
      uint32_t f;
      if (si.valid && !is_tip) {
        q = si.orientation;  // measured
        f = kTracked;
        t = std::max(t, si.timestamp_ns);
        sq += si.sequence;
        if (si.stale) parent_stale = SH_POSE_STALE;
        parent_inputs |= 1u << j;
      } else if (k == 0 && mc != SH_SEGMENT_THUMB_METACARPAL) {
        q = parent;  // the four finger metacarpals are rigid with the back of the hand
        f = palm_flags & kTracked;
      } else if (is_distal && seg[c.joints[k - 1]].valid) {
        // Paper Eq. 1: the distal phalanx flexes 2/3 as far as the intermediate one.
        double theta_middle = flexion_angle(grandparent, parent);
        q = parent * flexion_rotation(kDistalCoupling * theta_middle);
        f = kInferred;
      } else {
        q = parent;  // rest pose relative to the parent (straight); tips end the distal bone
        f = kInferred;
      }
      if (!any_imu) f = 0;
      set(j, p, q, f | parent_stale, t, sq, parent_inputs);
      p = p + q * Vector3d(0, 0, -in.geometry.bone_length_m[j]);
      grandparent = parent;
      parent = q;
    }
  }

  // Index flexion (MCP + PIP) from the measured segments.
  const SegmentInput& prox = seg[SH_SEGMENT_INDEX_PROXIMAL];
  const SegmentInput& inter = seg[SH_SEGMENT_INDEX_INTERMEDIATE];
  double flex = 0;
  if (prox.valid) flex += flexion_angle(palm, prox.orientation);
  if (prox.valid && inter.valid) flex += flexion_angle(prox.orientation, inter.orientation);
  out.index_flexion_rad = flex;
  int64_t newest = 0;
  for (const auto& j : out.joints) newest = std::max(newest, j.timestamp_ns);
  out.timestamp_ns = newest;
}

}  // namespace steadyhand::skeleton
