// NatNet through the public C API: the emulator streams the simulated glove's wrist; a tracker
// opens natnet://127.0.0.1:PORT and the channel state must match the emulator's truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <string>
#include <thread>

#include "common/robustness_log.hpp"
#include "natnet/natnet_emulator.hpp"
#include "natnet/natnet_glove_scene.hpp"
#include "steadyhand/steadyhand.h"

using namespace steadyhand;
using natnet_emu::Emulator;
using natnet_emu::EmulatorConfig;
using natnet_emu::Ver;

using steadyhand::testing::fmt;
using steadyhand::testing::LedgerLine;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

struct Tracker {
  sh_tracker* t = nullptr;
  Tracker() {
    sh_tracker_desc d;
    sh_tracker_desc_init(&d);
    EXPECT_EQ(sh_tracker_create(&d, &t), SH_OK);
  }
  ~Tracker() { sh_tracker_destroy(t); }
};

Emulator make_emulator(Ver v) {
  EmulatorConfig c;
  c.command_port = 0;
  c.data_port = 0;
  c.natnet_version = v;
  sim::GloveConfig g;
  g.motion = sim::Motion::Demo;
  c.pose = natnet_emu::make_glove_pose(g);
  return Emulator(c);
}

sh_source_status status_of(sh_tracker* t, sh_source_id id) {
  sh_source_status s{};
  s.struct_size = sizeof s;
  EXPECT_EQ(sh_tracker_get_source_status(t, id, &s), SH_OK);
  return s;
}

sh_channel_state channel_state(sh_tracker* t, sh_channel_id id) {
  sh_channel_state s{};
  s.struct_size = sizeof s;
  EXPECT_EQ(sh_tracker_get_channel_state(t, id, &s), SH_OK);
  return s;
}

template <typename Pred>
bool wait_for(Pred p, double timeout_s) {
  auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!p()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

sh_channel_id find_channel(sh_tracker* t, sh_source_id src) {
  sh_channel_info infos[SH_MAX_CHANNELS];
  for (auto& i : infos) i.struct_size = sizeof i;
  uint32_t n = 0;
  EXPECT_EQ(sh_tracker_enumerate_channels(t, SH_MAX_CHANNELS, &n, infos), SH_OK);
  for (uint32_t i = 0; i < n; ++i) {
    if (infos[i].source == src) return infos[i].id;
  }
  return SH_INVALID_ID;
}

void run_api(Ver v) {
  Emulator emu = make_emulator(v);
  emu.start();
  Tracker tr;
  std::string uri = "natnet://127.0.0.1:" + std::to_string(emu.command_port()) +
                    "?rigid_body=Hand&hand=right&timeout_s=1";
  sh_source_id src = SH_INVALID_ID;
  ASSERT_EQ(sh_tracker_add_source(tr.t, uri.c_str(), &src), SH_OK) << sh_get_last_error_message();
  sh_channel_id ch = find_channel(tr.t, src);
  ASSERT_NE(ch, SH_INVALID_ID);
  ASSERT_EQ(sh_tracker_start(tr.t), SH_OK);
  ASSERT_TRUE(wait_for([&] { return channel_state(tr.t, ch).samples >= 60; }, 10))
      << "state " << status_of(tr.t, src).state << ": " << status_of(tr.t, src).last_error;

  double max_err = 0, sum_err = 0;
  int n = 0;
  uint64_t last_samples = 0;
  auto end = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (std::chrono::steady_clock::now() < end) {
    sh_channel_state s = channel_state(tr.t, ch);
    if (s.samples != last_samples && (s.flags & SH_CHANNEL_VALID) &&
        !(s.flags & SH_CHANNEL_OCCLUDED)) {
      last_samples = s.samples;
      double t = static_cast<double>(s.timestamp_ns - emu.start_ns()) * 1e-9;
      auto truth = emu.truth_at(t).position_m;
      double e = std::sqrt(std::pow(s.position_m.x - truth[0], 2) +
                           std::pow(s.position_m.y - truth[1], 2) +
                           std::pow(s.position_m.z - truth[2], 2));
      max_err = std::max(max_err, e);
      sum_err += e;
      ++n;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(3));
  }
  sh_source_status st = status_of(tr.t, src);
  sh_pose wrist{};
  sh_tracker_get_segment_pose(tr.t, SH_HAND_RIGHT, SH_SEGMENT_WRIST, &wrist);
  std::printf(
      "C API, NatNet %d.%d: %d channel reads, position error mean %.4f mm max %.4f mm; "
      "status: state %d, %.1f Hz, packets %llu, malformed %llu, dropped %llu, device '%s', "
      "firmware '%s'; wrist pose (%.3f, %.3f, %.3f) flags 0x%x\n",
      v[0], v[1], n, n ? sum_err / n * 1e3 : 0.0, max_err * 1e3, st.state, st.sample_rate_hz,
      static_cast<unsigned long long>(st.packets),
      static_cast<unsigned long long>(st.malformed_packets),
      static_cast<unsigned long long>(st.dropped_frames), st.device, st.firmware,
      wrist.position_m.x, wrist.position_m.y, wrist.position_m.z, wrist.flags);
  EXPECT_GE(n, 100);
  EXPECT_LT(max_err, 0.001);
  EXPECT_EQ(st.state, SH_SOURCE_CONNECTED);
  EXPECT_GT(st.packets, 200u);
  EXPECT_EQ(st.malformed_packets, 0u);
  EXPECT_EQ(std::string(st.firmware),
            "NatNet " + std::to_string(v[0]) + "." + std::to_string(v[1]) + ".0.0");
  EXPECT_EQ(std::string(st.device).rfind("Motive ", 0), 0u) << st.device;
  EXPECT_GT(st.sample_rate_hz, 100);
  EXPECT_LT(st.sample_rate_hz, 140);
  EXPECT_EQ(sh_tracker_stop(tr.t), SH_OK);
}

}  // namespace

TEST(NatNetApi, PositionsMatchTruthNatNet41) { run_api(Ver{4, 1, 0, 0}); }
TEST(NatNetApi, PositionsMatchTruthNatNet31) { run_api(Ver{3, 1, 0, 0}); }

TEST(NatNetApi, OcclusionFaultsAndServerStop) {
  Emulator emu = make_emulator(Ver{4, 1, 0, 0});
  emu.start();
  Tracker tr;
  std::string uri = "natnet://127.0.0.1:" + std::to_string(emu.command_port()) + "?timeout_s=0.5";
  sh_source_id src = SH_INVALID_ID;
  ASSERT_EQ(sh_tracker_add_source(tr.t, uri.c_str(), &src), SH_OK) << sh_get_last_error_message();
  sh_channel_id ch = find_channel(tr.t, src);
  ASSERT_EQ(sh_tracker_start(tr.t), SH_OK);
  ASSERT_TRUE(wait_for([&] { return channel_state(tr.t, ch).samples >= 30; }, 10));

  {
    LedgerLine led("natnet");
    led.fault = "occluded rigid body, through the C API";
    led.expected =
        "SH_CHANNEL_OCCLUDED, position held (not the origin), cleared when tracked again";
    emu.set_occluded(true);
    led.injected = 1;
    auto t0 = std::chrono::steady_clock::now();
    ASSERT_TRUE(
        wait_for([&] { return (channel_state(tr.t, ch).flags & SH_CHANNEL_OCCLUDED) != 0; }, 3));
    const double flag_s = seconds_since(t0);
    sh_channel_state held = channel_state(tr.t, ch);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    sh_channel_state held2 = channel_state(tr.t, ch);
    EXPECT_EQ(held.position_m.x, held2.position_m.x) << "position must be held while occluded";
    EXPECT_TRUE(held2.flags & SH_CHANNEL_VALID);
    EXPECT_GT(std::fabs(held2.position_m.y), 0.5f) << "never jumps to the origin";
    const bool was_held = held.position_m.x == held2.position_m.x &&
                          (held2.flags & SH_CHANNEL_VALID) && std::fabs(held2.position_m.y) > 0.5f;
    led.observed = fmt("flag after %.3f s, position %s; flag not cleared", flag_s,
                       was_held ? "held" : "NOT held");
    emu.set_occluded(false);
    t0 = std::chrono::steady_clock::now();
    const bool cleared =
        wait_for([&] { return (channel_state(tr.t, ch).flags & SH_CHANNEL_OCCLUDED) == 0; }, 3);
    if (was_held && cleared) led.survived = 1;
    led.observed =
        fmt("flag after %.3f s, position held at y = %.3f m, cleared %.3f s after the "
            "markers came back",
            flag_s, static_cast<double>(held2.position_m.y), seconds_since(t0));
    ASSERT_TRUE(cleared);
  }
  {
    LedgerLine led("natnet");
    led.fault = "hostile frames through the C API (4 lying counts, 1 truncation)";
    led.expected = "each counted in malformed_packets and errors, samples continue, CONNECTED";
    const sh_source_status st0 = status_of(tr.t, src);
    const uint64_t sent0 = emu.stats().faults_sent;
    for (int i = 0; i < 4; ++i) emu.inject(natnet_emu::Fault::LyingCount);
    emu.inject(natnet_emu::Fault::Truncate);
    const bool counted = wait_for(
        [&] { return status_of(tr.t, src).malformed_packets >= st0.malformed_packets + 5; }, 3);
    const uint64_t samples = channel_state(tr.t, ch).samples;
    const bool resumed =
        counted && wait_for([&] { return channel_state(tr.t, ch).samples > samples + 5; }, 3);
    const sh_source_status st = status_of(tr.t, src);
    led.injected = emu.stats().faults_sent - sent0;
    const uint64_t got = st.malformed_packets - st0.malformed_packets;
    if (resumed && st.state == SH_SOURCE_CONNECTED && st.errors - st0.errors >= got) {
      led.survived = std::min(got, led.injected);
    }
    led.observed = fmt("%llu malformed, errors +%llu, samples %s; last error '%s'",
                       static_cast<unsigned long long>(got),
                       static_cast<unsigned long long>(st.errors - st0.errors),
                       resumed ? "continued" : "stopped", st.last_error);
    ASSERT_TRUE(counted);
    EXPECT_GE(st.errors, 5u);
    EXPECT_TRUE(resumed);
  }
  {
    LedgerLine led("natnet");
    led.fault = "stopped stream, through the C API";
    led.expected =
        "SH_SOURCE_DISCONNECTED after timeout_s (0.5 s), CONNECTED again with a reconnect";
    emu.set_streaming(false);
    led.injected = 1;
    auto t0 = std::chrono::steady_clock::now();
    ASSERT_TRUE(wait_for([&] { return status_of(tr.t, src).state == SH_SOURCE_DISCONNECTED; }, 5));
    const double detect_s = seconds_since(t0);
    const std::string reason = status_of(tr.t, src).last_error;
    std::printf("server stopped: %s\n", reason.c_str());
    led.observed = fmt("DISCONNECTED after %.2f s ('%s'); not back", detect_s, reason.c_str());
    uint64_t before = channel_state(tr.t, ch).samples;
    emu.set_streaming(true);
    t0 = std::chrono::steady_clock::now();
    ASSERT_TRUE(wait_for([&] { return status_of(tr.t, src).state == SH_SOURCE_CONNECTED; }, 10));
    ASSERT_TRUE(wait_for([&] { return channel_state(tr.t, ch).samples > before + 30; }, 5));
    const double back_s = seconds_since(t0);
    const uint64_t reconnects = status_of(tr.t, src).reconnects;
    if (reconnects >= 1) led.survived = 1;
    led.observed =
        fmt("DISCONNECTED after %.2f s ('%s'), 30 samples again %.2f s after the "
            "stream resumed, %llu reconnect(s)",
            detect_s, reason.c_str(), back_s, static_cast<unsigned long long>(reconnects));
    EXPECT_GE(reconnects, 1u);
  }
  sh_tracker_stop(tr.t);
}

TEST(NatNetApi, BadUrisAreRejectedWithTheKey) {
  Tracker tr;
  EXPECT_EQ(sh_tracker_add_source(tr.t, "natnet://127.0.0.1?rigidbody=Hand", nullptr),
            SH_ERROR_URI);
  EXPECT_NE(std::string(sh_get_last_error_message()).find("rigidbody"), std::string::npos)
      << sh_get_last_error_message();
  EXPECT_EQ(sh_tracker_add_source(tr.t, "natnet://127.0.0.1?mode=broadcast", nullptr),
            SH_ERROR_URI);
}
