// The C API on Windows, beside the shared API tests built for it: recording and replay
// through the DLL (binary files, durable writes), the calibration file replaced in place
// (MoveFileEx), and misuse returning its documented results.
#include <windows.h>

#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "common/api_helpers.hpp"
#include "steadyhand/steadyhand.h"

using namespace steadyhand::testing;

namespace {

std::string temp_path(const std::string& name) {
  char dir[MAX_PATH + 1] = {0};
  GetTempPathA(sizeof dir, dir);
  return std::string(dir) + "steadyhand_" + std::to_string(GetCurrentProcessId()) + "_" + name;
}

}  // namespace

TEST(WindowsRecording, ASimRecordingReplaysWithEverySample) {
  const std::string file = temp_path("sim.shrec");
  sh_tracker* t = make_tracker();
  sh_source_id src = 0;
  ASSERT_EQ(sh_tracker_add_source(t, "sim:?rate_hz=200&realtime=0&duration_s=2", &src), SH_OK)
      << sh_get_last_error_message();
  ASSERT_EQ(sh_tracker_start_recording(t, file.c_str(), "{\"test\":\"windows\"}"), SH_OK)
      << sh_get_last_error_message();
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  ASSERT_TRUE(wait_for_state(t, src, SH_SOURCE_FINISHED, std::chrono::seconds(20)));
  uint64_t live_samples = 0;
  for (const auto& c : channels_of(t)) live_samples += channel_state_of(t, c.id).samples;
  ASSERT_EQ(sh_tracker_stop_recording(t), SH_OK);
  sh_tracker_destroy(t);
  ASSERT_GT(live_samples, 0u);

  sh_tracker* r = make_tracker();
  sh_source_id rs = 0;
  const std::string uri = "replay:" + file + "?speed=max";
  ASSERT_EQ(sh_tracker_add_source(r, uri.c_str(), &rs), SH_OK) << sh_get_last_error_message();
  ASSERT_EQ(sh_tracker_start(r), SH_OK);
  ASSERT_TRUE(wait_for_state(r, rs, SH_SOURCE_FINISHED, std::chrono::seconds(20)));
  uint64_t replayed = 0;
  for (const auto& c : channels_of(r)) replayed += channel_state_of(r, c.id).samples;
  EXPECT_EQ(replayed, live_samples);
  sh_source_status st = status_of(r, rs);
  EXPECT_EQ(st.malformed_packets, 0u) << st.last_error;
  sh_tracker_destroy(r);
  EXPECT_EQ(std::remove(file.c_str()), 0);
}

TEST(WindowsRecording, AnUnwritablePathIsAnIoError) {
  sh_tracker* t = make_tracker();
  EXPECT_EQ(sh_tracker_start_recording(t, "Z:\\no\\such\\folder\\x.shrec", nullptr), SH_ERROR_IO);
  EXPECT_NE(std::string(sh_get_last_error_message()).find("cannot create recording"),
            std::string::npos);
  sh_tracker_destroy(t);
}

TEST(WindowsCalibration, SavingTwiceReplacesTheFile) {
  const std::string file = temp_path("calibration.json");
  sh_tracker* t = make_tracker();
  ASSERT_EQ(sh_tracker_save_calibration(t, file.c_str()), SH_OK) << sh_get_last_error_message();
  ASSERT_EQ(sh_tracker_save_calibration(t, file.c_str()), SH_OK) << sh_get_last_error_message();
  EXPECT_EQ(sh_tracker_load_calibration(t, file.c_str()), SH_OK) << sh_get_last_error_message();
  sh_tracker_destroy(t);
  EXPECT_EQ(std::remove(file.c_str()), 0);
}

TEST(WindowsMisuse, BadCallsReturnTheirDocumentedResults) {
  sh_tracker* t = make_tracker();
  EXPECT_EQ(sh_tracker_add_source(t, "nope:x", nullptr), SH_ERROR_UNKNOWN_SCHEME);
  EXPECT_EQ(sh_tracker_add_source(t, nullptr, nullptr), SH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(sh_tracker_add_source(t, "yost:COM5?transport=pty", nullptr), SH_ERROR_URI);
  EXPECT_NE(std::string(sh_get_last_error_message()).find("Windows"), std::string::npos);
  sh_pose p{};
  EXPECT_EQ(sh_tracker_get_segment_pose(nullptr, SH_HAND_RIGHT, SH_SEGMENT_PALM, &p),
            SH_ERROR_INVALID_HANDLE);
  EXPECT_EQ(sh_tracker_get_segment_pose(t, SH_HAND_RIGHT, SH_SEGMENT_PALM, nullptr),
            SH_ERROR_INVALID_ARGUMENT);
  sh_tracker_destroy(t);
  sh_tracker_destroy(nullptr);                              // a no-op
  EXPECT_EQ(sh_tracker_start(t), SH_ERROR_INVALID_HANDLE);  // a destroyed handle
}

TEST(WindowsThreads, TheLibrarysThreadsAreNamedAndJoined) {
  const int before = thread_count();
  sh_tracker* t = make_tracker();
  ASSERT_EQ(sh_tracker_add_source(t, "sim:?rate_hz=100", nullptr), SH_OK);
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  EXPECT_EQ(thread_count(), before + 1);  // "sh-src1", through SetThreadDescription
  sh_tracker_destroy(t);
  EXPECT_EQ(thread_count(), before);
}
