// Pose outputs through the public C API, received on a real UDP socket on 127.0.0.1 and
// decoded with our OSC decoder: what a tick sends, the time tags' cadence, the status
// counters, removal, misuse and bad URIs.
#include <gtest/gtest.h>

#include <poll.h>

#include <chrono>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "base/udp_socket.hpp"
#include "common/api_helpers.hpp"
#include "common/robustness_log.hpp"
#include "output/osc.hpp"
#include "output/pose_output.hpp"
#include "steadyhand/steadyhand.h"

using namespace steadyhand;
using steadyhand::testing::make_tracker;
using steadyhand::testing::thread_count;

namespace {

/// A receiver bound to an ephemeral port on 127.0.0.1.
struct Receiver {
  net::UdpSocket sock;
  uint16_t port = 0;
  Receiver() {
    sock.open();
    sock.set_receive_buffer(4 << 20);
    sock.bind(net::ipv4_be(127, 0, 0, 1), 0);
    port = sock.local_endpoint().port;
  }
  std::string uri(const std::string& scheme, const std::string& query = "") const {
    return scheme + "://127.0.0.1:" + std::to_string(port) + (query.empty() ? "" : "?" + query);
  }
  /// Datagrams received until `seconds` have passed.
  std::vector<std::vector<uint8_t>> collect(double seconds) {
    std::vector<std::vector<uint8_t>> out;
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    std::vector<uint8_t> buf(65536);
    while (std::chrono::steady_clock::now() < end) {
      const net::UdpSocket* socks[1] = {&sock};
      bool ready[1] = {false};
      net::wait_readable(socks, 1, 20, ready);
      long n;
      while ((n = sock.receive(buf.data(), buf.size(), nullptr)) >= 0) {
        out.emplace_back(buf.begin(), buf.begin() + n);
      }
    }
    return out;
  }
};

std::vector<osc::Message> decode(const std::vector<uint8_t>& d) {
  std::vector<osc::Message> m;
  osc::decode(d.data(), d.size(), m);
  return m;
}

sh_output_status output_status(sh_tracker* t, sh_output_id id) {
  sh_output_status s{};
  s.struct_size = sizeof s;
  EXPECT_EQ(sh_tracker_get_output_status(t, id, &s), SH_OK) << sh_get_last_error_message();
  return s;
}

sh_tracker* running_sim(const char* uri = "sim:?motion=flex") {
  sh_tracker* t = make_tracker();
  sh_source_id src;
  EXPECT_EQ(sh_tracker_add_source(t, uri, &src), SH_OK) << sh_get_last_error_message();
  EXPECT_EQ(sh_tracker_start(t), SH_OK);
  return t;
}

}  // namespace

TEST(PoseOutput, VmcSendsTheRightHandsBonesThenTheStatusEveryTick) {
  Receiver rx;
  sh_tracker* t = running_sim();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the filter initialises
  sh_output_id id = SH_INVALID_ID;
  ASSERT_EQ(sh_tracker_add_output(t, rx.uri("vmc", "rate_hz=50").c_str(), &id), SH_OK)
      << sh_get_last_error_message();
  auto grams = rx.collect(1.0);
  ASSERT_EQ(sh_tracker_remove_output(t, id), SH_OK);
  for (auto& g : rx.collect(0.1)) grams.push_back(std::move(g));  // the last tick's rest
  ASSERT_GE(grams.size(), 20u);  // ~50 ticks x 2 datagrams; a slow machine sends fewer
  int bone_bundles = 0, status_bundles = 0;
  std::vector<uint64_t> tags;
  for (const auto& g : grams) {
    auto m = decode(g);
    ASSERT_FALSE(m.empty());
    EXPECT_EQ(m[0].depth, 1) << "every datagram is a bundle";
    if (m[0].address == "/VMC/Ext/Bone/Pos") {
      ++bone_bundles;
      ASSERT_EQ(m.size(), 16u);
      EXPECT_EQ(m[0].args[0].s, "RightHand");
      EXPECT_EQ(m[15].args[0].s, "RightLittleDistal");
      for (const auto& b : m) {
        const auto& a = b.args;
        const double norm =
            std::sqrt(a[4].f * a[4].f + a[5].f * a[5].f + a[6].f * a[6].f + a[7].f * a[7].f);
        EXPECT_NEAR(norm, 1.0, 1e-5) << b.args[0].s;
      }
    } else {
      ++status_bundles;
      ASSERT_EQ(m.size(), 3u);
      EXPECT_EQ(m[0].address, "/VMC/Ext/Tra/Pos");
      EXPECT_EQ(m[1].address, "/VMC/Ext/OK");
      EXPECT_EQ(m[1].args[0].i, 1);
      EXPECT_EQ(m[2].address, "/VMC/Ext/T");
      tags.push_back(m[0].timetag);
    }
  }
  EXPECT_EQ(bone_bundles, status_bundles);
  // Consecutive ticks' time tags advance by k/rate, k >= 1 (k > 1 only for a skipped tick).
  const double period = 4294967296.0 / 50;
  for (size_t i = 1; i < tags.size(); ++i) {
    const double k = double(tags[i] - tags[i - 1]) / period;
    EXPECT_GE(k, 0.999);
    EXPECT_NEAR(k, std::round(k), 1e-3) << "tick " << i;
  }
  sh_tracker_destroy(t);
}

TEST(PoseOutput, StatusCountsWhatWasSent) {
  Receiver rx;
  sh_tracker* t = running_sim();
  sh_output_id id;
  ASSERT_EQ(sh_tracker_add_output(t, rx.uri("osc", "rate_hz=100").c_str(), &id), SH_OK);
  auto before = rx.collect(0.5);
  // Stop sending, then read the counters and drain what is still queued.
  sh_output_status s = output_status(t, id);
  ASSERT_EQ(sh_tracker_remove_output(t, id), SH_OK);
  auto after = rx.collect(0.2);
  EXPECT_EQ(s.id, id);
  EXPECT_EQ(s.struct_size, sizeof s);
  EXPECT_EQ(s.rate_hz, 100.0);
  EXPECT_STREQ(s.uri, rx.uri("osc", "rate_hz=100").c_str());
  EXPECT_EQ(s.send_errors, 0u);
  EXPECT_EQ(s.last_result, SH_OK);
  EXPECT_STREQ(s.last_error, "");
  EXPECT_GT(s.ticks, 10u);
  const size_t received = before.size() + after.size();
  EXPECT_GE(received, s.datagrams);  // loopback drops nothing here
  uint64_t messages = 0, bytes = 0;
  for (const auto* v : {&before, &after}) {
    for (const auto& g : *v) {
      messages += decode(g).size();
      bytes += g.size();
    }
  }
  EXPECT_GE(messages, s.messages);
  EXPECT_GE(bytes, s.bytes);
  // One hand a datagram: 26 segments + the hand message (the status may be read mid-send).
  EXPECT_TRUE(s.messages == s.datagrams * 27 || s.messages == (s.datagrams + 1) * 27)
      << s.messages << " messages, " << s.datagrams << " datagrams";
  EXPECT_GT(s.last_send_ns, s.started_ns);
  // After removal: gone.
  sh_output_status gone{};
  gone.struct_size = sizeof gone;
  EXPECT_EQ(sh_tracker_get_output_status(t, id, &gone), SH_ERROR_NOT_FOUND);
  EXPECT_TRUE(rx.collect(0.1).empty());
  sh_tracker_destroy(t);
}

TEST(PoseOutput, PlainOscCarriesTheSamePosesAsAHandRead) {
  Receiver rx;
  // A finished simulated session: the poses no longer change.
  sh_tracker* t = running_sim("sim:?realtime=0&duration_s=2&motion=flex");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  sh_hand_pose want{};
  ASSERT_EQ(sh_tracker_get_hand_pose(t, SH_HAND_RIGHT, &want), SH_OK);
  sh_output_id id;
  ASSERT_EQ(sh_tracker_add_output(t, rx.uri("osc", "hands=right&prefix=/p").c_str(), &id), SH_OK);
  auto grams = rx.collect(0.3);
  ASSERT_FALSE(grams.empty());
  auto m = decode(grams.back());
  ASSERT_EQ(m.size(), 27u);
  for (int s = 0; s < SH_SEGMENT_COUNT; ++s) {
    EXPECT_EQ(m[s].address, std::string("/p/right/") + sh_segment_name(sh_segment(s)));
    EXPECT_EQ(m[s].args[0].f, want.segments[s].position_m.x);
    EXPECT_EQ(m[s].args[1].f, want.segments[s].position_m.y);
    EXPECT_EQ(m[s].args[2].f, want.segments[s].position_m.z);
    EXPECT_EQ(m[s].args[3].f, want.segments[s].orientation.x);
    EXPECT_EQ(m[s].args[6].f, want.segments[s].orientation.w);
    EXPECT_EQ(m[s].args[8].h, want.segments[s].timestamp_ns);
  }
  EXPECT_EQ(m[26].args[1].f, want.index_flexion_rad);
  sh_tracker_destroy(t);  // with the output still running
}

TEST(PoseOutput, AnIdleTrackerSendsOnlyVmcLiveness) {
  Receiver rx;
  sh_tracker* t = make_tracker();  // no source, not started
  sh_output_id id;
  ASSERT_EQ(sh_tracker_add_output(t, rx.uri("vmc", "rate_hz=100").c_str(), &id), SH_OK);
  auto grams = rx.collect(0.3);
  ASSERT_FALSE(grams.empty());
  for (const auto& g : grams) {
    auto m = decode(g);
    ASSERT_EQ(m.size(), 2u);
    EXPECT_EQ(m[0].address, "/VMC/Ext/OK");
    EXPECT_EQ(m[0].args[0].i, 0);
  }
  // The plain OSC output sends nothing without an active hand.
  Receiver rx2;
  ASSERT_EQ(sh_tracker_add_output(t, rx2.uri("osc").c_str(), &id), SH_OK);
  EXPECT_TRUE(rx2.collect(0.2).empty());
  sh_tracker_destroy(t);
}

TEST(PoseOutput, EveryOutputHasANamedThreadUntilRemoved) {
  sh_tracker* t = make_tracker();
  const int base = thread_count();
  sh_output_id a, b;
  ASSERT_EQ(sh_tracker_add_output(t, "osc://127.0.0.1:9", &a), SH_OK);
  ASSERT_EQ(sh_tracker_add_output(t, "vmc://127.0.0.1:9", &b), SH_OK);
  EXPECT_NE(a, b);
  EXPECT_EQ(thread_count(), base + 2);
  ASSERT_EQ(sh_tracker_remove_output(t, a), SH_OK);
  EXPECT_EQ(thread_count(), base + 1);
  EXPECT_EQ(sh_tracker_remove_output(t, a), SH_ERROR_NOT_FOUND);
  sh_tracker_destroy(t);
  EXPECT_EQ(thread_count(), base);
}

TEST(PoseOutput, BadUrisAndMisuseAreClearErrors) {
  sh_tracker* t = make_tracker();
  sh_output_id id = 7;
  struct Case {
    const char* uri;
    sh_result code;
    const char* says;
  } cases[] = {
      {"http://127.0.0.1:80", SH_ERROR_UNKNOWN_SCHEME, "known: vmc, osc"},
      {"osc://127.0.0.1", SH_ERROR_URI, "no port"},
      {"vmc:", SH_ERROR_URI, "no host"},
      {"vmc://127.0.0.1:9?rate_hz=0", SH_ERROR_URI, "rate_hz"},
      {"vmc://127.0.0.1:9?rate_hz=5000", SH_ERROR_URI, "rate_hz"},
      {"vmc://127.0.0.1:9?colour=red", SH_ERROR_URI, "colour"},
      {"vmc://127.0.0.1:9?prefix=/x", SH_ERROR_URI, "prefix"},
      {"osc://127.0.0.1:9?prefix=x", SH_ERROR_URI, "prefix"},
      {"osc://127.0.0.1:9?prefix=/a/", SH_ERROR_URI, "prefix"},
      {"osc://127.0.0.1:9?prefix=/a%20b", SH_ERROR_URI, "prefix"},
      {"osc://127.0.0.1:9?hands=three", SH_ERROR_URI, "hands"},
      {"osc://127.0.0.1:0", SH_ERROR_URI, "port out of range"},
      {"vmc://127.0.0.1:9/path", SH_ERROR_URI, "path"},
  };
  for (const Case& c : cases) {
    id = 7;
    const sh_result got = sh_tracker_add_output(t, c.uri, &id);
    const std::string msg = sh_get_last_error_message();
    steadyhand::testing::log_misuse(std::string("sh_tracker_add_output(\"") + c.uri + "\")", c.code,
                                    got, msg);
    EXPECT_EQ(got, c.code) << c.uri;
    EXPECT_EQ(id, SH_INVALID_ID) << c.uri;
    EXPECT_NE(msg.find(c.says), std::string::npos) << c.uri << ": " << msg;
    if (c.code == SH_ERROR_URI) {
      EXPECT_NE(msg.find("bad output URI"), std::string::npos) << msg;
    }
  }
  EXPECT_EQ(sh_tracker_add_output(t, nullptr, &id), SH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(sh_tracker_add_output(t, "osc://127.0.0.1:9", nullptr), SH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(sh_tracker_add_output(nullptr, "osc://127.0.0.1:9", &id), SH_ERROR_INVALID_HANDLE);
  EXPECT_EQ(sh_tracker_remove_output(nullptr, 1), SH_ERROR_INVALID_HANDLE);
  EXPECT_EQ(sh_tracker_remove_output(t, 12345), SH_ERROR_NOT_FOUND);
  sh_output_status s{};
  EXPECT_EQ(sh_tracker_get_output_status(t, 1, nullptr), SH_ERROR_INVALID_ARGUMENT);
  s.struct_size = 8;
  EXPECT_EQ(sh_tracker_get_output_status(t, 1, &s), SH_ERROR_STRUCT_SIZE);
  // The limit.
  std::vector<sh_output_id> ids;
  for (int i = 0; i < SH_MAX_OUTPUTS; ++i) {
    ASSERT_EQ(sh_tracker_add_output(t, "osc://127.0.0.1:9?rate_hz=1", &id), SH_OK) << i;
    ids.push_back(id);
  }
  EXPECT_EQ(sh_tracker_add_output(t, "osc://127.0.0.1:9", &id), SH_ERROR_LIMIT);
  EXPECT_EQ(sh_tracker_remove_output(t, ids[3]), SH_OK);
  EXPECT_EQ(sh_tracker_add_output(t, "osc://127.0.0.1:9", &id), SH_OK);
  EXPECT_GT(id, ids.back());  // ids are not reused
  sh_tracker_destroy(t);
}

// A datagram the OS refuses is counted, named in the status and logged once, and the output
// goes on. Port 0 is refused by sendto (EINVAL) on 127.0.0.1 and by the URI parser, so the
// output is made directly.
TEST(PoseOutput, RefusedDatagramsAreCountedAndNamed) {
  output::OutputConfig c;
  c.protocol = output::Protocol::kVmc;
  c.uri = "vmc://127.0.0.1:0 (test)";
  c.addr_be = net::ipv4_be(127, 0, 0, 1);
  c.port = 0;
  c.rate_hz = 200;
  int logged = 0;
  Logger logger(
      [](void* user, sh_log_level level, const char*) {
        if (level == SH_LOG_WARNING) ++*static_cast<int*>(user);
      },
      &logged, SH_LOG_WARNING);
  steadyhand::testing::LedgerLine line("output");
  line.fault = "datagrams refused by the OS (sendto EINVAL)";
  line.expected = "each counted in send_errors, named in last_error, logged once; ticks go on";
  sh_output_status s{};
  {
    output::PoseOutput out(
        1, c, SH_CONVENTION_RIGHT_HANDED_Y_UP, [](sh_hand, sh_hand_pose& p) { p = sh_hand_pose{}; },
        logger);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    out.status(s);
  }
  EXPECT_GT(s.ticks, 5u);
  // One datagram a tick (the status bundle), all refused; the status may be read mid-tick.
  EXPECT_GE(s.send_errors, s.ticks);
  EXPECT_LE(s.send_errors, s.ticks + 1);
  EXPECT_EQ(s.datagrams, 0u);
  EXPECT_EQ(s.last_result, SH_ERROR_DEVICE);
  EXPECT_NE(std::string(s.last_error).find("127.0.0.1:0"), std::string::npos) << s.last_error;
  EXPECT_EQ(logged, 1);
  line.injected = s.ticks;
  line.survived = s.send_errors >= s.ticks && logged == 1 ? s.ticks : 0;
  line.observed = steadyhand::testing::fmt("%llu ticks, %llu send errors, %d log line(s)",
                                           static_cast<unsigned long long>(s.ticks),
                                           static_cast<unsigned long long>(s.send_errors), logged);
}
