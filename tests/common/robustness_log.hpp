// The robustness ledger: fault-injection and API-misuse tests report what they injected and
// what they observed, one JSON object per line, to the file named by the environment variable
// STEADYHAND_ROBUSTNESS_LOG (appended; nothing is written when it is unset). tools/robustness.sh
// sets it, runs the tests and turns the lines into docs/robustness.md. A test reports only what
// it measured; its assertions decide pass or fail as usual, and the report also carries
// ctest's verdict for the test.
#pragma once

#include <fcntl.h>
#include <unistd.h>

#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "steadyhand/steadyhand.h"

namespace steadyhand::testing {

inline std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += static_cast<char>(c);
    } else if (c < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      o += b;
    } else {
      o += static_cast<char>(c);
    }
  }
  return o + "\"";
}

/// "Suite.Name" of the running gtest test, "" outside one.
inline std::string current_test_name() {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return info ? std::string(info->test_suite_name()) + "." + info->name() : std::string();
}

/// Appends one line (a JSON object whose members are `members`, already JSON) to the ledger.
/// One write(2) with O_APPEND, so lines of tests running in parallel do not interleave.
inline void ledger_append(const std::string& members) {
  const char* path = std::getenv("STEADYHAND_ROBUSTNESS_LOG");
  if (!path || !*path) return;
  std::string line = "{\"test\":" + json_string(current_test_name()) + "," + members + "}\n";
  int fd = ::open(path, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) return;
  ssize_t n = ::write(fd, line.data(), line.size());
  (void)n;
  ::close(fd);
}

/// One kind of fault, injected `injected` times; `survived` of them were followed by the
/// expected status/event with the process and tracker still working. `expected` says what
/// was looked for, `observed` what was seen (figures). `lost_samples`: recorded or delivered
/// samples from before the fault that went missing (-1 when the test does not record).
inline void log_fault(const std::string& area, const std::string& fault, uint64_t injected,
                      uint64_t survived, const std::string& expected, const std::string& observed,
                      int64_t lost_samples = -1) {
  ledger_append(
      "\"kind\":\"fault\",\"area\":" + json_string(area) + ",\"fault\":" + json_string(fault) +
      ",\"injected\":" + std::to_string(injected) + ",\"survived\":" + std::to_string(survived) +
      ",\"expected\":" + json_string(expected) + ",\"observed\":" + json_string(observed) +
      ",\"lost_samples\":" + std::to_string(lost_samples));
}

/// One fault's ledger line, written when it goes out of scope: also after a failed ASSERT,
/// with what had been observed by then (`survived` stays 0 until the test has seen it).
struct LedgerLine {
  explicit LedgerLine(std::string area_name) : area(std::move(area_name)) {}
  LedgerLine(const LedgerLine&) = delete;
  LedgerLine& operator=(const LedgerLine&) = delete;
  ~LedgerLine() { log_fault(area, fault, injected, survived, expected, observed, lost_samples); }
  std::string area, fault, expected, observed = "not reached";
  uint64_t injected = 0, survived = 0;
  int64_t lost_samples = -1;
};

/// printf into a std::string (at most 511 characters), for `observed`.
inline std::string fmt(const char* f, ...) __attribute__((format(printf, 1, 2)));
inline std::string fmt(const char* f, ...) {
  char b[512];
  va_list ap;
  va_start(ap, f);
  std::vsnprintf(b, sizeof b, f, ap);
  va_end(ap);
  return b;
}

/// One misuse of the API: the call as written, the documented result, the result and the
/// thread's message.
inline void log_misuse(const std::string& call, sh_result expected, sh_result got,
                       const std::string& message) {
  ledger_append("\"kind\":\"misuse\",\"call\":" + json_string(call) +
                ",\"expected\":" + json_string(sh_result_string(expected)) + ",\"result\":" +
                json_string(sh_result_string(got)) + ",\"message\":" + json_string(message));
}

/// A misuse check: `call` returns `code` and the thread's message contains `needle`; logged.
#define SH_EXPECT_MISUSE(call, code, needle)                                                  \
  do {                                                                                        \
    sh_result r_ = (call);                                                                    \
    std::string m_ = sh_get_last_error_message();                                             \
    ::steadyhand::testing::log_misuse(#call, code, r_, m_);                                   \
    EXPECT_EQ(r_, code) << #call << " -> " << sh_result_string(r_);                           \
    EXPECT_NE(m_.find(needle), std::string::npos) << #call << ": message was '" << m_ << "'"; \
  } while (0)

}  // namespace steadyhand::testing
