// Hand poses for the VMC tests, solved by the skeleton from chosen segment orientations: the
// flat T-pose, and the T-pose with the index MCP curled (the golden sender and the tests).
#pragma once

#include <cmath>

#include "filter/conventions.hpp"
#include "output/vmc_mapping.hpp"
#include "skeleton/hand_model.hpp"

namespace steadyhand::output::testing {

/// A hand in the T-pose (right-handed Y-up), its index proximal flexed by `mcp_rad`, solved
/// by the skeleton with the palm and index proximal measured.
inline sh_hand_pose tpose_hand(sh_hand hand, double mcp_rad = 0) {
  skeleton::HandInput in;
  in.hand = hand;
  in.geometry = skeleton::default_geometry(hand);
  const Eigen::Quaterniond palm = vmc_rest_orientation(hand, SH_SEGMENT_PALM);
  in.segments[SH_SEGMENT_PALM].valid = true;
  in.segments[SH_SEGMENT_PALM].orientation = palm;
  in.segments[SH_SEGMENT_INDEX_PROXIMAL].valid = true;
  in.segments[SH_SEGMENT_INDEX_PROXIMAL].orientation = palm * skeleton::flexion_rotation(mcp_rad);
  in.position.valid = true;
  in.position.tracked = true;
  in.position.wrist_m = Eigen::Vector3d(hand == SH_HAND_LEFT ? -0.4 : 0.4, 1.3, -0.2);
  skeleton::HandOutput out;
  skeleton::solve_hand(in, out);
  sh_hand_pose p{};
  for (int s = 0; s < SH_SEGMENT_COUNT; ++s) {
    p.segments[s].position_m = to_sh(out.joints[s].position_m);
    p.segments[s].orientation = to_sh(out.joints[s].orientation);
    p.segments[s].flags = out.joints[s].flags;
  }
  p.flags = SH_HAND_ACTIVE;
  return p;
}

}  // namespace steadyhand::output::testing
