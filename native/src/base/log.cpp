#include "base/log.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace steadyhand {

Logger::Logger(sh_log_fn fn, void* user, sh_log_level level)
    : fn_(fn), user_(user), level_(level), to_stderr_(false) {
  const char* env = std::getenv("STEADYHAND_DEBUG");
  if (!fn_ && env && std::strcmp(env, "0") != 0 && env[0] != '\0') {
    to_stderr_ = true;
    level_ = SH_LOG_DEBUG;
  }
}

void Logger::log(sh_log_level level, std::string_view message) const {
  if (!enabled(level) || (!fn_ && !to_stderr_)) return;
  std::string text(message);
  std::lock_guard<std::mutex> lock(mu_);
  if (fn_) {
    fn_(user_, level, text.c_str());
  } else {
    static const char* names[] = {"debug", "info", "warning", "error"};
    std::fprintf(stderr, "steadyhand %s: %s\n", names[level < 4 ? level : 3], text.c_str());
  }
}

}  // namespace steadyhand
