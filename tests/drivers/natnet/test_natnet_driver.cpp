// The NatNet driver end to end on loopback: emulator (its own encoder) -> UDP -> driver
// (parser, clock alignment) -> a recording SourceContext. Also URI validation, faults,
// occlusion, server stop / restart (also as another NatNet version) and a multicast run inside
// a private network namespace. Every fault test writes its line to the robustness ledger.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <net/if.h>
#include <net/route.h>
#include <netinet/in.h>
#include <sched.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#include "base/clock.hpp"
#include "base/error.hpp"
#include "base/udp_socket.hpp"
#include "common/robustness_log.hpp"
#include "drivers/natnet/natnet_driver.hpp"
#include "drivers/natnet/natnet_helpers.hpp"
#include "natnet/natnet_emulator.hpp"

using namespace steadyhand;
using natnet_emu::Emulator;
using natnet_emu::EmulatorConfig;
using natnet_emu::Fault;
using natnet_emu::ScenePose;
using natnet_emu::Ver;
using natnet_test::RecordingContext;

using steadyhand::testing::fmt;
using steadyhand::testing::LedgerLine;

namespace {

double since_s(int64_t t_ns) { return static_cast<double>(monotonic_ns() - t_ns) * 1e-9; }

// A moving wrist: a 0.2 m circle at 0.5 Hz (0.63 m/s) plus a slow yaw.
ScenePose circle(double t) {
  ScenePose p;
  const double w = 2 * 3.14159265358979 * 0.5;
  p.position_m = {0.2 * std::cos(w * t), 1.0 + 0.05 * std::sin(2 * w * t),
                  -0.3 + 0.2 * std::sin(w * t)};
  const double yaw = 0.3 * t;
  p.orientation = {0, std::sin(yaw / 2), 0, std::cos(yaw / 2)};
  return p;
}

EmulatorConfig emu_config(Ver v) {
  EmulatorConfig c;
  c.command_port = 0;
  c.data_port = 0;
  c.natnet_version = v;
  c.pose = circle;
  return c;
}

struct DriverRun {
  RecordingContext ctx;
  std::unique_ptr<Driver> driver;
  std::thread thread;
  std::string failure;
  std::atomic<bool> finished{false};

  explicit DriverRun(const std::string& uri) {
    driver = natnet::make_natnet_driver(Uri::parse(uri));
    driver->declare(ctx);
    thread = std::thread([this] {
      try {
        driver->run(ctx);
      } catch (const std::exception& e) {
        failure = e.what();
      }
      finished = true;
    });
  }
  ~DriverRun() { stop(); }
  void stop() {
    ctx.request_stop();
    if (thread.joinable()) thread.join();
  }
  bool wait_samples(size_t n, double timeout_s) {
    return ctx.wait_until([&] { return ctx.sample_count() >= n; }, timeout_s);
  }
  bool wait_state(sh_source_state s, double timeout_s) {
    return ctx.wait_until([&] { return ctx.state() == s; }, timeout_s);
  }
};

std::string uri_for(const Emulator& emu, const std::string& extra = "") {
  return "natnet://127.0.0.1:" + std::to_string(emu.command_port()) + "?timeout_s=1" + extra;
}

struct Accuracy {
  size_t n = 0;
  size_t worst_index = 0;    ///< tracked-sample index of the largest error
  double max_err_all_m = 0;  ///< including the clock-sync warm-up
  double max_err_m = 0, mean_err_m = 0;
  double mean_latency_ms = 0, max_latency_ms = 0;
  double rate_hz = 0;
};

// Compares every tracked sample with the emulator's truth at the sample's own time. The
// first kWarmupNs of samples are excluded from max_err_m (the optical clock offset is a
// running minimum and needs a few frames to converge when the first datagrams are delayed,
// e.g. on a loaded machine); max_err_all_m includes them.
constexpr int64_t kWarmupNs = 250000000;

Accuracy measure(const std::vector<RecordingContext::Sample>& samples, const Emulator& emu,
                 int marker = -1) {
  Accuracy a;
  int64_t first = 0, last = 0;
  size_t index = 0;
  int64_t t_first = samples.empty() ? 0 : samples.front().s.time_ns;
  for (const auto& s : samples) {
    if (!s.s.tracked) continue;
    ++index;
    double t = static_cast<double>(s.s.time_ns - emu.start_ns()) * 1e-9;
    std::array<double, 3> truth =
        marker < 0 ? emu.truth_at(t).position_m : emu.marker_truth_at(marker, t);
    double e = std::sqrt(std::pow(s.s.position_m.x() - truth[0], 2) +
                         std::pow(s.s.position_m.y() - truth[1], 2) +
                         std::pow(s.s.position_m.z() - truth[2], 2));
    a.max_err_all_m = std::max(a.max_err_all_m, e);
    if (s.s.time_ns - t_first < kWarmupNs) continue;
    if (e > a.max_err_m) a.worst_index = index;
    a.max_err_m = std::max(a.max_err_m, e);
    a.mean_err_m += e;
    double lat = static_cast<double>(s.pushed_ns - s.s.time_ns) * 1e-6;
    a.mean_latency_ms += lat;
    a.max_latency_ms = std::max(a.max_latency_ms, lat);
    if (a.n == 0) first = s.s.time_ns;
    last = s.s.time_ns;
    ++a.n;
  }
  if (a.n) {
    a.mean_err_m /= static_cast<double>(a.n);
    a.mean_latency_ms /= static_cast<double>(a.n);
  }
  if (a.n > 1)
    a.rate_hz = static_cast<double>(a.n - 1) / (static_cast<double>(last - first) * 1e-9);
  return a;
}

void print(const char* what, const Accuracy& a) {
  std::printf(
      "%s: %zu samples at %.1f Hz, position error mean %.4f mm max %.4f mm (sample %zu; "
      "%.4f mm including the first 0.25 s), exposure->push latency mean %.2f ms max %.2f ms\n",
      what, a.n, a.rate_hz, a.mean_err_m * 1e3, a.max_err_m * 1e3, a.worst_index,
      a.max_err_all_m * 1e3, a.mean_latency_ms, a.max_latency_ms);
}

void end_to_end(Ver v, const std::string& extra, int marker = -1) {
  Emulator emu(emu_config(v));
  emu.start();
  DriverRun run(uri_for(emu, extra));
  ASSERT_TRUE(run.wait_samples(300, 10))
      << "samples: " << run.ctx.sample_count() << ", last error: " << run.ctx.last_error();
  run.stop();
  EXPECT_TRUE(run.failure.empty()) << run.failure;
  Accuracy a = measure(run.ctx.samples(), emu, marker);
  std::string name = "NatNet " + std::to_string(v[0]) + "." + std::to_string(v[1]) + extra;
  print(name.c_str(), a);
  EXPECT_GE(a.n, 240u);
  EXPECT_LT(a.max_err_m, 0.001);
  EXPECT_GT(a.rate_hz, 100);
  EXPECT_LT(a.rate_hz, 140);
  EXPECT_EQ(run.ctx.counters().malformed_packets.load(), 0u);
  EXPECT_EQ(run.ctx.counters().dropped_frames.load(), 0u);
  EXPECT_EQ(run.ctx.device(),
            v[0] == 3 ? "Motive 2.3.0.0" : (v[1] == 1 ? "Motive 3.1.0.0" : run.ctx.device()));
  EXPECT_EQ(run.ctx.firmware(),
            "NatNet " + std::to_string(v[0]) + "." + std::to_string(v[1]) + ".0.0");
  auto states = run.ctx.states();
  ASSERT_GE(states.size(), 2u);
  EXPECT_EQ(states[0], SH_SOURCE_CONNECTING);
  EXPECT_EQ(states[1], SH_SOURCE_CONNECTED);
  EXPECT_GT(emu.stats().keep_alives, 0u);
  EXPECT_GE(emu.stats().model_def_requests, 1u);
}

}  // namespace

// ---- URI ------------------------------------------------------------------------------

TEST(NatNetUri, DefaultsAndKeys) {
  auto o = natnet::parse_natnet_options(Uri::parse("natnet://10.0.0.5"));
  EXPECT_EQ(o.host, "10.0.0.5");
  EXPECT_EQ(o.command_port, 1510);
  EXPECT_EQ(o.mode, natnet::NatNetOptions::Mode::Auto);
  EXPECT_EQ(o.target, natnet::NatNetOptions::Target::FirstRigidBody);
  EXPECT_EQ(o.hand, SH_HAND_RIGHT);
  auto p = natnet::parse_natnet_options(Uri::parse(
      "natnet://"
      "motive.local:1600?mode=multicast&group=239.1.2.3&data_port=1600&interface=192.168.1.4"
      "&marker=0x00010002&hand=left&offset=0.01,-0.02,0.03&up=z&timeout_s=5"));
  EXPECT_EQ(p.command_port, 1600);
  EXPECT_EQ(p.mode, natnet::NatNetOptions::Mode::Multicast);
  EXPECT_EQ(*p.data_port, 1600);
  EXPECT_EQ(p.target, natnet::NatNetOptions::Target::Marker);
  EXPECT_EQ(p.target_id, 0x00010002);
  EXPECT_EQ(p.hand, SH_HAND_LEFT);
  EXPECT_FLOAT_EQ(p.offset_m.y(), -0.02f);
  EXPECT_TRUE(p.z_up);
  EXPECT_EQ(natnet::parse_natnet_options(Uri::parse("natnet://h?rigid_body=7")).target_id, 7);
  EXPECT_EQ(natnet::parse_natnet_options(Uri::parse("natnet://h?rigid_body=Hand")).target_name,
            "Hand");
}

TEST(NatNetUri, ErrorsNameTheKey) {
  struct C {
    const char* uri;
    const char* expect;
  } cases[] = {
      {"natnet://h?colour=red", "colour"},
      {"natnet://h?mode=broadcast", "mode"},
      {"natnet://h?group=10.0.0.1", "group"},
      {"natnet://h?interface=eth0", "interface"},
      {"natnet://h?marker=abc", "marker"},
      {"natnet://h?rigid_body=1&marker=2", "rigid_body"},
      {"natnet://h?offset=1,2", "offset"},
      {"natnet://h?offset=0,0,5", "offset"},
      {"natnet://h?data_port=0", "data_port"},
      {"natnet://h?hand=both", "hand"},
      {"natnet:", "natnet://"},
      {"natnet://h/path", "path"},
  };
  for (const C& c : cases) {
    try {
      natnet::make_natnet_driver(Uri::parse(c.uri));
      ADD_FAILURE() << c.uri << " accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), SH_ERROR_URI) << c.uri;
      EXPECT_NE(std::string(e.what()).find(c.expect), std::string::npos) << e.what();
    }
  }
}

TEST(NatNetUri, DeclaresOneWristChannel) {
  RecordingContext ctx;
  auto d =
      natnet::make_natnet_driver(Uri::parse("natnet://h?marker=65537&hand=left&offset=0,0,0.05"));
  d->declare(ctx);
  auto ch = ctx.channels();
  ASSERT_EQ(ch.size(), 1u);
  EXPECT_EQ(ch[0].kind, SH_CHANNEL_POSITION);
  EXPECT_EQ(ch[0].hand, SH_HAND_LEFT);
  EXPECT_EQ(ch[0].segment, SH_SEGMENT_WRIST);
  EXPECT_FLOAT_EQ(ch[0].marker_to_wrist_m.z(), 0.05f);
  RecordingContext ctx2;
  natnet::make_natnet_driver(Uri::parse("natnet://h?rigid_body=Hand"))->declare(ctx2);
  EXPECT_EQ(ctx2.channels().at(0).kind, SH_CHANNEL_RIGID_BODY);
  EXPECT_EQ(ctx2.channels().at(0).name, "Hand");
}

// ---- end to end, unicast on 127.0.0.1 ------------------------------------------------------

TEST(NatNetEndToEnd, Unicast41) { end_to_end(Ver{4, 1, 0, 0}, ""); }
TEST(NatNetEndToEnd, Unicast31) { end_to_end(Ver{3, 1, 0, 0}, ""); }
TEST(NatNetEndToEnd, Unicast30And40And42) {
  end_to_end(Ver{3, 0, 0, 0}, "&rigid_body=1");
  end_to_end(Ver{4, 0, 0, 0}, "&rigid_body=Hand");
  end_to_end(Ver{4, 2, 0, 0}, "&rigid_body=Hand");
}
TEST(NatNetEndToEnd, LabeledMarker41) { end_to_end(Ver{4, 1, 0, 0}, "&marker=0x00010001", 0); }
TEST(NatNetEndToEnd, LabeledMarker31) { end_to_end(Ver{3, 1, 0, 0}, "&marker=65537", 0); }

TEST(NatNetEndToEnd, RigidBodyOrientationAndZUp) {
  Emulator emu(emu_config(Ver{4, 1, 0, 0}));
  emu.start();
  DriverRun run(uri_for(emu, "&up=z"));
  ASSERT_TRUE(run.wait_samples(90, 10));
  run.stop();
  // Compared at the sample's own time, after the clock offset's warm-up (see measure()):
  // before it, a delayed first datagram shifts the time, so a moving body seems displaced.
  const auto samples = run.ctx.samples();
  int compared = 0;
  for (const auto& s : samples) {
    ASSERT_TRUE(s.s.has_orientation);
    if (s.s.time_ns - samples.front().s.time_ns < kWarmupNs) continue;
    ++compared;
    double t = static_cast<double>(s.s.time_ns - emu.start_ns()) * 1e-9;
    ScenePose p = emu.truth_at(t);
    // Z-up stream (x, y, z) -> Y-up (x, z, -y).
    EXPECT_NEAR(s.s.position_m.y(), p.position_m[2], 1e-3);
    EXPECT_NEAR(s.s.position_m.z(), -p.position_m[1], 1e-3);
    EXPECT_NEAR(s.s.orientation.x(), p.orientation[0], 1e-3);
    EXPECT_NEAR(s.s.orientation.y(), p.orientation[2], 1e-3);
    EXPECT_NEAR(s.s.orientation.z(), -p.orientation[1], 1e-3);
  }
  EXPECT_GE(compared, 30);
}

// ---- robustness -----------------------------------------------------------------------

TEST(NatNetRobustness, EveryFaultIsCountedAndStreamingContinues) {
  Emulator emu(emu_config(Ver{4, 1, 0, 0}));
  emu.start();
  DriverRun run(uri_for(emu));
  ASSERT_TRUE(run.wait_samples(30, 10));
  const Fault faults[] = {Fault::Truncate,       Fault::TruncateConsistent,
                          Fault::Oversize,       Fault::OversizeConsistent,
                          Fault::WrongVersion,   Fault::LyingCount,
                          Fault::NegativeCount,  Fault::BadSectionSize,
                          Fault::UnknownMessage, Fault::Garbage,
                          Fault::Empty};
  // One kind at a time, three datagrams each: counted, and good frames decode right after.
  for (Fault f : faults) {
    LedgerLine led("natnet");
    led.fault = std::string("hostile frame datagram: ") + natnet_emu::fault_name(f);
    led.expected =
        "each counted in malformed_packets and errors, the next good frame decodes, "
        "CONNECTED";
    const uint64_t sent0 = emu.stats().faults_sent;
    const uint64_t m0 = run.ctx.counters().malformed_packets.load();
    const int64_t t0 = monotonic_ns();
    emu.inject(f, 3);
    const bool counted = run.ctx.wait_until(
        [&] { return run.ctx.counters().malformed_packets.load() >= m0 + 3; }, 3);
    const double counted_s = since_s(t0);
    const size_t n = run.ctx.sample_count();
    const bool resumed = counted && run.wait_samples(n + 2, 3);
    const uint64_t sent = emu.stats().faults_sent - sent0;
    const uint64_t got = run.ctx.counters().malformed_packets.load() - m0;
    led.injected = sent;
    if (resumed && run.ctx.state() == SH_SOURCE_CONNECTED) led.survived = std::min(got, sent);
    led.observed = fmt("%llu of %llu counted within %.3f s, %s; last error '%s'",
                       static_cast<unsigned long long>(got), static_cast<unsigned long long>(sent),
                       counted_s, resumed ? "good frames decoded again" : "no sample after",
                       run.ctx.last_error().c_str());
    EXPECT_TRUE(counted) << natnet_emu::fault_name(f) << ": " << got << " counted";
    EXPECT_TRUE(resumed) << natnet_emu::fault_name(f);
  }
  const uint64_t expected = 3 * (sizeof faults / sizeof faults[0]);
  ASSERT_TRUE(run.ctx.wait_until(
      [&] { return run.ctx.counters().malformed_packets.load() >= expected; }, 10))
      << run.ctx.counters().malformed_packets.load();
  size_t before = run.ctx.sample_count();
  ASSERT_TRUE(run.wait_samples(before + 60, 5)) << "no samples after the faults";
  run.stop();
  std::printf(
      "faults sent %llu, malformed counted %llu, errors %llu, dropped frames %llu; "
      "last error: %s\n",
      static_cast<unsigned long long>(emu.stats().faults_sent),
      static_cast<unsigned long long>(run.ctx.counters().malformed_packets.load()),
      static_cast<unsigned long long>(run.ctx.counters().errors.load()),
      static_cast<unsigned long long>(run.ctx.counters().dropped_frames.load()),
      run.ctx.last_error().c_str());
  EXPECT_EQ(run.ctx.counters().malformed_packets.load(), expected);
  EXPECT_GE(run.ctx.counters().errors.load(), expected);
  // Faulty frames replace good ones: they show as gaps in the frame numbering.
  EXPECT_GE(run.ctx.counters().dropped_frames.load(), expected - 3);
  EXPECT_LE(run.ctx.counters().dropped_frames.load(), expected);
  Accuracy a = measure(run.ctx.samples(), emu);
  EXPECT_LT(a.max_err_m, 0.001);
  EXPECT_EQ(run.ctx.state(), SH_SOURCE_CONNECTED);
}

TEST(NatNetRobustness, OcclusionReportsUntrackedAndResumes) {
  for (const char* target : {"", "&marker=0x00010001"}) {
    SCOPED_TRACE(target);
    LedgerLine led("natnet");
    led.fault = *target ? "occluded labeled marker (occluded flag)"
                        : "occluded rigid body (tracking-valid bit clear)";
    led.expected =
        "samples tracked = false holding the last tracked position (not the origin), "
        "no orientation, tracked again after, CONNECTED";
    Emulator emu(emu_config(Ver{4, 1, 0, 0}));
    emu.start();
    DriverRun run(uri_for(emu, target));
    ASSERT_TRUE(run.wait_samples(20, 10));
    emu.set_occluded(true);
    led.injected = 1;
    const int64_t t_occ = monotonic_ns();
    ASSERT_TRUE(run.ctx.wait_until(
        [&] {
          auto s = run.ctx.samples();
          return std::count_if(s.begin(), s.end(), [](const auto& x) { return !x.s.tracked; }) >=
                 20;
        },
        5));
    const double occ_s = since_s(t_occ);
    auto s = run.ctx.samples();
    auto first_untracked =
        std::find_if(s.begin(), s.end(), [](const auto& x) { return !x.s.tracked; });
    ASSERT_NE(first_untracked, s.begin());
    // The held position is the last tracked one, never the origin.
    const bool held = first_untracked->s.position_m == (first_untracked - 1)->s.position_m &&
                      first_untracked->s.position_m.norm() > 0.5f &&
                      !first_untracked->s.has_orientation;
    EXPECT_EQ(first_untracked->s.position_m, (first_untracked - 1)->s.position_m);
    EXPECT_GT(first_untracked->s.position_m.norm(), 0.5f);
    EXPECT_FALSE(first_untracked->s.has_orientation);
    led.observed = fmt("20 untracked samples within %.3f s, position %s; not tracked again", occ_s,
                       held ? "held" : "NOT held");
    emu.set_occluded(false);
    const int64_t t_clear = monotonic_ns();
    size_t n = run.ctx.sample_count();
    const bool resumed = run.ctx.wait_until(
        [&] {
          auto t = run.ctx.samples();
          return t.size() > n + 10 && t.back().s.tracked;
        },
        5);
    const double resume_s = since_s(t_clear);
    if (held && resumed && run.ctx.state() == SH_SOURCE_CONNECTED) led.survived = 1;
    led.observed =
        fmt("20 untracked samples within %.3f s, last position held (|p| = %.3f m), "
            "tracked again %.3f s after the markers came back",
            occ_s, static_cast<double>(first_untracked->s.position_m.norm()), resume_s);
    ASSERT_TRUE(resumed);
    EXPECT_EQ(run.ctx.state(), SH_SOURCE_CONNECTED);
    run.stop();
  }
}

TEST(NatNetRobustness, StoppedStreamDisconnectsAndResumes) {
  Emulator emu(emu_config(Ver{4, 1, 0, 0}));
  emu.start();
  DriverRun run(uri_for(emu));
  ASSERT_TRUE(run.wait_samples(20, 10));
  LedgerLine led("natnet");
  led.fault = "stopped stream (server answers commands, sends no frames)";
  led.expected =
      "DISCONNECTED 'no frames' after timeout_s (1 s), CONNECTED again with a "
      "reconnect when frames resume";
  const int64_t t_stop = monotonic_ns();
  emu.set_streaming(false);
  led.injected = 1;
  const bool detected = run.wait_state(SH_SOURCE_DISCONNECTED, 5);
  const double detect_s = static_cast<double>(monotonic_ns() - t_stop) * 1e-9;
  const std::string reason = run.ctx.last_error();
  led.observed = fmt("not DISCONNECTED within 5 s: '%s'", reason.c_str());
  ASSERT_TRUE(detected);
  EXPECT_NE(reason.find("no frames"), std::string::npos) << reason;
  emu.set_streaming(true);
  const int64_t t_resume = monotonic_ns();
  size_t n = run.ctx.sample_count();
  const bool resumed = run.wait_samples(n + 20, 10);
  const double resume_s = static_cast<double>(monotonic_ns() - t_resume) * 1e-9;
  const uint64_t reconnects = run.ctx.counters().reconnects.load();
  if (reason.find("no frames") != std::string::npos && resumed &&
      run.ctx.state() == SH_SOURCE_CONNECTED && reconnects >= 1) {
    led.survived = 1;
  }
  led.observed =
      fmt("DISCONNECTED after %.2f s ('%s'), 20 samples again %.2f s after the stream "
          "resumed, %llu reconnect(s)",
          detect_s, reason.c_str(), resume_s, static_cast<unsigned long long>(reconnects));
  ASSERT_TRUE(resumed);
  EXPECT_EQ(run.ctx.state(), SH_SOURCE_CONNECTED);
  std::printf(
      "stopped stream: DISCONNECTED after %.2f s (timeout_s=1); samples again after "
      "%.2f s; reconnects %llu\n",
      detect_s, resume_s, static_cast<unsigned long long>(reconnects));
  EXPECT_GE(reconnects, 1u);
  run.stop();
}

TEST(NatNetRobustness, ServerRestartReconnects) {
  Emulator emu(emu_config(Ver{4, 1, 0, 0}));
  emu.start();
  DriverRun run(uri_for(emu));
  ASSERT_TRUE(run.wait_samples(20, 10));
  LedgerLine led("natnet");
  led.fault = "server restart (down 1.5 s, clients and frame numbers forgotten)";
  led.expected =
      "DISCONNECTED, then a new handshake: samples within 1 mm, reconnects >= 1, no "
      "frame counted as dropped";
  const int64_t t_restart = monotonic_ns();
  emu.restart(1.5);
  const bool detected = run.wait_state(SH_SOURCE_DISCONNECTED, 5);
  const double detect_s = since_s(t_restart);
  led.injected = emu.stats().restarts;
  led.observed = "not DISCONNECTED within 5 s";
  ASSERT_TRUE(detected);
  size_t n = run.ctx.sample_count();
  const bool resumed = run.wait_samples(n + 60, 15);
  const double back_s = since_s(t_restart);
  led.observed = fmt("DISCONNECTED after %.2f s, no samples within 15 s: '%s'", detect_s,
                     run.ctx.last_error().c_str());
  ASSERT_TRUE(resumed) << run.ctx.last_error();
  run.stop();
  Accuracy a = measure(run.ctx.samples(), emu);
  const uint64_t reconnects = run.ctx.counters().reconnects.load();
  const uint64_t dropped = run.ctx.counters().dropped_frames.load();
  if (reconnects >= 1 && dropped == 0 && a.max_err_m < 0.001) led.survived = led.injected;
  led.observed =
      fmt("DISCONNECTED after %.2f s, 60 samples again %.2f s after the restart, "
          "%llu reconnect(s), %llu dropped, max error %.4f mm",
          detect_s, back_s, static_cast<unsigned long long>(reconnects),
          static_cast<unsigned long long>(dropped), a.max_err_m * 1e3);
  EXPECT_EQ(emu.stats().restarts, 1u);
  EXPECT_GE(emu.stats().connects, 2u);
  EXPECT_GE(reconnects, 1u);
  EXPECT_EQ(dropped, 0u) << "frame numbers restarted, not dropped";
  EXPECT_LT(a.max_err_m, 0.001);
}

TEST(NatNetRobustness, ServerRestartWithAnotherVersion) {
  // Motive downgraded (or upgraded) between two sessions: the server comes back as NatNet 3.1
  // (Motive 2.3) and streams frames in the 3.1 layout. The driver must take the version from
  // the new server info, not keep parsing with 4.1.
  Emulator emu(emu_config(Ver{4, 1, 0, 0}));
  emu.start();
  DriverRun run(uri_for(emu));
  ASSERT_TRUE(run.wait_samples(60, 10));
  EXPECT_EQ(run.ctx.firmware(), "NatNet 4.1.0.0");
  EXPECT_EQ(run.ctx.device(), "Motive 3.1.0.0");
  LedgerLine led("natnet");
  led.fault = "server restart as another NatNet version (4.1 -> 3.1)";
  led.expected =
      "DISCONNECTED, new handshake, 3.1 frames decoded (within 1 mm, none malformed), "
      "1 reconnect, identity 'Motive 2.3.0.0' / 'NatNet 3.1.0.0'";
  const uint64_t malformed0 = run.ctx.counters().malformed_packets.load();
  const int64_t t_restart = monotonic_ns();
  emu.restart_with_version(0.5, Ver{3, 1, 0, 0});
  const bool detected = run.wait_state(SH_SOURCE_DISCONNECTED, 5);
  const double detect_s = since_s(t_restart);
  led.injected = emu.stats().restarts;
  led.observed = "not DISCONNECTED within 5 s";
  ASSERT_TRUE(detected);
  const size_t n = run.ctx.sample_count();
  const bool resumed = run.wait_samples(n + 240, 10);  // two seconds of 3.1 frames
  const double back_s = since_s(t_restart);
  led.observed = fmt("DISCONNECTED after %.2f s, no 240 samples within 10 s: '%s'", detect_s,
                     run.ctx.last_error().c_str());
  ASSERT_TRUE(resumed) << run.ctx.last_error();
  run.stop();
  EXPECT_TRUE(run.failure.empty()) << run.failure;
  auto all = run.ctx.samples();
  const std::vector<RecordingContext::Sample> after(all.begin() + static_cast<long>(n), all.end());
  Accuracy a = measure(after, emu);
  print("after the restart as NatNet 3.1", a);
  const uint64_t reconnects = run.ctx.counters().reconnects.load();
  const uint64_t malformed = run.ctx.counters().malformed_packets.load() - malformed0;
  const std::string device = run.ctx.device(), firmware = run.ctx.firmware();
  std::printf(
      "restart 4.1 -> 3.1: DISCONNECTED after %.2f s, 240 samples %.2f s after the restart; "
      "reconnects %llu, malformed %llu, dropped %llu; identity '%s' / '%s' (emulator "
      "speaks %s)\n",
      detect_s, back_s, static_cast<unsigned long long>(reconnects),
      static_cast<unsigned long long>(malformed),
      static_cast<unsigned long long>(run.ctx.counters().dropped_frames.load()), device.c_str(),
      firmware.c_str(),
      ("NatNet " + std::to_string(emu.natnet_version()[0]) + "." +
       std::to_string(emu.natnet_version()[1]))
          .c_str());
  if (a.n >= 180 && a.max_err_m < 0.001 && malformed == 0 && reconnects == 1 &&
      firmware == "NatNet 3.1.0.0") {
    led.survived = led.injected;
  }
  led.observed =
      fmt("DISCONNECTED after %.2f s, 240 samples by %.2f s after the restart, max "
          "error %.4f mm over %zu, %llu malformed, %llu reconnect(s), identity '%s' / '%s'",
          detect_s, back_s, a.max_err_m * 1e3, a.n, static_cast<unsigned long long>(malformed),
          static_cast<unsigned long long>(reconnects), device.c_str(), firmware.c_str());
  EXPECT_EQ(emu.natnet_version(), (Ver{3, 1, 0, 0}));
  EXPECT_GE(a.n, 180u);
  EXPECT_LT(a.max_err_m, 0.001);
  EXPECT_EQ(malformed, 0u) << "frames of the new version mis-parsed: " << run.ctx.last_error();
  EXPECT_EQ(reconnects, 1u);
  EXPECT_EQ(run.ctx.counters().dropped_frames.load(), 0u) << "frame numbers restarted, not dropped";
  EXPECT_EQ(firmware, "NatNet 3.1.0.0");
  EXPECT_EQ(device, "Motive 2.3.0.0");
  // CONNECTING, CONNECTED, DISCONNECTED, (CONNECTING, DISCONNECTED if the server was not back
  // yet)*, CONNECTING, CONNECTED; never FAILED.
  auto states = run.ctx.states();
  ASSERT_GE(states.size(), 5u);
  EXPECT_EQ(states[2], SH_SOURCE_DISCONNECTED);
  EXPECT_EQ(states.back(), SH_SOURCE_CONNECTED);
  EXPECT_EQ(std::count(states.begin(), states.end(), SH_SOURCE_FAILED), 0);
}

TEST(NatNetRobustness, VersionChangeUnderARunningSessionIsFollowed) {
  // The server speaks NatNet 3.1 from one frame to the next, without a restart the client
  // could see: what a multicast client meets when Motive restarts as another version faster
  // than timeout_s. The first frame that does not decode makes the driver ask for the server
  // info again; it then decodes 3.1, without a disconnect.
  Emulator emu(emu_config(Ver{4, 1, 0, 0}));
  emu.start();
  DriverRun run(uri_for(emu));
  ASSERT_TRUE(run.wait_samples(60, 10));
  LedgerLine led("natnet");
  led.fault = "NatNet version change under a running session (4.1 -> 3.1, no restart seen)";
  led.expected =
      "server info re-read after the first undecodable frame, 3.1 frames decoded within "
      "1 mm, CONNECTED throughout, identity 'NatNet 3.1.0.0'";
  const uint64_t malformed0 = run.ctx.counters().malformed_packets.load();
  const uint64_t connects0 = emu.stats().connects;
  const int64_t t0 = monotonic_ns();
  emu.set_natnet_version(Ver{3, 1, 0, 0});
  led.injected = 1;
  const bool switched =
      run.ctx.wait_until([&] { return run.ctx.firmware() == "NatNet 3.1.0.0"; }, 3);
  const double switch_s = since_s(t0);
  const size_t n = run.ctx.sample_count();
  const bool resumed = switched && run.wait_samples(n + 150, 5);
  run.stop();
  auto all = run.ctx.samples();
  const std::vector<RecordingContext::Sample> after(all.begin() + static_cast<long>(n), all.end());
  Accuracy a = measure(after, emu);
  const uint64_t malformed = run.ctx.counters().malformed_packets.load() - malformed0;
  const uint64_t connects = emu.stats().connects - connects0;
  const auto states = run.ctx.states();
  const bool never_lost = std::count(states.begin(), states.end(), SH_SOURCE_DISCONNECTED) == 0;
  std::printf(
      "version change 4.1 -> 3.1 in a session: followed after %.3f s, %llu frame(s) "
      "malformed, %llu connect(s) sent; %zu samples after, max error %.4f mm; states %zu\n",
      switch_s, static_cast<unsigned long long>(malformed),
      static_cast<unsigned long long>(connects), a.n, a.max_err_m * 1e3, states.size());
  if (switched && resumed && never_lost && a.max_err_m < 0.001) led.survived = 1;
  led.observed =
      fmt("followed %.3f s after the change (%llu frame(s) malformed, %llu server-info "
          "request(s)), %zu samples after within %.4f mm, %s",
          switch_s, static_cast<unsigned long long>(malformed),
          static_cast<unsigned long long>(connects), a.n, a.max_err_m * 1e3,
          never_lost ? "never DISCONNECTED" : "DISCONNECTED meanwhile");
  ASSERT_TRUE(switched) << run.ctx.firmware() << ", last error " << run.ctx.last_error();
  ASSERT_TRUE(resumed);
  EXPECT_TRUE(never_lost);
  EXPECT_EQ(run.ctx.counters().reconnects.load(), 0u);
  EXPECT_GE(connects, 1u);
  EXPECT_LE(malformed, 3u) << "more than the frames in flight before the new server info";
  EXPECT_GE(a.n, 100u);  // 150 less the first 0.25 s measure() leaves out
  EXPECT_LT(a.max_err_m, 0.001);
  EXPECT_EQ(run.ctx.device(), "Motive 2.3.0.0");
}

TEST(NatNetRobustness, NoServerReportsDisconnected) {
  // A port with nobody listening on 127.0.0.1.
  net::UdpSocket hold;
  hold.open();
  hold.bind(net::ipv4_be(127, 0, 0, 1), 0);
  uint16_t port = hold.local_endpoint().port;
  hold.close();
  LedgerLine led("natnet");
  led.fault = "no server (nobody on the command port)";
  led.expected = "DISCONNECTED 'no reply' after timeout_s (0.3 s), no samples, retrying";
  led.injected = 1;
  const int64_t t0 = monotonic_ns();
  DriverRun run("natnet://127.0.0.1:" + std::to_string(port) + "?timeout_s=0.3");
  const bool reported = run.wait_state(SH_SOURCE_DISCONNECTED, 5);
  const double report_s = since_s(t0);
  const std::string reason = run.ctx.last_error();
  ASSERT_TRUE(reported);
  EXPECT_NE(reason.find("no reply"), std::string::npos) << reason;
  run.stop();
  EXPECT_EQ(run.ctx.sample_count(), 0u);
  if (reason.find("no reply") != std::string::npos && run.ctx.sample_count() == 0 &&
      run.failure.empty()) {
    led.survived = 1;
  }
  led.observed = fmt("DISCONNECTED after %.2f s: '%s'", report_s, reason.c_str());
}

TEST(NatNetRobustness, UnsupportedServerVersionFails) {
  EmulatorConfig c = emu_config(Ver{4, 1, 0, 0});
  Emulator emu(c);
  emu.set_announced_version(Ver{2, 9, 0, 0});
  LedgerLine led("natnet");
  led.fault = "server announcing NatNet 2.9 (unsupported)";
  led.expected = "run() ends with an error naming 'NatNet 2.9.0.0' (the core reports FAILED)";
  led.injected = 1;
  emu.start();
  const int64_t t0 = monotonic_ns();
  DriverRun run(uri_for(emu));
  // run() ends by throwing (the core reports SH_SOURCE_FAILED).
  const bool ended = run.ctx.wait_until([&] { return run.finished.load(); }, 5);
  const double end_s = since_s(t0);
  run.stop();
  if (ended && run.failure.find("NatNet 2.9.0.0") != std::string::npos) led.survived = 1;
  led.observed = fmt("run() ended after %.3f s: '%s'", end_s, run.failure.c_str());
  ASSERT_TRUE(ended);
  EXPECT_NE(run.failure.find("NatNet 2.9.0.0"), std::string::npos) << run.failure;
}

TEST(NatNetRobustness, ModelChangeRefreshesNames) {
  Emulator emu(emu_config(Ver{4, 1, 0, 0}));
  emu.start();
  DriverRun run(uri_for(emu, "&rigid_body=Wrist"));
  ASSERT_TRUE(run.wait_state(SH_SOURCE_CONNECTED, 5));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(run.ctx.sample_count(), 0u) << "no rigid body named Wrist yet";
  const std::string missing = run.ctx.last_error();
  EXPECT_NE(missing.find("Wrist"), std::string::npos) << missing;
  LedgerLine led("natnet");
  led.fault = "model change (rigid body renamed to the wanted name, models-changed flag)";
  led.expected =
      "'no rigid body named' reported while missing, descriptions re-requested, "
      "samples once it appears";
  uint64_t requests = emu.stats().model_def_requests;
  const int64_t t0 = monotonic_ns();
  emu.change_models("Wrist");
  led.injected = 1;
  const bool got = run.wait_samples(20, 5);
  const double got_s = since_s(t0);
  const uint64_t new_requests = emu.stats().model_def_requests - requests;
  if (got && new_requests > 0 && missing.find("Wrist") != std::string::npos) led.survived = 1;
  led.observed = fmt("20 samples %.3f s after the change, %llu new description request(s)", got_s,
                     static_cast<unsigned long long>(new_requests));
  ASSERT_TRUE(got) << run.ctx.last_error();
  EXPECT_GT(new_requests, 0u);
  run.stop();
}

// ---- multicast, inside a private network namespace ------------------------------------------

namespace {

// Brings lo up (with IFF_MULTICAST) and routes 224.0.0.0/4 to it. Returns "" or the reason.
std::string setup_namespace_loopback() {
  int s = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (s < 0) return std::string("socket: ") + std::strerror(errno);
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, "lo", IFNAMSIZ - 1);
  if (ioctl(s, SIOCGIFFLAGS, &ifr) != 0) {
    ::close(s);
    return std::string("SIOCGIFFLAGS lo: ") + std::strerror(errno);
  }
  ifr.ifr_flags = static_cast<short>(ifr.ifr_flags | IFF_UP | IFF_MULTICAST);
  if (ioctl(s, SIOCSIFFLAGS, &ifr) != 0) {
    ::close(s);
    return std::string("SIOCSIFFLAGS lo up: ") + std::strerror(errno);
  }
  rtentry rt{};
  auto* dst = reinterpret_cast<sockaddr_in*>(&rt.rt_dst);
  dst->sin_family = AF_INET;
  dst->sin_addr.s_addr = net::ipv4_be(224, 0, 0, 0);
  auto* mask = reinterpret_cast<sockaddr_in*>(&rt.rt_genmask);
  mask->sin_family = AF_INET;
  mask->sin_addr.s_addr = net::ipv4_be(240, 0, 0, 0);
  char dev[] = "lo";
  rt.rt_dev = dev;
  rt.rt_flags = RTF_UP;
  if (ioctl(s, SIOCADDRT, &rt) != 0 && errno != EEXIST) {
    ::close(s);
    return std::string("SIOCADDRT 224.0.0.0/4 dev lo: ") + std::strerror(errno);
  }
  ::close(s);
  return "";
}

constexpr int kSkipExit = 77;

// Runs in the forked child, inside its own network namespace.
int multicast_child(int out_fd) {
  auto report = [&](const std::string& s) {
    ssize_t w = ::write(out_fd, s.data(), s.size());
    (void)w;
  };
  if (unshare(CLONE_NEWNET) != 0) {
    report(std::string("unshare(CLONE_NEWNET) failed: ") + std::strerror(errno));
    return kSkipExit;
  }
  std::string why = setup_namespace_loopback();
  if (!why.empty()) {
    report("cannot set up the namespace's loopback: " + why);
    return kSkipExit;
  }
  try {
    EmulatorConfig c = emu_config(Ver{4, 1, 0, 0});
    c.multicast = true;
    c.command_port = 1510;  // a private namespace: Motive's real ports are free
    c.data_port = 1511;
    Emulator emu(c);
    emu.start();
    // mode=auto follows the server info's multicast flag; group and port from server info.
    DriverRun run("natnet://127.0.0.1?timeout_s=1&interface=127.0.0.1");
    bool got = run.wait_samples(300, 15);
    // A second client sharing the data port (SO_REUSEADDR), explicit multicast keys.
    DriverRun run2(
        "natnet://127.0.0.1:1510?mode=multicast&group=239.255.42.99&data_port=1511"
        "&interface=127.0.0.1&timeout_s=1");
    bool got2 = run2.wait_samples(60, 10);
    run.stop();
    run2.stop();
    Accuracy a = measure(run.ctx.samples(), emu);
    Accuracy b = measure(run2.ctx.samples(), emu);
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "multicast: %zu samples at %.1f Hz, max error %.4f mm, mean latency %.2f ms; "
                  "second client %zu samples, max error %.4f mm; keep-alives %llu; errors: %s",
                  a.n, a.rate_hz, a.max_err_m * 1e3, a.mean_latency_ms, b.n, b.max_err_m * 1e3,
                  static_cast<unsigned long long>(emu.stats().keep_alives),
                  run.ctx.last_error().c_str());
    report(buf);
    bool ok = got && got2 && a.n >= 240 && a.max_err_m < 0.001 && b.max_err_m < 0.001 &&
              run.ctx.counters().malformed_packets.load() == 0 && emu.stats().keep_alives == 0;
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    report(std::string("exception: ") + e.what());
    return 1;
  }
}

}  // namespace

TEST(NatNetMulticast, InsidePrivateNetworkNamespace) {
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::close(fds[0]);
    int rc = multicast_child(fds[1]);
    ::close(fds[1]);
    std::fflush(stdout);
    _exit(rc);
  }
  ::close(fds[1]);
  std::string out;
  char buf[256];
  ssize_t n;
  while ((n = ::read(fds[0], buf, sizeof buf)) > 0) out.append(buf, static_cast<size_t>(n));
  ::close(fds[0]);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "child died: " << out;
  int rc = WEXITSTATUS(status);
  std::printf("%s\n", out.c_str());
  if (rc == kSkipExit) {
    const char* ci = std::getenv("CI");
    if (ci && std::string(ci) == "true") FAIL() << "CI=true but: " << out;
    GTEST_SKIP() << out;
  }
  EXPECT_EQ(rc, 0) << out;
}
