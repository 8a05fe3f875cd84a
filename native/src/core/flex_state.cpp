#include "core/flex_state.hpp"

#include <cmath>

#include "base/error.hpp"

namespace steadyhand {

void FlexState::set_thresholds(double begin_rad, double end_rad) {
  if (!std::isfinite(begin_rad) || !std::isfinite(end_rad) || end_rad < 0.0 ||
      end_rad >= begin_rad || begin_rad > M_PI * 2.0) {
    throw Error(SH_ERROR_INVALID_ARGUMENT, "flex thresholds need 0 <= end_rad < begin_rad <= 2 pi");
  }
  begin_rad_.store(begin_rad);
  end_rad_.store(end_rad);
}

skeleton::FlexDetector::Change FlexState::update(sh_hand hand, double flexion_rad) {
  std::lock_guard<std::mutex> lock(mu_);
  auto change = detectors_[hand].update(flexion_rad, begin_rad_.load(), end_rad_.load());
  flexed_[hand].store(detectors_[hand].flexed(), std::memory_order_release);
  return change;
}

}  // namespace steadyhand
