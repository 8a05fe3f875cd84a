#include "drivers/yost/clock_mapper.hpp"

#include <algorithm>

namespace steadyhand::yost {

void ClockMapper::reset() noexcept {
  started_ = false;
  last_raw_ = 0;
  unwrapped_us_ = 0;
  offset_ns_ = 0;
  last_out_ = 0;
}

int64_t ClockMapper::map(uint32_t sensor_us, int64_t arrival_ns) noexcept {
  if (!started_) {
    started_ = true;
    last_raw_ = sensor_us;
    unwrapped_us_ = sensor_us;
    offset_ns_ = arrival_ns - unwrapped_us_ * 1000;
    last_out_ = arrival_ns;
    return arrival_ns;
  }
  const uint32_t delta = sensor_us - last_raw_;  // modulo 2^32
  int64_t elapsed_us = 0;
  if (delta < 0x80000000u) {
    elapsed_us = static_cast<int64_t>(delta);
    if (sensor_us < last_raw_) ++wraps_;
  } else {
    // Went backwards by less than half the range: the sensor clock was reset or set.
    ++jumps_;
    last_raw_ = sensor_us;
    unwrapped_us_ = sensor_us;
    offset_ns_ = arrival_ns - unwrapped_us_ * 1000;
    last_out_ = std::max(arrival_ns, last_out_ + 1000);
    return last_out_;
  }
  last_raw_ = sensor_us;
  unwrapped_us_ += elapsed_us;
  const int64_t sensor_ns = unwrapped_us_ * 1000;
  const int64_t candidate = arrival_ns - sensor_ns;
  const int64_t relaxed = offset_ns_ + static_cast<int64_t>(static_cast<double>(elapsed_us) *
                                                            1000.0 * drift_ppm_ * 1e-6);
  offset_ns_ = candidate < relaxed ? candidate : relaxed;
  // While the latency floor is still being found (packets that arrived in one read share an
  // arrival time), the offset can drop by more than a sample period: never go backwards.
  last_out_ = std::max(sensor_ns + offset_ns_, last_out_ + 1000);
  return last_out_;
}

}  // namespace steadyhand::yost
