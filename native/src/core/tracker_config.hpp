// The tracker-wide configuration the pose reads depend on: per hand the bone lengths and the
// anchor, and the heading alignment and the time-outs. Wait-free to read; writers (the
// configuring thread, calibration, a replay thread) are serialised by update_global's lock.
#pragma once

#include <array>
#include <cstdint>
#include <mutex>

#include "base/seqlock.hpp"
#include "steadyhand/steadyhand.h"

namespace steadyhand {

struct HandConfig {
  double bone_length_m[SH_SEGMENT_COUNT] = {};
  double anchor_yup[3] = {0, 0, 0};
};

struct GlobalConfig {
  double heading_rad = 0;  ///< IMU earth frame -> tracking frame, about up
  int64_t stale_ns = 250'000'000;
  int64_t lost_ns = 2'000'000'000;
};

class TrackerConfig {
 public:
  TrackerConfig();  ///< the default hand geometry, heading 0, the default time-outs

  HandConfig hand(sh_hand hand) const {
    HandConfig c;
    hands_[hand].load(c);
    return c;
  }
  /// One configuring thread at a time (the C API's rule for configuration calls).
  void set_hand(sh_hand hand, const HandConfig& c) { hands_[hand].store(c); }

  GlobalConfig global() const {
    GlobalConfig g;
    global_.load(g);
    return g;
  }
  /// Any thread: read, change and store the global values under the writers' lock; returns
  /// what was stored.
  template <typename Fn>
  GlobalConfig update_global(Fn&& change) {
    std::lock_guard<std::mutex> lock(writer_mu_);
    GlobalConfig g;
    global_.load(g);
    change(g);
    global_.store(g);
    return g;
  }

 private:
  std::array<LatestValue<HandConfig>, SH_HAND_COUNT> hands_;
  LatestValue<GlobalConfig> global_;
  std::mutex writer_mu_;
};

}  // namespace steadyhand
