// What the writer side publishes per hand after each new input: the solved hand, and what a
// reader needs to judge its staleness on its own clock — per segment the inputs it depends
// on, per input its source and the time it was last new, and the time-outs. Plain data
// (seqlock payload), laid out so that a segment read copies a few whole words.
#pragma once

#include <cstdint>

#include "skeleton/hand_model.hpp"
#include "steadyhand/steadyhand.h"

namespace steadyhand {

struct HandSnapshot {
  static constexpr int kInputs = skeleton::kPositionInput + 1;  ///< 26 segments + the position

  struct Segment {
    /// Solved as if no input were stale and the position tracked: STALE is never set here,
    /// and POSITION_TRACKED wherever the position is valid; the reader adds / clears them.
    sh_pose pose;
    uint32_t stale_inputs;  ///< the inputs its staleness depends on (skeleton::JointPose)
    uint32_t reserved;
  };
  struct Input {
    int64_t last_ns;       ///< IMU: its sample's time; position: its last tracked frame
    int32_t source_index;  ///< the source whose clock judges it
    int32_t reserved;
  };
  struct Timeouts {
    int64_t stale_ns, lost_ns;  ///< as configured at the solve (set_timeouts solves again)
  };

  // No default member initializers: a reader's copy target costs nothing to construct
  // (`HandSnapshot s;`); the writer value-initialises its own (`HandSnapshot s{};`).
  Segment segments[SH_SEGMENT_COUNT];
  Input inputs[kInputs];
  Timeouts timeouts;
  uint32_t present;  ///< bit i: input i is present
  uint32_t flags;    ///< sh_hand_flags of the solve (SH_HAND_ACTIVE)
  int64_t timestamp_ns;
  float index_flexion_rad;
};

}  // namespace steadyhand
