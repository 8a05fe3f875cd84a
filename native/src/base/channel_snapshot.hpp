// What the sample pipeline publishes per channel, per sample: plain data, the payload of the
// channel's seqlock (base/seqlock.hpp). The pose reads and the sample taps (base/sample_tap.hpp)
// see it; only the pipeline writes it.
#pragma once

#include <cstdint>

namespace steadyhand {

struct ChannelSnapshot {
  uint32_t flags = 0;  ///< sh_channel_state_flags
  int64_t timestamp_ns = 0;
  uint64_t samples = 0;
  double q[4] = {0, 0, 0, 1};      ///< sensor -> ENU, tracker mode (x y z w)
  double q_off[4] = {0, 0, 0, 1};  ///< sensor -> ENU, mode OFF
  /// sensor -> ENU, modes PAPER and IMPROVED run alongside (SH_TRACKER_COMPARE_MODES only)
  double q_compare[2][4] = {{0, 0, 0, 1}, {0, 0, 0, 1}};
  double q_truth[4] = {0, 0, 0, 1};      ///< sensor -> ENU, truth
  double q_truth_seg[4] = {0, 0, 0, 1};  ///< segment -> ENU, truth
  double position[3] = {0, 0, 0};        ///< tracking frame (Y-up): last tracked marker position
  double position_truth[3] = {0, 0, 0};
  double rb_q[4] = {0, 0, 0, 1};        ///< rigid body orientation, tracking frame
  int64_t last_tracked_ns = 0;          ///< position channels: time the marker was last seen
  double prev_position[3] = {0, 0, 0};  ///< the tracked sample before (for time matching)
  int64_t prev_tracked_ns = 0;          ///< its time; 0 = none
  float bias[3] = {0, 0, 0};
  float bias_truth[3] = {0, 0, 0};
  float gyro[3] = {0, 0, 0}, accel[3] = {0, 0, 0}, mag[3] = {0, 0, 0};
  float alpha = 0, corr_a = 0, corr_m = 0;
};

}  // namespace steadyhand
