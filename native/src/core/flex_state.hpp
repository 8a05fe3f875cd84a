// Index-flexion detection per hand: the thresholds, each hand's detector and whether its index
// finger is flexed now. The pipeline feeds it the flexion of every new pose; the pose reads
// report `flexed`.
#pragma once

#include <array>
#include <atomic>
#include <mutex>

#include "skeleton/flexion.hpp"
#include "steadyhand/steadyhand.h"

namespace steadyhand {

class FlexState {
 public:
  /// Throws Error(SH_ERROR_INVALID_ARGUMENT) unless 0 <= end_rad < begin_rad <= 2 pi.
  void set_thresholds(double begin_rad, double end_rad);
  double begin_rad() const { return begin_rad_.load(); }
  double end_rad() const { return end_rad_.load(); }
  /// Any thread: the hand's new flexion; the change it makes, if any.
  skeleton::FlexDetector::Change update(sh_hand hand, double flexion_rad);
  /// Wait-free.
  bool flexed(sh_hand hand) const { return flexed_[hand].load(std::memory_order_acquire); }

 private:
  std::mutex mu_;
  std::array<skeleton::FlexDetector, SH_HAND_COUNT> detectors_;
  std::atomic<double> begin_rad_{1.0}, end_rad_{0.7};
  std::array<std::atomic<bool>, SH_HAND_COUNT> flexed_{};
};

}  // namespace steadyhand
