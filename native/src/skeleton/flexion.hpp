// Index-finger flexion events with hysteresis (the paper's cube task "flex to acquire").
#pragma once

namespace steadyhand::skeleton {

class FlexDetector {
 public:
  enum class Change { None, Begin, End };
  /// Feeds the current flexion; reports a transition. begin_rad > end_rad.
  Change update(double flexion_rad, double begin_rad, double end_rad);
  bool flexed() const { return flexed_; }
  void reset() { flexed_ = false; }

 private:
  bool flexed_ = false;
};

}  // namespace steadyhand::skeleton
