#include <pthread.h>

#include "base/thread_name.hpp"

namespace steadyhand {

void set_thread_name(std::thread& thread, const std::string& name) noexcept {
  if (!thread.joinable()) return;
  // Linux allows 15 characters and a terminating zero.
  char buf[16] = {};
  name.copy(buf, sizeof buf - 1);
  pthread_setname_np(thread.native_handle(), buf);
}

}  // namespace steadyhand
