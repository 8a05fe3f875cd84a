// The NatNet driver end to end on loopback: emulator (its own encoder) -> UDP -> driver
// (parser, clock alignment) -> a recording SourceContext. Also URI validation, faults,
// occlusion, server stop / restart and a multicast run inside a private network namespace.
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
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <thread>

#include "core/clock.hpp"
#include "core/error.hpp"
#include "drivers/natnet/natnet_driver.hpp"
#include "drivers/natnet/natnet_udp.hpp"
#include "drivers/natnet/natnet_test_util.hpp"
#include "natnet/natnet_emulator.hpp"

using namespace steadyhand;
using natnet_test::RecordingContext;
using natnet_emu::Emulator;
using natnet_emu::EmulatorConfig;
using natnet_emu::Fault;
using natnet_emu::ScenePose;
using natnet_emu::Ver;

namespace {

// A moving wrist: a 0.2 m circle at 0.5 Hz (0.63 m/s) plus a slow yaw.
ScenePose circle(double t) {
  ScenePose p;
  const double w = 2 * 3.14159265358979 * 0.5;
  p.position_m = {0.2 * std::cos(w * t), 1.0 + 0.05 * std::sin(2 * w * t), -0.3 + 0.2 * std::sin(w * t)};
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
  size_t worst_index = 0;       ///< tracked-sample index of the largest error
  double max_err_all_m = 0;     ///< including the clock-sync warm-up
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
    std::array<double, 3> truth = marker < 0 ? emu.truth_at(t).position_m : emu.marker_truth_at(marker, t);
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
  if (a.n > 1) a.rate_hz = static_cast<double>(a.n - 1) / (static_cast<double>(last - first) * 1e-9);
  return a;
}

void print(const char* what, const Accuracy& a) {
  std::printf("%s: %zu samples at %.1f Hz, position error mean %.4f mm max %.4f mm (sample %zu; "
              "%.4f mm including the first 0.25 s), exposure->push latency mean %.2f ms max %.2f ms\n",
              what, a.n, a.rate_hz, a.mean_err_m * 1e3, a.max_err_m * 1e3, a.worst_index,
              a.max_err_all_m * 1e3, a.mean_latency_ms, a.max_latency_ms);
}

void end_to_end(Ver v, const std::string& extra, int marker = -1) {
  Emulator emu(emu_config(v));
  emu.start();
  DriverRun run(uri_for(emu, extra));
  ASSERT_TRUE(run.wait_samples(300, 10)) << "samples: " << run.ctx.sample_count()
                                         << ", last error: " << run.ctx.last_error();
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
  EXPECT_EQ(run.ctx.device(), v[0] == 3 ? "Motive 2.3.0.0" : (v[1] == 1 ? "Motive 3.1.0.0" : run.ctx.device()));
  EXPECT_EQ(run.ctx.firmware(), "NatNet " + std::to_string(v[0]) + "." + std::to_string(v[1]) + ".0.0");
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
      "natnet://motive.local:1600?mode=multicast&group=239.1.2.3&data_port=1600&interface=192.168.1.4"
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
  EXPECT_EQ(natnet::parse_natnet_options(Uri::parse("natnet://h?rigid_body=Hand")).target_name, "Hand");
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
  auto d = natnet::make_natnet_driver(Uri::parse("natnet://h?marker=65537&hand=left&offset=0,0,0.05"));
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
  ASSERT_TRUE(run.wait_samples(30, 10));
  run.stop();
  for (const auto& s : run.ctx.samples()) {
    ASSERT_TRUE(s.s.has_orientation);
    double t = static_cast<double>(s.s.time_ns - emu.start_ns()) * 1e-9;
    ScenePose p = emu.truth_at(t);
    // Z-up stream (x, y, z) -> Y-up (x, z, -y).
    EXPECT_NEAR(s.s.position_m.y(), p.position_m[2], 1e-3);
    EXPECT_NEAR(s.s.position_m.z(), -p.position_m[1], 1e-3);
    EXPECT_NEAR(s.s.orientation.x(), p.orientation[0], 1e-3);
    EXPECT_NEAR(s.s.orientation.y(), p.orientation[2], 1e-3);
    EXPECT_NEAR(s.s.orientation.z(), -p.orientation[1], 1e-3);
  }
}

// ---- robustness -----------------------------------------------------------------------

TEST(NatNetRobustness, EveryFaultIsCountedAndStreamingContinues) {
  Emulator emu(emu_config(Ver{4, 1, 0, 0}));
  emu.start();
  DriverRun run(uri_for(emu));
  ASSERT_TRUE(run.wait_samples(30, 10));
  const Fault faults[] = {Fault::Truncate, Fault::TruncateConsistent, Fault::Oversize,
                          Fault::OversizeConsistent, Fault::WrongVersion, Fault::LyingCount,
                          Fault::NegativeCount, Fault::BadSectionSize, Fault::UnknownMessage,
                          Fault::Garbage, Fault::Empty};
  for (Fault f : faults) emu.inject(f, 3);
  const uint64_t expected = 3 * (sizeof faults / sizeof faults[0]);
  ASSERT_TRUE(run.ctx.wait_until(
      [&] { return run.ctx.counters().malformed_packets.load() >= expected; }, 10))
      << run.ctx.counters().malformed_packets.load();
  size_t before = run.ctx.sample_count();
  ASSERT_TRUE(run.wait_samples(before + 60, 5)) << "no samples after the faults";
  run.stop();
  std::printf("faults sent %llu, malformed counted %llu, errors %llu, dropped frames %llu; "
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
    Emulator emu(emu_config(Ver{4, 1, 0, 0}));
    emu.start();
    DriverRun run(uri_for(emu, target));
    ASSERT_TRUE(run.wait_samples(20, 10));
    emu.set_occluded(true);
    ASSERT_TRUE(run.ctx.wait_until(
        [&] {
          auto s = run.ctx.samples();
          return std::count_if(s.begin(), s.end(), [](const auto& x) { return !x.s.tracked; }) >= 20;
        },
        5));
    auto s = run.ctx.samples();
    auto first_untracked = std::find_if(s.begin(), s.end(), [](const auto& x) { return !x.s.tracked; });
    ASSERT_NE(first_untracked, s.begin());
    // The held position is the last tracked one, never the origin.
    EXPECT_EQ(first_untracked->s.position_m, (first_untracked - 1)->s.position_m);
    EXPECT_GT(first_untracked->s.position_m.norm(), 0.5f);
    EXPECT_FALSE(first_untracked->s.has_orientation);
    emu.set_occluded(false);
    size_t n = run.ctx.sample_count();
    ASSERT_TRUE(run.ctx.wait_until(
        [&] {
          auto t = run.ctx.samples();
          return t.size() > n + 10 && t.back().s.tracked;
        },
        5));
    EXPECT_EQ(run.ctx.state(), SH_SOURCE_CONNECTED);
    run.stop();
  }
}

TEST(NatNetRobustness, StoppedStreamDisconnectsAndResumes) {
  Emulator emu(emu_config(Ver{4, 1, 0, 0}));
  emu.start();
  DriverRun run(uri_for(emu));
  ASSERT_TRUE(run.wait_samples(20, 10));
  const int64_t t_stop = monotonic_ns();
  emu.set_streaming(false);
  ASSERT_TRUE(run.wait_state(SH_SOURCE_DISCONNECTED, 5));
  const double detect_s = static_cast<double>(monotonic_ns() - t_stop) * 1e-9;
  EXPECT_NE(run.ctx.last_error().find("no frames"), std::string::npos) << run.ctx.last_error();
  emu.set_streaming(true);
  const int64_t t_resume = monotonic_ns();
  size_t n = run.ctx.sample_count();
  ASSERT_TRUE(run.wait_samples(n + 20, 10));
  EXPECT_EQ(run.ctx.state(), SH_SOURCE_CONNECTED);
  std::printf("stopped stream: DISCONNECTED after %.2f s (timeout_s=1); samples again after "
              "%.2f s; reconnects %llu\n",
              detect_s, static_cast<double>(monotonic_ns() - t_resume) * 1e-9,
              static_cast<unsigned long long>(run.ctx.counters().reconnects.load()));
  EXPECT_GE(run.ctx.counters().reconnects.load(), 1u);
  run.stop();
}

TEST(NatNetRobustness, ServerRestartReconnects) {
  Emulator emu(emu_config(Ver{4, 1, 0, 0}));
  emu.start();
  DriverRun run(uri_for(emu));
  ASSERT_TRUE(run.wait_samples(20, 10));
  emu.restart(1.5);
  ASSERT_TRUE(run.wait_state(SH_SOURCE_DISCONNECTED, 5));
  size_t n = run.ctx.sample_count();
  ASSERT_TRUE(run.wait_samples(n + 60, 15)) << run.ctx.last_error();
  run.stop();
  EXPECT_EQ(emu.stats().restarts, 1u);
  EXPECT_GE(emu.stats().connects, 2u);
  EXPECT_GE(run.ctx.counters().reconnects.load(), 1u);
  EXPECT_EQ(run.ctx.counters().dropped_frames.load(), 0u) << "frame numbers restarted, not dropped";
  Accuracy a = measure(run.ctx.samples(), emu);
  EXPECT_LT(a.max_err_m, 0.001);
}

TEST(NatNetRobustness, NoServerReportsDisconnected) {
  // A port with nobody listening on 127.0.0.1.
  natnet::UdpSocket hold;
  hold.open();
  hold.bind(natnet::ipv4_be(127, 0, 0, 1), 0);
  uint16_t port = hold.local_endpoint().port;
  hold.close();
  DriverRun run("natnet://127.0.0.1:" + std::to_string(port) + "?timeout_s=0.3");
  ASSERT_TRUE(run.wait_state(SH_SOURCE_DISCONNECTED, 5));
  EXPECT_NE(run.ctx.last_error().find("no reply"), std::string::npos) << run.ctx.last_error();
  run.stop();
  EXPECT_EQ(run.ctx.sample_count(), 0u);
}

TEST(NatNetRobustness, UnsupportedServerVersionFails) {
  EmulatorConfig c = emu_config(Ver{4, 1, 0, 0});
  Emulator emu(c);
  emu.set_announced_version(Ver{2, 9, 0, 0});
  emu.start();
  DriverRun run(uri_for(emu));
  // run() ends by throwing (the core reports SH_SOURCE_FAILED).
  ASSERT_TRUE(run.ctx.wait_until([&] { return run.finished.load(); }, 5));
  run.stop();
  EXPECT_NE(run.failure.find("NatNet 2.9.0.0"), std::string::npos) << run.failure;
}

TEST(NatNetRobustness, ModelChangeRefreshesNames) {
  Emulator emu(emu_config(Ver{4, 1, 0, 0}));
  emu.start();
  DriverRun run(uri_for(emu, "&rigid_body=Wrist"));
  ASSERT_TRUE(run.wait_state(SH_SOURCE_CONNECTED, 5));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(run.ctx.sample_count(), 0u) << "no rigid body named Wrist yet";
  EXPECT_NE(run.ctx.last_error().find("Wrist"), std::string::npos) << run.ctx.last_error();
  uint64_t requests = emu.stats().model_def_requests;
  emu.change_models("Wrist");
  ASSERT_TRUE(run.wait_samples(20, 5)) << run.ctx.last_error();
  EXPECT_GT(emu.stats().model_def_requests, requests);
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
  dst->sin_addr.s_addr = natnet::ipv4_be(224, 0, 0, 0);
  auto* mask = reinterpret_cast<sockaddr_in*>(&rt.rt_genmask);
  mask->sin_family = AF_INET;
  mask->sin_addr.s_addr = natnet::ipv4_be(240, 0, 0, 0);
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
    DriverRun run2("natnet://127.0.0.1:1510?mode=multicast&group=239.255.42.99&data_port=1511"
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
