// Unplug/replug, injected stream faults, slow replies, stalls, a 3.0 device, URI validation.
#include <gtest/gtest.h>

#include <cstring>

#include "core/error.hpp"
#include "core/uri.hpp"
#include "drivers/yost/yost_driver.hpp"
#include "yost_rig.hpp"

using namespace yost_test;
using steadyhand::yost_emu::Config;
using steadyhand::yost_emu::Faults;
using steadyhand::yost_emu::Stats;

namespace {

void unplug_replug(Via via) {
  Config cfg;
  cfg.sensors = 3;
  cfg.glove.motion = steadyhand::sim::Motion::Static;
  Rig r(cfg);
  r.make_tracker();
  r.add_all(via);
  ASSERT_EQ(sh_tracker_start(r.tracker), SH_OK);
  ASSERT_GE(wait_until([&] { return r.all_in_state(SH_SOURCE_CONNECTED); }, 10), 0)
      << r.status(0).last_error;
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  r.drain_events();
  for (int i = 0; i < 3; ++i) r.emu->unplug(i);
  double t_detect = wait_until([&] { return r.all_in_state(SH_SOURCE_DISCONNECTED); }, 5);
  ASSERT_GE(t_detect, 0) << "unplug not detected";
  std::printf("unplug detected after %.3f s; status: '%s'\n", t_detect, r.status(0).last_error);
  EXPECT_NE(std::string(r.status(0).last_error).find("unplugged"), std::string::npos);
  // While unplugged: CPU of the whole process (driver threads retry with back-off).
  const double c0 = process_cpu_s(), w0 = now_s();
  std::this_thread::sleep_for(std::chrono::seconds(2));
  const double cpu = (process_cpu_s() - c0) / (now_s() - w0);
  std::printf("process CPU while unplugged: %.2f %% of one core\n", 100.0 * cpu);
  EXPECT_LT(cpu, 0.10);
  for (int i = 0; i < 3; ++i) {
    sh_pose p{};
    sh_tracker_get_segment_pose(r.tracker, SH_HAND_RIGHT, kSeg[i], &p);
    EXPECT_TRUE(p.flags & SH_POSE_STALE) << "segment " << kSegName[i] << " not stale";
  }
  std::vector<uint64_t> before;
  for (int i = 0; i < 3; ++i) before.push_back(r.status(i).packets);
  for (int i = 0; i < 3; ++i) r.emu->replug(i);
  const double t_replug = now_s();
  double t_back = wait_until(
      [&] {
        for (int i = 0; i < 3; ++i) {
          if (r.status(i).state != SH_SOURCE_CONNECTED) return false;
          if (r.status(i).packets < before[static_cast<size_t>(i)] + 20) return false;
        }
        return true;
      },
      10);
  ASSERT_GE(t_back, 0) << "did not reconnect within 10 s: " << r.status(0).last_error;
  std::printf("reconnected and streaming again %.3f s after the replug\n", now_s() - t_replug);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  auto events = r.drain_events();
  for (int i = 0; i < 3; ++i) {
    sh_source_status s = r.status(i);
    EXPECT_EQ(s.reconnects, 1u);
    int disc = 0, conn = 0;
    for (const sh_event& e : events) {
      if (e.source != r.sources[static_cast<size_t>(i)]) continue;
      disc += e.type == SH_EVENT_SOURCE_DISCONNECTED;
      conn += e.type == SH_EVENT_SOURCE_CONNECTED;
    }
    EXPECT_EQ(disc, 1) << "source " << i;
    EXPECT_EQ(conn, 1) << "source " << i;
    sh_pose p{};
    sh_tracker_get_segment_pose(r.tracker, SH_HAND_RIGHT, kSeg[i], &p);
    EXPECT_FALSE(p.flags & SH_POSE_STALE);
    EXPECT_TRUE(p.flags & SH_POSE_ORIENTATION_VALID);
  }
}

}  // namespace

TEST(YostFaults, UnplugReplugTermios) { unplug_replug(Via::Termios); }
TEST(YostFaults, UnplugReplugLibserialport) { unplug_replug(Via::SerialPort); }

TEST(YostFaults, GarbageDroppedBytesBadChecksumsCountedExactly) {
  Config cfg;
  cfg.sensors = 3;
  cfg.glove.motion = steadyhand::sim::Motion::SlowRotation;
  Rig r(cfg);
  r.make_tracker();
  r.add_all(Via::Termios, "&stall_s=5");
  ASSERT_EQ(sh_tracker_start(r.tracker), SH_OK);
  ASSERT_GE(wait_until([&] { return r.all_in_state(SH_SOURCE_CONNECTED); }, 10), 0);
  // Sensor 0: garbage only; 1: checksums + drops; 2: all three kinds.
  Faults f[3];
  f[0].fault_every = 15; f[0].garbage = true; f[0].fault_limit = 20;
  f[1].fault_every = 15; f[1].checksum = true; f[1].drop = true; f[1].fault_limit = 20;
  f[2].fault_every = 10; f[2].garbage = f[2].checksum = f[2].drop = true; f[2].fault_limit = 30;
  for (int i = 0; i < 3; ++i) r.emu->set_faults(i, f[i]);
  ASSERT_GE(wait_until([&] {
              for (int i = 0; i < 3; ++i) {
                Stats s = r.emu->stats(i);
                if (s.garbage_bursts + s.checksum_faults + s.drop_faults < f[i].fault_limit) return false;
              }
              return true;
            }, 20), 0);
  // A few clean packets after the last fault end its resync; then hold the output and let
  // the driver catch up, so both sides can be compared at a quiet moment.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  for (int i = 0; i < 3; ++i) r.emu->pause_stream(i, true);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  for (int i = 0; i < 3; ++i) {
    Stats e = r.emu->stats(i);
    sh_source_status s = r.status(i);
    const uint64_t faults = e.garbage_bursts + e.checksum_faults + e.drop_faults;
    const uint64_t lost = e.packets - s.packets;
    std::printf("sensor %d: injected %llu garbage bursts (%llu bytes), %llu bad checksums, %llu "
                "dropped bytes; driver: %llu packets of %llu sent (lost %llu), checksum errors "
                "%llu, resyncs %llu, dropped bytes %llu, errors %llu\n",
                i, (unsigned long long)e.garbage_bursts, (unsigned long long)e.garbage_bytes,
                (unsigned long long)e.checksum_faults, (unsigned long long)e.drop_faults,
                (unsigned long long)s.packets, (unsigned long long)e.packets,
                (unsigned long long)lost, (unsigned long long)s.checksum_errors,
                (unsigned long long)s.resyncs, (unsigned long long)s.dropped_bytes,
                (unsigned long long)s.errors);
    EXPECT_LE(lost, faults);                                   // at most one per fault
    EXPECT_EQ(lost, e.checksum_faults + e.drop_faults);        // garbage costs nothing
    EXPECT_EQ(s.checksum_errors, e.checksum_faults + e.drop_faults);
    EXPECT_EQ(s.resyncs, faults);
    EXPECT_EQ(s.dropped_bytes, e.garbage_bytes + 44 * e.checksum_faults + 43 * e.drop_faults);
    EXPECT_EQ(s.errors, faults);
    EXPECT_EQ(s.state, SH_SOURCE_CONNECTED);
  }
}

TEST(YostFaults, SlowRepliesStillConnect) {
  Config cfg;
  cfg.sensors = 1;
  cfg.faults.reply_delay_ms = 250;
  Rig r(cfg);
  r.make_tracker();
  r.add_all(Via::Termios);
  ASSERT_EQ(sh_tracker_start(r.tracker), SH_OK);
  double t = wait_until([&] { return r.status(0).state == SH_SOURCE_CONNECTED; }, 15);
  ASSERT_GE(t, 0) << r.status(0).last_error;
  std::printf("connected with 250 ms reply latency in %.3f s\n", t);
  ASSERT_GE(wait_until([&] { return r.status(0).packets > 20; }, 5), 0);
}

TEST(YostFaults, StalledStreamIsRearmed) {
  Config cfg;
  cfg.sensors = 1;
  Rig r(cfg);
  r.make_tracker();
  r.add_all(Via::Termios);
  ASSERT_EQ(sh_tracker_start(r.tracker), SH_OK);
  ASSERT_GE(wait_until([&] { return r.status(0).state == SH_SOURCE_CONNECTED; }, 10), 0);
  Faults f;
  f.stall_every_ms = 100000;  // one stall, starting now + 100 s ... set below
  f.stall_every_ms = 300;
  f.stall_ms = 1200;
  r.emu->set_faults(0, f);
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  r.emu->set_faults(0, Faults{});  // the stall in progress runs out; no new ones
  Stats e0 = r.emu->stats(0);
  const uint64_t p0 = r.status(0).packets;
  ASSERT_GE(wait_until([&] { return r.status(0).packets > p0 + 100; }, 10), 0);
  Stats e1 = r.emu->stats(0);
  sh_source_status s = r.status(0);
  std::printf("stalls %llu; starts before %llu after %llu; errors %llu; last error '%s'\n",
              (unsigned long long)e1.stalls, (unsigned long long)e0.starts,
              (unsigned long long)e1.starts, (unsigned long long)s.errors, s.last_error);
  EXPECT_EQ(s.state, SH_SOURCE_CONNECTED);
}

TEST(YostFaults, ThreeZeroDeviceRefusedClearly) {
  Config cfg;
  cfg.sensors = 1;
  cfg.faults.v3_firmware = true;
  Rig r(cfg);
  r.make_tracker();
  r.add_all(Via::Termios);
  ASSERT_EQ(sh_tracker_start(r.tracker), SH_OK);
  double t = wait_until([&] { return r.status(0).state == SH_SOURCE_FAILED; }, 10);
  ASSERT_GE(t, 0) << "state " << r.status(0).state << ": " << r.status(0).last_error;
  std::printf("refused after %.3f s: %s\n", t, r.status(0).last_error);
  EXPECT_NE(std::string(r.status(0).last_error).find("3.0"), std::string::npos);
  bool error_event = false;
  for (const sh_event& e : r.drain_events()) error_event |= e.type == SH_EVENT_SOURCE_ERROR;
  EXPECT_TRUE(error_event);
}

TEST(YostFaults, RawDataWithScale) {
  Config cfg;
  cfg.sensors = 1;
  cfg.glove.motion = steadyhand::sim::Motion::Static;
  Rig r(cfg);
  r.make_tracker();
  char extra[160];
  std::snprintf(extra, sizeof extra, "&data=raw&raw_scale=%.9g,%.9g,%.9g",
                1.0 / steadyhand::yost_emu::kRawPerRadS, 1.0 / steadyhand::yost_emu::kRawPerG,
                1.0 / steadyhand::yost_emu::kRawPerGauss);
  r.add_all(Via::Termios, extra);
  ASSERT_EQ(sh_tracker_start(r.tracker), SH_OK);
  ASSERT_GE(wait_until([&] { return r.status(0).packets > 50; }, 10), 0) << r.status(0).last_error;
  sh_channel_state st = r.channel_state(0);
  double g = std::sqrt(st.accel_m_s2.x * st.accel_m_s2.x + st.accel_m_s2.y * st.accel_m_s2.y +
                       st.accel_m_s2.z * st.accel_m_s2.z);
  double m = std::sqrt(st.mag_uT.x * st.mag_uT.x + st.mag_uT.y * st.mag_uT.y + st.mag_uT.z * st.mag_uT.z);
  std::printf("raw path: |accel| %.3f m/s^2, |mag| %.2f uT\n", g, m);
  EXPECT_NEAR(g, 9.81, 0.1);
  EXPECT_NEAR(m, 48.0, 1.5);
}

TEST(YostUri, KeysValidated) {
  using steadyhand::Uri;
  using steadyhand::yost::parse_yost_uri;
  auto c = parse_yost_uri(Uri::parse(
      "yost:/dev/ttyACM0?hand=left&segment=index_proximal&baud=921600&rate_hz=100&transport=pty"));
  EXPECT_EQ(c.port, "/dev/ttyACM0");
  EXPECT_EQ(c.hand, SH_HAND_LEFT);
  EXPECT_EQ(c.segment, SH_SEGMENT_INDEX_PROXIMAL);
  EXPECT_EQ(c.baud, 921600);
  EXPECT_EQ(c.rate_hz, 100.0);
  EXPECT_EQ(c.transport, steadyhand::yost::TransportKind::Pty);
  EXPECT_EQ(c.name, "ttyACM0");
  auto expect_error = [](const std::string& uri, const std::string& needle) {
    try {
      parse_yost_uri(Uri::parse(uri));
      ADD_FAILURE() << uri << " accepted";
    } catch (const steadyhand::Error& e) {
      EXPECT_EQ(e.code(), SH_ERROR_URI);
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error("yost:/dev/ttyACM0?colour=red", "colour");
  expect_error("yost:/dev/ttyACM0?segment=elbow", "segment");
  expect_error("yost:/dev/ttyACM0?baud=12345", "baud");
  expect_error("yost:/dev/ttyACM0?rate_hz=5000", "rate_hz");
  expect_error("yost:/dev/ttyACM0?data=raw", "raw_scale");
  expect_error("yost:/dev/ttyACM0?raw_scale=1,1,1", "raw_scale");
  expect_error("yost:/dev/ttyACM0?transport=usb", "transport");
  expect_error("yost:", "port");
}

TEST(YostUri, NoSuchPortRetriesWithoutSpinning) {
  sh_tracker* t = nullptr;
  sh_tracker_desc d;
  sh_tracker_desc_init(&d);
  ASSERT_EQ(sh_tracker_create(&d, &t), SH_OK);
  sh_source_id id = 0;
  ASSERT_EQ(sh_tracker_add_source(t, "yost:/nonexistent/ttyACM9?segment=palm", &id), SH_OK);
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  const double c0 = process_cpu_s(), w0 = now_s();
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  const double cpu = (process_cpu_s() - c0) / (now_s() - w0);
  sh_source_status s{};
  s.struct_size = sizeof s;
  sh_tracker_get_source_status(t, id, &s);
  std::printf("absent port: state %d, '%s', CPU %.2f %%\n", s.state, s.last_error, 100 * cpu);
  EXPECT_EQ(s.state, SH_SOURCE_CONNECTING);
  EXPECT_NE(std::string(s.last_error).find("no such port"), std::string::npos);
  EXPECT_LT(cpu, 0.10);
  const double ts = now_s();
  sh_tracker_destroy(t);
  std::printf("stop took %.3f s\n", now_s() - ts);
  EXPECT_LT(now_s() - ts, 0.5);
}
