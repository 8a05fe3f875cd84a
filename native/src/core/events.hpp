// The tracker's event queue: bounded, oldest dropped when full, numbered from 1.
#pragma once

#include <cstdint>
#include <deque>
#include <mutex>

#include "steadyhand/steadyhand.h"

namespace steadyhand {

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
