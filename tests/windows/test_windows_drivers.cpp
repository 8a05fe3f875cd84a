// The Windows drivers against the Linux-side emulators (tests/windows/linux_emulators.sh
// starts them): the Yost driver on a Wine COM port linked to the emulator's pty, the NatNet
// client on 127.0.0.1 UDP. The fixture writes "yost_port COMn" and "natnet_uri natnet://..."
// into the file $STEADYHAND_WINE_EMULATORS.
#include <cstdlib>
#include <fstream>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "common/api_helpers.hpp"
#include "steadyhand/steadyhand.h"

using namespace steadyhand::testing;

namespace {

std::map<std::string, std::string> emulators() {
  std::map<std::string, std::string> out;
  const char* f = std::getenv("STEADYHAND_WINE_EMULATORS");
  if (!f) return out;
  std::ifstream in(f);
  std::string key, value;
  while (in >> key >> value) out[key] = value;
  return out;
}

/// Skips (outside CI) or fails (in CI) when the fixture could not start the emulator.
#define NEED(key, value)                                                                    \
  std::string value = emulators()[key];                                                     \
  if (value.empty()) {                                                                      \
    if (std::getenv("CI")) FAIL() << "no " key " from the Linux emulator fixture";          \
    GTEST_SKIP() << "no " key ": the Linux steadyhand (STEADYHAND_LINUX_CLI) is not built"; \
  }

uint64_t samples_of(const sh_tracker* t) {
  uint64_t n = 0;
  for (const auto& c : channels_of(t)) n += channel_state_of(t, c.id).samples;
  return n;
}

}  // namespace

TEST(WineYost, StreamsFromTheEmulatorThroughACOMPort) {
  NEED("yost_port", port);
  sh_tracker* t = make_tracker();
  sh_source_id src = 0;
  const std::string uri = "yost:" + port + "?segment=palm&rate_hz=100";
  ASSERT_EQ(sh_tracker_add_source(t, uri.c_str(), &src), SH_OK) << sh_get_last_error_message();
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  bool connected = wait_for_state(t, src, SH_SOURCE_CONNECTED, std::chrono::seconds(20));
  sh_source_status st = status_of(t, src);
  ASSERT_TRUE(connected) << "state " << st.state << ": " << st.last_error;
  EXPECT_TRUE(wait_until([&] { return samples_of(t) >= 100; }, std::chrono::seconds(20)))
      << samples_of(t) << " samples";
  sh_pose p{};
  ASSERT_EQ(sh_tracker_get_segment_pose(t, SH_HAND_RIGHT, SH_SEGMENT_PALM, &p), SH_OK);
  EXPECT_TRUE(p.flags & SH_POSE_ORIENTATION_VALID);
  st = status_of(t, src);
  EXPECT_EQ(st.checksum_errors, 0u);
  sh_tracker_destroy(t);
}

TEST(WineYost, AMissingPortIsReportedAndRetried) {
  sh_tracker* t = make_tracker();
  sh_source_id src = 0;
  ASSERT_EQ(sh_tracker_add_source(t, "yost:\\\\.\\COM250?segment=palm", &src), SH_OK)
      << sh_get_last_error_message();
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  EXPECT_TRUE(
      wait_until([&] { return status_of(t, src).last_error[0] != 0; }, std::chrono::seconds(10)));
  EXPECT_NE(std::string(status_of(t, src).last_error).find("COM250"), std::string::npos);
  EXPECT_NE(status_of(t, src).state, SH_SOURCE_CONNECTED);
  sh_tracker_destroy(t);
}

TEST(WineNatNet, ReceivesTheEmulatorsFramesOnLoopback) {
  NEED("natnet_uri", uri);
  sh_tracker* t = make_tracker();
  sh_source_id src = 0;
  ASSERT_EQ(sh_tracker_add_source(t, uri.c_str(), &src), SH_OK) << sh_get_last_error_message();
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  bool connected = wait_for_state(t, src, SH_SOURCE_CONNECTED, std::chrono::seconds(20));
  sh_source_status st = status_of(t, src);
  ASSERT_TRUE(connected) << "state " << st.state << ": " << st.last_error;
  EXPECT_TRUE(wait_until([&] { return samples_of(t) >= 60; }, std::chrono::seconds(20)))
      << samples_of(t) << " samples";
  EXPECT_EQ(status_of(t, src).malformed_packets, 0u);
  sh_tracker_destroy(t);
}
