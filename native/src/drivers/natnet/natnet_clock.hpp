// Maps a NatNet frame's camera stamps (server high-resolution ticks) to the host monotonic
// clock. Pure logic, used by the driver on its thread.
//
// offset = host arrival time - server transmit time. Network delay only ever adds to it, so
// the smallest offset seen is the best estimate (plus the minimal one-way delay, ~tens of us
// on a LAN). The estimate may rise by at most 200 ppm of elapsed time (server clock slower
// than the host's) and is reset when it jumps by more than 1 s (server restarted with a new
// tick origin). A frame's sample time = mid-exposure tick time + offset, never later than its
// arrival: the instant the cameras saw the marker, on the host clock.
#pragma once

#include <cstdint>

namespace steadyhand::natnet {

class OpticalClock {
 public:
  /// Host time (ns) of the frame's mid-exposure. Without a clock frequency (pre-3.0 server
  /// info) the arrival time is returned.
  int64_t align(uint64_t mid_exposure_ticks, uint64_t transmit_ticks, uint64_t clock_hz,
                int64_t arrival_ns);
  void reset() { valid_ = false; }
  bool valid() const { return valid_; }
  /// Current offset estimate, ns (host = server + offset).
  int64_t offset_ns() const { return offset_ns_; }
  uint64_t resets() const { return resets_; }

  static int64_t ticks_to_ns(uint64_t ticks, uint64_t clock_hz);

 private:
  bool valid_ = false;
  int64_t offset_ns_ = 0;
  int64_t last_arrival_ns_ = 0;
  uint64_t clock_hz_ = 0;
  uint64_t resets_ = 0;
};

}  // namespace steadyhand::natnet
