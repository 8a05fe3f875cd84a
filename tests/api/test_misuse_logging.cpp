// API misuse: the log callback, errors per thread, names.
// The helpers, and what every case must show: misuse_helpers.hpp.
#include "misuse_helpers.hpp"

using namespace steadyhand::testing;
using namespace steadyhand::testing::misuse;

// --- the log callback ------------------------------------------------------------------------

namespace {
struct LogSink {
  std::atomic<int> calls{0};
  std::atomic<int> driver_thread_calls{0};
  std::mutex mu;
  std::vector<std::string> messages;
  static void SH_CALL fn(void* user, sh_log_level level, const char* message) {
    auto* s = static_cast<LogSink*>(user);
    if (level < SH_LOG_DEBUG || level > SH_LOG_ERROR || !message) std::abort();
    s->calls.fetch_add(1);
    if (thread_name().rfind("sh-", 0) == 0) s->driver_thread_calls.fetch_add(1);
    std::lock_guard<std::mutex> lock(s->mu);
    s->messages.push_back(message);
  }
};

sh_tracker* tracker_logging_to(LogSink* sink, sh_log_level level) {
  sh_tracker_desc d;
  sh_tracker_desc_init(&d);
  d.log_callback = sink ? &LogSink::fn : nullptr;
  d.log_user = sink;
  d.log_level = level;
  sh_tracker* t = nullptr;
  EXPECT_EQ(sh_tracker_create(&d, &t), SH_OK) << sh_get_last_error_message();
  return t;
}
}  // namespace

TEST(Misuse, LogCallback) {
  TempDir dir("misuse-log");
  // A damaged recording makes the replay driver warn from its own thread.
  const std::string path = dir / "damaged.shrec";
  {
    sh_tracker* rec = make_tracker();
    ASSERT_EQ(sh_tracker_add_source(rec, "sim:?realtime=0&duration_s=1", nullptr), SH_OK);
    ASSERT_EQ(sh_tracker_start_recording(rec, path.c_str(), nullptr), SH_OK)
        << sh_get_last_error_message();
    ASSERT_EQ(sh_tracker_start(rec), SH_OK);
    ASSERT_TRUE(wait_for_state(rec, 1, SH_SOURCE_FINISHED));
    sh_tracker_destroy(rec);
    std::ofstream(path, std::ios::binary | std::ios::app) << std::string(100, '\xAB');
  }
  const std::string uri = "replay:" + path + "?speed=max";

  // No callback: valid at any level, nothing to call (STEADYHAND_DEBUG aside).
  for (sh_log_level level : {SH_LOG_DEBUG, SH_LOG_NONE}) {
    sh_tracker* t = tracker_logging_to(nullptr, level);
    sh_source_id src = SH_INVALID_ID;
    ASSERT_EQ(sh_tracker_add_source(t, uri.c_str(), &src), SH_OK) << sh_get_last_error_message();
    ASSERT_EQ(sh_tracker_start(t), SH_OK);
    EXPECT_TRUE(wait_for_state(t, src, SH_SOURCE_FINISHED));
    sh_tracker_destroy(t);
  }

  // A callback gets the configuring thread's and the driver thread's messages while running,
  // and none after destroy returns.
  LogSink sink;
  sh_tracker* t = tracker_logging_to(&sink, SH_LOG_DEBUG);
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  sh_source_id src = SH_INVALID_ID;
  ASSERT_EQ(sh_tracker_add_source(t, uri.c_str(), &src), SH_OK) << sh_get_last_error_message();
  EXPECT_TRUE(wait_for_state(t, src, SH_SOURCE_FINISHED));
  EXPECT_TRUE(
      wait_until([&] { return sink.driver_thread_calls.load() > 0; }, std::chrono::seconds(5)));
  sh_tracker_destroy(t);
  const int after_destroy = sink.calls.load();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(sink.calls.load(), after_destroy);
  {
    std::lock_guard<std::mutex> lock(sink.mu);
    bool added = false, damage = false;
    for (const auto& m : sink.messages) {
      added |= m.find("added source 1") != std::string::npos;
      damage |= m.find("byte") != std::string::npos;
    }
    EXPECT_TRUE(added);
    EXPECT_TRUE(damage);
  }

  // SH_LOG_NONE: the callback is never called.
  LogSink quiet;
  t = tracker_logging_to(&quiet, SH_LOG_NONE);
  ASSERT_EQ(sh_tracker_add_source(t, uri.c_str(), &src), SH_OK);
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  EXPECT_TRUE(wait_for_state(t, src, SH_SOURCE_FINISHED));
  sh_tracker_destroy(t);
  EXPECT_EQ(quiet.calls.load(), 0);
}

TEST(Misuse, ErrorsComeFromTheCallingThread) {
  sh_tracker* t = make_tracker();
  EXPECT_EQ(sh_tracker_add_source(t, "sim:?colour=red", nullptr), SH_ERROR_URI);
  std::string other;
  std::thread([&] { other = sh_get_last_error_message(); }).join();
  EXPECT_EQ(other, "");
  EXPECT_NE(std::string(sh_get_last_error_message()).find("colour"), std::string::npos);
  sh_tracker_destroy(t);
}

// One spelling of the source states, for the bindings, the demo and the tools.
TEST(Names, SourceStatesHaveOneLowercaseNameAndOutOfRangeIsNull) {
  const char* expected[] = {"stopped",      "connecting", "connected",
                            "disconnected", "failed",     "finished"};
  for (int s = 0; s < 6; ++s) {
    const char* n = sh_source_state_name(static_cast<sh_source_state>(s));
    ASSERT_NE(n, nullptr) << s;
    EXPECT_STREQ(n, expected[s]);
  }
  for (int32_t bad : {int32_t{-1}, int32_t{6}, int32_t{1000}, int32_t{0x7FFFFFFF}}) {
    sh_source_state s;
    std::memcpy(&s, &bad, sizeof s);
    EXPECT_EQ(sh_source_state_name(s), nullptr) << bad;
  }
}
