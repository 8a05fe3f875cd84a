// The sample taps attached to a tracker (base/sample_tap.hpp), and what the core tells them.
// Attached and detached only while no source thread runs; called from any thread.
#pragma once

#include <vector>

#include "base/sample_tap.hpp"

namespace steadyhand {

class TapSet {
 public:
  /// Stopped tracker only (no driver thread may be calling). A tap attached twice is seen once.
  void attach(SampleTap& tap);
  void detach(SampleTap& tap);
  /// Whether any tap wants changes described now (wait-free).
  bool active() const {
    for (SampleTap* t : taps_) {
      if (t->active()) return true;
    }
    return false;
  }
  template <typename Fn>
  void each_active(Fn&& fn) const {
    for (SampleTap* t : taps_) {
      if (t->active()) fn(*t);
    }
  }

 private:
  std::vector<SampleTap*> taps_;
};

}  // namespace steadyhand
