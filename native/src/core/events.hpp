// The tracker's event queue: bounded, oldest dropped when full, numbered from 1.
#pragma once

#include <cstdint>
#include <deque>
#include <mutex>

#include "steadyhand/steadyhand.h"

namespace steadyhand {

/// An event of `type` at t_ns about a hand, source and channel (SH_HAND_COUNT / SH_INVALID_ID:
/// none), with the result and value fields zero; the queue numbers it.
inline sh_event make_event(sh_event_type type, int64_t t_ns, sh_hand hand = SH_HAND_COUNT,
                           sh_source_id source = SH_INVALID_ID,
                           sh_channel_id channel = SH_INVALID_ID) {
  sh_event e{};
  e.type = type;
  e.timestamp_ns = t_ns;
  e.hand = hand;
  e.source = source;
  e.channel = channel;
  return e;
}

class EventQueue {
 public:
  static constexpr size_t kCapacity = 1024;
  /// Any thread. Sets sequence.
  void push(sh_event event);
  /// Any thread. False if empty.
  bool pop(sh_event& out);  ///< a dropped event shows as a gap in sequence

 private:
  mutable std::mutex mu_;
  std::deque<sh_event> queue_;
  uint64_t next_sequence_ = 1;
};

}  // namespace steadyhand
