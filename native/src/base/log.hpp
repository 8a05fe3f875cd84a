// Logging: the descriptor's callback (serialised by a mutex), or stderr when
// STEADYHAND_DEBUG=1 and no callback is given.
#pragma once

#include <mutex>
#include <string_view>

#include "steadyhand/steadyhand.h"

namespace steadyhand {

class Logger {
 public:
  Logger(sh_log_fn fn, void* user, sh_log_level level);
  bool enabled(sh_log_level level) const { return level >= level_ && level != SH_LOG_NONE; }
  void log(sh_log_level level, std::string_view message) const;

 private:
  sh_log_fn fn_;
  void* user_;
  sh_log_level level_;
  bool to_stderr_;
  mutable std::mutex mu_;
};

}  // namespace steadyhand
