#include "drivers/natnet/natnet_clock.hpp"

namespace steadyhand::natnet {

int64_t OpticalClock::ticks_to_ns(uint64_t ticks, uint64_t clock_hz) {
  if (clock_hz == 0) return 0;
  const uint64_t sec = ticks / clock_hz, rem = ticks % clock_hz;
  // rem < clock_hz, so rem * 1e9 overflows only for clock_hz > 1.8e10 (none exist).
  return static_cast<int64_t>(sec * 1000000000ULL + rem * 1000000000ULL / clock_hz);
}

int64_t OpticalClock::align(uint64_t mid_exposure_ticks, uint64_t transmit_ticks, uint64_t clock_hz,
                            int64_t arrival_ns) {
  if (clock_hz == 0) return arrival_ns;
  const int64_t tx_ns = ticks_to_ns(transmit_ticks, clock_hz);
  const int64_t mid_ns = ticks_to_ns(mid_exposure_ticks, clock_hz);
  const int64_t d = arrival_ns - tx_ns;
  if (!valid_ || clock_hz != clock_hz_ || d - offset_ns_ > 1000000000 ||
      offset_ns_ - d > 1000000000) {
    if (valid_) ++resets_;
    valid_ = true;
    clock_hz_ = clock_hz;
    offset_ns_ = d;
  } else if (d < offset_ns_) {
    offset_ns_ = d;
  } else {
    const int64_t elapsed = arrival_ns - last_arrival_ns_;
    const int64_t allowance = elapsed > 0 ? elapsed / 5000 : 0;  // 200 ppm
    offset_ns_ += (d - offset_ns_ < allowance) ? d - offset_ns_ : allowance;
  }
  last_arrival_ns_ = arrival_ns;
  int64_t t = mid_ns + offset_ns_;
  if (mid_exposure_ticks > transmit_ticks) t = tx_ns + offset_ns_;  // inconsistent stamps
  return t < arrival_ns ? t : arrival_ns;
}

}  // namespace steadyhand::natnet
