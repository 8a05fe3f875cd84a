// Maps a sensor's free-running u32 microsecond clock onto the host monotonic clock.
#pragma once

#include <cstdint>

namespace steadyhand::yost {

/// Unwraps the u32 µs counter (a decrease of more than half the range is a wrap, +2^32) and
/// estimates host_time - sensor_time as the smallest offset seen (a packet never arrives
/// before it was sampled, so the minimum is the transport latency floor). The estimate may
/// rise slowly (max_drift_ppm of elapsed sensor time) to follow a sensor clock that runs slow
/// against the host; a faster sensor clock pulls the minimum down at once. The mapped time is
/// therefore never later than the arrival time, and successive samples keep the sensor's own
/// spacing (so dt for the filter comes from the sensor clock). Output times strictly increase
/// (by at least 1 µs) within one connection, even while the latency floor is being found.
class ClockMapper {
 public:
  explicit ClockMapper(double max_drift_ppm = 50.0) : drift_ppm_(max_drift_ppm) {}

  /// Forget everything (new connection, clock reset).
  void reset() noexcept;
  /// Sample time on the host clock (ns) of a packet stamped `sensor_us` that arrived at
  /// `arrival_ns` (host monotonic).
  int64_t map(uint32_t sensor_us, int64_t arrival_ns) noexcept;

  /// The sensor clock unwrapped to 64 bits (µs), valid after the first map().
  int64_t unwrapped_us() const noexcept { return unwrapped_us_; }
  uint64_t wraps() const noexcept { return wraps_; }
  /// Backward jumps that were not wraps (sensor reset): the mapper restarts on them.
  uint64_t jumps() const noexcept { return jumps_; }
  int64_t offset_ns() const noexcept { return offset_ns_; }

 private:
  double drift_ppm_;
  bool started_ = false;
  uint32_t last_raw_ = 0;
  int64_t unwrapped_us_ = 0;
  int64_t offset_ns_ = 0;
  int64_t last_out_ = 0;
  uint64_t wraps_ = 0;
  uint64_t jumps_ = 0;
};

}  // namespace steadyhand::yost
