// The hand skeleton: the 26 OpenXR joints of one hand solved from the measured segments.
// Pure functions of their inputs, in the right-handed Y-up frame; the tracker converts to
// the output convention. Rules (DESIGN.md §3, paper Eq. 1):
//   - measured segments take their channel's orientation (mounting already applied), any
//     phalanx and the thumb metacarpal wherever a channel is bound;
//   - palm, wrist and the four finger metacarpals follow the palm (back-of-hand IMU);
//   - a distal phalanx without its own channel bends 2/3 of the intermediate's flexion
//     relative to the proximal (swing-twist about the segment's x axis) when its finger has
//     an intermediate sensor;
//   - other segments keep the rest pose relative to their parent and are flagged inferred;
//   - positions: wrist from the position channel (or the anchor), then forward kinematics
//     along the bone lengths.
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Geometry>

#include "steadyhand/steadyhand.h"

namespace steadyhand::skeleton {

constexpr int kSegments = SH_SEGMENT_COUNT;
/// The bit of the position input in JointPose::stale_inputs (bits 0..25: the segments).
constexpr int kPositionInput = kSegments;
static_assert(kPositionInput < 32, "the inputs of a joint fit a 32-bit mask");

struct SegmentInput {
  bool valid = false;  ///< a bound channel with a valid orientation
  bool stale = false;
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< segment -> Y-up
  int64_t timestamp_ns = 0;
  uint64_t sequence = 0;
};

struct PositionInput {
  bool valid = false;    ///< a position channel is bound and has ever tracked
  bool tracked = false;  ///< seen within the lost timeout
  bool stale = false;    ///< not seen within the stale timeout (value held)
  Eigen::Vector3d wrist_m = Eigen::Vector3d::Zero();  ///< Y-up, offset already applied
  int64_t timestamp_ns = 0;
  uint64_t sequence = 0;
};

struct HandGeometry {
  std::array<double, kSegments> bone_length_m{};  ///< bone starting at each joint
  Eigen::Vector3d anchor_m = Eigen::Vector3d::Zero();
};

struct HandInput {
  sh_hand hand = SH_HAND_RIGHT;
  std::array<SegmentInput, kSegments> segments;
  PositionInput position;
  HandGeometry geometry;
};

struct JointPose {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  uint32_t flags = 0;
  /// The inputs whose staleness makes this joint STALE: bit s for segment s's measurement,
  /// bit kPositionInput for the position (set whether or not they are stale now, so that a
  /// reader can judge staleness later on its own clock).
  uint32_t stale_inputs = 0;
  int64_t timestamp_ns = 0;
  uint64_t sequence = 0;
};

struct HandOutput {
  std::array<JointPose, kSegments> joints;
  double index_flexion_rad = 0;  ///< MCP + PIP flexion (0 when not measured)
  int64_t timestamp_ns = 0;
  bool active = false;
};

/// Adult defaults (docs/skeleton.md).
HandGeometry default_geometry(sh_hand hand);
/// Rest orientation of a joint relative to the palm (identity except the thumb).
Eigen::Quaterniond rest_relative_to_palm(sh_hand hand, int segment);
/// Where each finger's metacarpal joint (and the palm joint) sits in the wrist frame.
Eigen::Vector3d joint_offset_in_wrist(sh_hand hand, int segment);

/// The solve. Never allocates. Sets flags 0 everywhere when nothing is valid.
void solve_hand(const HandInput& in, HandOutput& out);

/// Flexion angle of `child` relative to `parent` about the segment x axis: the twist part of
/// parent^-1 * child (swing-twist decomposition), positive when the finger curls.
double flexion_angle(const Eigen::Quaterniond& parent, const Eigen::Quaterniond& child);
/// A rotation of `angle_rad` flexion (about -x of the segment).
Eigen::Quaterniond flexion_rotation(double angle_rad);

/// The paper's Eq. 1 coupling.
constexpr double kDistalCoupling = 2.0 / 3.0;

}  // namespace steadyhand::skeleton
