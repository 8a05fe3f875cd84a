// Unplug/replug, injected stream faults, slow replies, stalls, a 3.0 device, a sensor that
// never answers, URI validation. Every fault test writes its line to the robustness ledger.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <string>

#include "base/error.hpp"
#include "base/uri.hpp"
#include "common/robustness_log.hpp"
#include "drivers/yost/yost_driver.hpp"
#include "yost_rig.hpp"

using namespace yost_test;
using steadyhand::yost_emu::Config;
using steadyhand::yost_emu::Faults;
using steadyhand::yost_emu::Stats;

using steadyhand::testing::fmt;
using steadyhand::testing::LedgerLine;

namespace {

bool contains(const char* text, const std::string& needle) {
  return std::string(text).find(needle) != std::string::npos;
}

void unplug_replug(Via via) {
  LedgerLine led("yost");
  led.fault = via == Via::Termios ? "unplug and replug (termios transport)"
                                  : "unplug and replug (libserialport transport)";
  led.expected =
      "DISCONNECTED 'device unplugged', poses stale, CPU < 10 % while away, then "
      "CONNECTED and streaming with 1 reconnect, 1 DISCONNECTED + 1 CONNECTED event";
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
  led.injected = 3;
  double t_detect = wait_until([&] { return r.all_in_state(SH_SOURCE_DISCONNECTED); }, 5);
  std::vector<bool> detected(3);
  for (int i = 0; i < 3; ++i) {
    sh_source_status s = r.status(i);
    detected[static_cast<size_t>(i)] =
        s.state == SH_SOURCE_DISCONNECTED && contains(s.last_error, "unplugged");
  }
  led.observed =
      fmt("%d of 3 detected", static_cast<int>(std::count(detected.begin(), detected.end(), true)));
  ASSERT_GE(t_detect, 0) << "unplug not detected";
  std::printf("unplug detected after %.3f s; status: '%s'\n", t_detect, r.status(0).last_error);
  EXPECT_NE(std::string(r.status(0).last_error).find("unplugged"), std::string::npos);
  // While unplugged: CPU of the whole process (driver threads retry with back-off).
  const double c0 = process_cpu_s(), w0 = now_s();
  std::this_thread::sleep_for(std::chrono::seconds(2));
  const double cpu = (process_cpu_s() - c0) / (now_s() - w0);
  std::printf("process CPU while unplugged: %.2f %% of one core\n", 100.0 * cpu);
  led.observed = fmt("detected in %.3f s, CPU %.2f %% while unplugged", t_detect, 100.0 * cpu);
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
  const double back_s = now_s() - t_replug;
  if (t_back < 0) led.observed += ", not back within 10 s of the replug";
  ASSERT_GE(t_back, 0) << "did not reconnect within 10 s: " << r.status(0).last_error;
  std::printf("reconnected and streaming again %.3f s after the replug\n", back_s);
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
    if (detected[static_cast<size_t>(i)] && s.state == SH_SOURCE_CONNECTED && s.reconnects == 1 &&
        disc == 1 && conn == 1 && !(p.flags & SH_POSE_STALE)) {
      ++led.survived;
    }
  }
  led.observed =
      fmt("detected in %.3f s, CPU %.2f %% while unplugged, streaming again %.2f s "
          "after the replug",
          t_detect, 100.0 * cpu, back_s);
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
  f[0].fault_every = 15;
  f[0].garbage = true;
  f[0].fault_limit = 20;
  f[1].fault_every = 15;
  f[1].checksum = true;
  f[1].drop = true;
  f[1].fault_limit = 20;
  f[2].fault_every = 10;
  f[2].garbage = f[2].checksum = f[2].drop = true;
  f[2].fault_limit = 30;
  for (int i = 0; i < 3; ++i) r.emu->set_faults(i, f[i]);
  ASSERT_GE(wait_until(
                [&] {
                  for (int i = 0; i < 3; ++i) {
                    Stats s = r.emu->stats(i);
                    if (s.garbage_bursts + s.checksum_faults + s.drop_faults < f[i].fault_limit)
                      return false;
                  }
                  return true;
                },
                20),
            0);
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
    std::printf(
        "sensor %d: injected %llu garbage bursts (%llu bytes), %llu bad checksums, %llu "
        "dropped bytes; driver: %llu packets of %llu sent (lost %llu), checksum errors "
        "%llu, resyncs %llu, dropped bytes %llu, errors %llu\n",
        i, (unsigned long long)e.garbage_bursts, (unsigned long long)e.garbage_bytes,
        (unsigned long long)e.checksum_faults, (unsigned long long)e.drop_faults,
        (unsigned long long)s.packets, (unsigned long long)e.packets, (unsigned long long)lost,
        (unsigned long long)s.checksum_errors, (unsigned long long)s.resyncs,
        (unsigned long long)s.dropped_bytes, (unsigned long long)s.errors);
    // One ledger line per sensor (each carries its own mix of kinds). A fault survived when
    // its framing loss ended on a good packet (one resync each) with the sensor connected.
    static const char* const kMix[] = {"garbage bursts in the stream",
                                       "bad checksums and dropped bytes in stream packets",
                                       "garbage, bad checksums and dropped bytes mixed"};
    LedgerLine led("yost");
    led.fault = kMix[i];
    led.expected =
        "each fault counted exactly (resyncs, checksum errors, dropped bytes, errors), "
        "at most the faulty packet lost, CONNECTED throughout";
    led.injected = faults;
    led.survived = s.state == SH_SOURCE_CONNECTED ? std::min<uint64_t>(s.resyncs, faults) : 0;
    // Intact packets the driver did not deliver (a corrupted packet is always lost).
    led.lost_samples =
        static_cast<int64_t>(lost) - static_cast<int64_t>(e.checksum_faults + e.drop_faults);
    led.observed =
        fmt("%llu resyncs, %llu checksum errors, %llu dropped bytes (%llu garbage), %llu "
            "errors; %llu of %llu packets lost",
            (unsigned long long)s.resyncs, (unsigned long long)s.checksum_errors,
            (unsigned long long)s.dropped_bytes, (unsigned long long)e.garbage_bytes,
            (unsigned long long)s.errors, (unsigned long long)lost, (unsigned long long)e.packets);
    EXPECT_LE(lost, faults);                             // at most one per fault
    EXPECT_EQ(lost, e.checksum_faults + e.drop_faults);  // garbage costs nothing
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
  LedgerLine led("yost");
  led.fault = "every command reply 250 ms late";
  led.expected = "CONNECTED (default 1000 ms reply timeout) and streaming";
  Rig r(cfg);
  r.make_tracker();
  r.add_all(Via::Termios);
  ASSERT_EQ(sh_tracker_start(r.tracker), SH_OK);
  led.injected = static_cast<uint64_t>(r.emu->sensor_count());
  double t = wait_until([&] { return r.status(0).state == SH_SOURCE_CONNECTED; }, 15);
  led.observed = t < 0 ? std::string("not connected within 15 s: ") + r.status(0).last_error
                       : fmt("connected in %.3f s", t);
  ASSERT_GE(t, 0) << r.status(0).last_error;
  std::printf("connected with 250 ms reply latency in %.3f s\n", t);
  double t_stream = wait_until([&] { return r.status(0).packets > 20; }, 5);
  sh_source_status s = r.status(0);
  if (t_stream >= 0 && s.state == SH_SOURCE_CONNECTED) led.survived = 1;
  led.observed = fmt("connected in %.3f s after %llu replies, %llu packets streamed", t,
                     (unsigned long long)r.emu->stats(0).commands, (unsigned long long)s.packets);
  ASSERT_GE(t_stream, 0);
}

TEST(YostFaults, StalledStreamIsRearmed) {
  Config cfg;
  cfg.sensors = 1;
  Rig r(cfg);
  r.make_tracker();
  r.add_all(Via::Termios);
  ASSERT_EQ(sh_tracker_start(r.tracker), SH_OK);
  ASSERT_GE(wait_until([&] { return r.status(0).state == SH_SOURCE_CONNECTED; }, 10), 0);
  LedgerLine led("yost");
  led.fault = "stream stalled 1.2 s (sensor silent, port open)";
  led.expected = "stall counted in errors, stream re-armed (a new start command), CONNECTED";
  Faults f;
  f.stall_every_ms = 300;  // the first stall starts 300 ms from now ...
  f.stall_ms = 1200;
  r.emu->set_faults(0, f);
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  r.emu->set_faults(0, Faults{});  // ... and runs out; no new ones
  Stats e0 = r.emu->stats(0);
  const uint64_t p0 = r.status(0).packets;
  const uint64_t errors0 = r.status(0).errors;
  double t_resume = wait_until([&] { return r.status(0).packets > p0 + 100; }, 10);
  Stats e1 = r.emu->stats(0);
  sh_source_status s = r.status(0);
  led.injected = e1.stalls;
  const uint64_t rearms = e1.starts - e0.starts;
  if (t_resume >= 0 && s.state == SH_SOURCE_CONNECTED && s.errors > errors0) {
    led.survived = std::min(e1.stalls, rearms);
  }
  led.observed =
      fmt("%llu re-arm(s), errors +%llu, 100 packets again %.2f s after the stall "
          "began; last error '%s'",
          (unsigned long long)rearms, (unsigned long long)(s.errors - errors0),
          t_resume < 0 ? -1.0 : t_resume + 0.1, s.last_error);
  ASSERT_GE(t_resume, 0);
  std::printf("stalls %llu; starts before %llu after %llu; errors %llu; last error '%s'\n",
              (unsigned long long)e1.stalls, (unsigned long long)e0.starts,
              (unsigned long long)e1.starts, (unsigned long long)s.errors, s.last_error);
  EXPECT_EQ(s.state, SH_SOURCE_CONNECTED);
  EXPECT_GE(rearms, 1u);
  EXPECT_GT(s.errors, errors0);
}

TEST(YostFaults, ThreeZeroDeviceRefusedClearly) {
  Config cfg;
  cfg.sensors = 1;
  cfg.faults.v3_firmware = true;
  LedgerLine led("yost");
  led.fault = "a 3-Space 3.0 device on the port";
  led.expected = "FAILED with a last_error naming 3.0, one SOURCE_ERROR event";
  Rig r(cfg);
  r.make_tracker();
  r.add_all(Via::Termios);
  ASSERT_EQ(sh_tracker_start(r.tracker), SH_OK);
  led.injected = 1;
  double t = wait_until([&] { return r.status(0).state == SH_SOURCE_FAILED; }, 10);
  const sh_source_status s = r.status(0);
  int error_events = 0;
  for (const sh_event& e : r.drain_events()) error_events += e.type == SH_EVENT_SOURCE_ERROR;
  if (t >= 0 && contains(s.last_error, "3.0") && error_events == 1) led.survived = 1;
  led.observed =
      fmt("state %d after %.3f s, %d error event(s): '%s'", s.state, t, error_events, s.last_error);
  ASSERT_GE(t, 0) << "state " << s.state << ": " << s.last_error;
  std::printf("refused after %.3f s: %s\n", t, s.last_error);
  EXPECT_TRUE(contains(s.last_error, "3.0"));
  EXPECT_EQ(error_events, 1);
}

TEST(YostFaults, SensorThatNeverAnswersIsReportedAndRetried) {
  // The pty is there and takes every byte, but the sensor never replies and never streams.
  // Silence is no proof that it is not a 3-Space sensor (booting, resetting, hung): the
  // driver reports it in the status without an event (sh_tracker_start: "devices that cannot
  // be opened report it in their status and retry"), counts it once, keeps retrying with
  // back-off without spinning, and connects when the sensor answers again.
  Config cfg;
  cfg.sensors = 1;
  cfg.glove.motion = steadyhand::sim::Motion::Static;
  cfg.faults.mute = true;
  LedgerLine led("yost");
  led.fault = "a sensor that never answers (mute)";
  led.expected =
      "CONNECTING with last_error 'no reply' naming the port, errors counted once, no "
      "event, CPU < 10 % while retrying; CONNECTED and streaming once it answers";
  Rig r(cfg);
  r.make_tracker();
  r.add_all(Via::Termios, "&timeout_ms=100");
  const std::string port = r.port(0, Via::Termios);
  ASSERT_EQ(sh_tracker_start(r.tracker), SH_OK);
  led.injected = 1;
  double t_report = wait_until([&] { return contains(r.status(0).last_error, "no reply"); }, 5);
  led.observed = fmt("not reported within 5 s: '%s'", r.status(0).last_error);
  ASSERT_GE(t_report, 0) << "state " << r.status(0).state << ": " << r.status(0).last_error;
  sh_source_status s = r.status(0);
  std::printf("mute sensor reported after %.3f s: state %d, errors %llu, '%s'\n", t_report, s.state,
              (unsigned long long)s.errors, s.last_error);
  const bool reported = s.state == SH_SOURCE_CONNECTING && contains(s.last_error, port);
  EXPECT_EQ(s.state, SH_SOURCE_CONNECTING);
  EXPECT_TRUE(contains(s.last_error, port)) << s.last_error;
  // Retrying: the driver keeps talking to it (the sensor throws the bytes away) at a few
  // attempts a second, with the whole process nearly idle.
  const uint64_t ignored0 = r.emu->stats(0).ignored_bytes;
  const double c0 = process_cpu_s(), w0 = now_s();
  std::this_thread::sleep_for(std::chrono::seconds(2));
  const double cpu = (process_cpu_s() - c0) / (now_s() - w0);
  const uint64_t ignored1 = r.emu->stats(0).ignored_bytes;
  s = r.status(0);
  std::printf(
      "while mute: CPU %.2f %% of one core, %llu host bytes ignored in 2 s (%llu in all), "
      "errors %llu, state %d\n",
      100.0 * cpu, (unsigned long long)(ignored1 - ignored0), (unsigned long long)ignored1,
      (unsigned long long)s.errors, s.state);
  EXPECT_LT(cpu, 0.10);
  EXPECT_GT(ignored1, ignored0) << "the driver stopped retrying";
  EXPECT_EQ(s.errors, 1u) << "a repeated connect failure must be counted once";
  EXPECT_EQ(s.state, SH_SOURCE_CONNECTING);
  EXPECT_EQ(s.packets, 0u);
  int early_events = 0;
  for (const sh_event& e : r.drain_events()) {
    early_events += e.type == SH_EVENT_SOURCE_CONNECTED || e.type == SH_EVENT_SOURCE_ERROR ||
                    e.type == SH_EVENT_SOURCE_DISCONNECTED;
  }
  EXPECT_EQ(early_events, 0);
  const bool retried_quietly = ignored1 > ignored0 && cpu < 0.10 && s.errors == 1 &&
                               s.state == SH_SOURCE_CONNECTING && early_events == 0;
  led.observed =
      fmt("reported after %.2f s, CPU %.2f %% while retrying, errors %llu; not "
          "answering again within 8 s",
          t_report, 100.0 * cpu, (unsigned long long)s.errors);
  // The sensor answers again.
  r.emu->set_faults(0, Faults{});
  const double t_clear = now_s();
  double t_conn = wait_until([&] { return r.status(0).state == SH_SOURCE_CONNECTED; }, 8);
  ASSERT_GE(t_conn, 0) << r.status(0).last_error;
  ASSERT_GE(wait_until([&] { return r.status(0).packets > 50; }, 5), 0);
  const double t_stream = now_s() - t_clear;
  s = r.status(0);
  int connected = 0, errors = 0;
  for (const sh_event& e : r.drain_events()) {
    connected += e.type == SH_EVENT_SOURCE_CONNECTED;
    errors += e.type == SH_EVENT_SOURCE_ERROR;
  }
  std::printf(
      "answering again: CONNECTED %.3f s later, 50 packets after %.3f s; serial %s, "
      "reconnects %llu, errors %llu\n",
      t_conn, t_stream, r.channel_info(0).serial, (unsigned long long)s.reconnects,
      (unsigned long long)s.errors);
  EXPECT_EQ(connected, 1);
  EXPECT_EQ(errors, 0);
  EXPECT_EQ(s.errors, 1u);
  EXPECT_EQ(s.reconnects, 0u) << "the first connection is no reconnect";
  if (reported && retried_quietly && connected == 1 && s.state == SH_SOURCE_CONNECTED)
    led.survived = 1;
  led.observed =
      fmt("reported after %.2f s ('no reply', port named), CPU %.2f %% while retrying, "
          "errors %llu; CONNECTED %.2f s after it answered, streaming after %.2f s",
          t_report, 100.0 * cpu, (unsigned long long)s.errors, t_conn, t_stream);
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
  double m =
      std::sqrt(st.mag_uT.x * st.mag_uT.x + st.mag_uT.y * st.mag_uT.y + st.mag_uT.z * st.mag_uT.z);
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
  LedgerLine led("yost");
  led.fault = "no such port (absent device node)";
  led.expected = "CONNECTING with 'no such port', CPU < 10 % while retrying, stop < 0.5 s";
  sh_tracker* t = nullptr;
  sh_tracker_desc d;
  sh_tracker_desc_init(&d);
  ASSERT_EQ(sh_tracker_create(&d, &t), SH_OK);
  sh_source_id id = 0;
  ASSERT_EQ(sh_tracker_add_source(t, "yost:/nonexistent/ttyACM9?segment=palm", &id), SH_OK);
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  led.injected = 1;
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
  const double stop_s = now_s() - ts;
  std::printf("stop took %.3f s\n", stop_s);
  EXPECT_LT(stop_s, 0.5);
  if (s.state == SH_SOURCE_CONNECTING && contains(s.last_error, "no such port") && cpu < 0.10 &&
      stop_s < 0.5) {
    led.survived = 1;
  }
  led.observed = fmt("state %d, '%s', CPU %.2f %% while retrying, stop in %.3f s", s.state,
                     s.last_error, 100.0 * cpu, stop_s);
}
