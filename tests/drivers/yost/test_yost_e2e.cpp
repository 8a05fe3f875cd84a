// End to end: the emulator on pseudo-terminals -> the real driver (termios transport, and
// libserialport with the test-only workarounds) -> the tracker -> the public C API.
// Figures are printed; bounds are the (1 degree, rate +-2 %, reconnect <= 10 s).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>

#include "drivers/yost/device.hpp"
#include "yost_rig.hpp"

using namespace yost_test;
using steadyhand::yost_emu::Config;
using steadyhand::yost_emu::Faults;
using steadyhand::yost_emu::Stats;

extern "C" unsigned long steadyhand_pty_shim_hits(void);

namespace {

// ThreadSanitizer slows every thread ~10x; on 2 cores three drivers, their filters and the
// emulator then cannot keep 200 Hz in real time. Under TSan the run checks for races, and the
// rate and accuracy figures are printed but not held to the bounds.
#if defined(__SANITIZE_THREAD__)
constexpr bool kTimingBounds = false;
#else
constexpr bool kTimingBounds = true;
#endif

Config three_sensors(steadyhand::sim::Motion motion) {
  Config c;
  c.sensors = 3;
  c.glove.motion = motion;
  c.glove.seed = 11;
  return c;
}

struct Accuracy {
  double max_channel = 0, mean_channel = 0, max_segment = 0;
  int samples = 0;
};

Accuracy measure_accuracy(Rig& r, double seconds) {
  Accuracy a;
  double sum = 0;
  const double t0 = now_s();
  while (now_s() - t0 < seconds) {
    for (int i = 0; i < r.emu->sensor_count(); ++i) {
      const int imu = Emulator::imu_of(i);
      sh_channel_state st = r.channel_state(i);
      EXPECT_TRUE(st.flags & SH_CHANNEL_VALID);
      auto truth = r.emu->truth_at_host_ns(st.timestamp_ns).sensor_to_enu[static_cast<size_t>(imu)];
      double e = angle_deg(st.orientation, truth);
      a.max_channel = std::max(a.max_channel, e);
      sum += e;
      ++a.samples;
      sh_pose p{};
      sh_tracker_get_segment_pose(r.tracker, SH_HAND_RIGHT, kSeg[imu], &p);
      EXPECT_TRUE(p.flags & SH_POSE_ORIENTATION_TRACKED);
      auto tp = r.emu->truth_at_host_ns(p.timestamp_ns).sensor_to_enu[static_cast<size_t>(imu)];
      a.max_segment = std::max(a.max_segment, angle_deg(p.orientation, tp));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  a.mean_channel = a.samples ? sum / a.samples : 0;
  return a;
}

void accuracy_and_rate(Via via, uint32_t clock_start_us) {
  Config cfg = three_sensors(steadyhand::sim::Motion::SlowRotation);
  cfg.clock_start_us = clock_start_us;
  Rig r(cfg);
  r.make_tracker(SH_FILTER_MODE_IMPROVED, SH_CONVENTION_ENU);
  r.add_all(via);
  ASSERT_EQ(sh_tracker_start(r.tracker), SH_OK);
  double t = wait_until([&] { return r.all_in_state(SH_SOURCE_CONNECTED); }, 10);
  ASSERT_GE(t, 0) << "not connected: " << r.status(0).last_error;
  std::printf("connected 3 sensors in %.3f s\n", t);
  for (int i = 0; i < 3; ++i) {
    sh_source_status s = r.status(i);
    sh_channel_info ci = r.channel_info(i);
    std::printf("  source %d: device '%s' firmware '%s' channel serial '%s'\n", i, s.device,
                s.firmware, ci.serial);
    EXPECT_EQ(std::string(ci.serial), steadyhand::yost::hex32(r.emu->serial(i)));
    EXPECT_NE(std::string(s.device).find("USB"), std::string::npos);
    EXPECT_EQ(std::string(s.firmware), "01Jan2016E00");
  }
  // Convergence of the filter, then the rate over 3 s of host time.
  std::this_thread::sleep_for(std::chrono::seconds(5));
  std::vector<uint64_t> p0;
  for (int i = 0; i < 3; ++i) p0.push_back(r.status(i).packets);
  const double w0 = now_s();
  Accuracy acc = measure_accuracy(r, 3.0);
  const double w = now_s() - w0;
  for (int i = 0; i < 3; ++i) {
    sh_source_status s = r.status(i);
    double rate = static_cast<double>(s.packets - p0[static_cast<size_t>(i)]) / w;
    std::printf(
        "  source %d: %.2f packets/s over %.2f s (core's figure %.2f Hz); errors %llu, "
        "checksum %llu, resyncs %llu\n",
        i, rate, w, s.sample_rate_hz, static_cast<unsigned long long>(s.errors),
        static_cast<unsigned long long>(s.checksum_errors),
        static_cast<unsigned long long>(s.resyncs));
    if (kTimingBounds) {
      EXPECT_NEAR(rate, 200.0, 4.0);
      EXPECT_NEAR(s.sample_rate_hz, 200.0, 4.0);
    }
    EXPECT_EQ(s.checksum_errors, 0u);
    EXPECT_EQ(s.resyncs, 0u);
    // The driver stamps when read() returned: every sample's transport wait and decode are
    // measured, not just the core's part of the way.
    sh_channel_statistics st{};
    st.struct_size = sizeof st;
    ASSERT_EQ(sh_tracker_get_channel_statistics(r.tracker, r.channel_info(i).id, &st), SH_OK);
    std::printf("  source %d latency: transport wait p50 %lld us, total p50 %lld us, p99 %lld us\n",
                i, static_cast<long long>(st.transport_wait.p50_ns / 1000),
                static_cast<long long>(st.total.p50_ns / 1000),
                static_cast<long long>(st.total.p99_ns / 1000));
    // (Read while streaming: a sample being recorded may be in the first stages only, and the
    // stages are read one after another, so one finishing between those reads counts in the
    // later ones: each stage within one sample of the total, either way.)
    EXPECT_GT(st.total.count, 0u);
    auto apart = [&](uint64_t stage) {
      return stage > st.total.count ? stage - st.total.count : st.total.count - stage;
    };
    EXPECT_LE(apart(st.transport_wait.count), 1u);
    EXPECT_LE(apart(st.decode.count), 1u);
    EXPECT_LE(apart(st.filter.count), 1u);
  }
  std::printf(
      "orientation error vs emulator truth over %d reads: channel max %.3f deg, mean "
      "%.3f deg; segment pose max %.3f deg\n",
      acc.samples, acc.max_channel, acc.mean_channel, acc.max_segment);
  if (!kTimingBounds) {
    std::printf("(ThreadSanitizer build: rate and accuracy bounds not asserted)\n");
    return;
  }
  EXPECT_LT(acc.max_channel, 1.0);
  EXPECT_LT(acc.max_segment, 1.0);
}

}  // namespace

TEST(YostEndToEnd, ThreeSensorsTermiosAccurateAtStreamedRate) {
  accuracy_and_rate(Via::Termios, 0);
}

TEST(YostEndToEnd, ThreeSensorsLibserialportAccurateAtStreamedRateAcrossClockWrap) {
  // The sensors' microsecond clocks start 4 s before the u32 wrap, so it wraps mid-test.
  unsigned long hits0 = steadyhand_pty_shim_hits();
  accuracy_and_rate(Via::SerialPort, 0xFFFFFFFFu - 4000000u);
  std::printf("ioctl shim answered %lu modem-line requests\n", steadyhand_pty_shim_hits() - hits0);
  EXPECT_GT(steadyhand_pty_shim_hits(), hits0) << "libserialport was not on the path";
}

TEST(YostEndToEnd, RecoversFromStreamAlreadyRunningAtOpen) {
  Config cfg = three_sensors(steadyhand::sim::Motion::Static);
  cfg.faults.stream_at_open = true;
  Rig r(cfg);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // let stale data pile up
  r.make_tracker();
  r.add_all(Via::Termios);
  ASSERT_EQ(sh_tracker_start(r.tracker), SH_OK);
  double t = wait_until([&] { return r.all_in_state(SH_SOURCE_CONNECTED); }, 10);
  ASSERT_GE(t, 0) << r.status(0).last_error;
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  for (int i = 0; i < 3; ++i) {
    sh_source_status s = r.status(i);
    Stats es = r.emu->stats(i);
    std::printf(
        "sensor %d: connected in %.3f s despite a running stream; %llu packets, "
        "resyncs %llu, dropped bytes %llu, emulator starts %llu\n",
        i, t, static_cast<unsigned long long>(s.packets),
        static_cast<unsigned long long>(s.resyncs),
        static_cast<unsigned long long>(s.dropped_bytes),
        static_cast<unsigned long long>(es.starts));
    EXPECT_GT(s.packets, 50u);
    EXPECT_EQ(s.checksum_errors, 0u);
    EXPECT_EQ(es.starts, 1u);
  }
}
