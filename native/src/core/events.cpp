#include "core/events.hpp"

namespace steadyhand {

void EventQueue::push(sh_event event) {
  std::lock_guard<std::mutex> lock(mu_);
  event.sequence = next_sequence_++;
  if (queue_.size() >= kCapacity) queue_.pop_front();
  queue_.push_back(event);
}

bool EventQueue::pop(sh_event& out) {
  std::lock_guard<std::mutex> lock(mu_);
  if (queue_.empty()) return false;
  out = queue_.front();
  queue_.pop_front();
  return true;
}

}  // namespace steadyhand
