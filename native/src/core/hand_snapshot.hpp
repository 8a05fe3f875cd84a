// What the writer side publishes per hand after each new input: the solved hand, and what a
// reader needs to judge its staleness on its own clock — per segment the inputs it depends
// on, per input its source and the time it was last new. Plain data (seqlock payload).
#pragma once

#include <cstdint>

#include "skeleton/hand_model.hpp"
#include "steadyhand/steadyhand.h"

namespace steadyhand {

struct HandSnapshot {
  static constexpr int kInputs = skeleton::kPositionInput + 1;  ///< 26 segments + the position
  /// Solved as if no input were stale and the position tracked: STALE is never set here, and
  /// POSITION_TRACKED wherever the position is valid; the reader adds / clears them.
  sh_hand_pose pose{};
  uint32_t stale_inputs[SH_SEGMENT_COUNT] = {};  ///< per segment (skeleton::JointPose)
  uint32_t inputs = 0;                           ///< bit i: input i is present
  int32_t source_index[kInputs] = {};            ///< the source whose clock judges input i
  int64_t last_ns[kInputs] = {};  ///< IMU: its sample's time; position: last tracked frame
};

}  // namespace steadyhand
