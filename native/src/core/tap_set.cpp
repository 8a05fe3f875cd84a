#include "core/tap_set.hpp"

#include <algorithm>

namespace steadyhand {

void TapSet::attach(SampleTap& tap) {
  if (std::find(taps_.begin(), taps_.end(), &tap) == taps_.end()) taps_.push_back(&tap);
}

void TapSet::detach(SampleTap& tap) {
  taps_.erase(std::remove(taps_.begin(), taps_.end(), &tap), taps_.end());
}

}  // namespace steadyhand
