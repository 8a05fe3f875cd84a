// The client-side NatNet parser and encoder against the golden vectors
// (tests/data/natnet/README.md), hostile input, and the optical clock alignment.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <random>
#include <string>

#include "common/robustness_log.hpp"
#include "drivers/natnet/natnet_client_encoder.hpp"
#include "drivers/natnet/natnet_clock.hpp"
#include "drivers/natnet/natnet_golden.hpp"
#include "drivers/natnet/natnet_parser.hpp"

// ---- allocation tracking: the largest single allocation while armed ----
// The replacement operator new/delete below pair malloc with free; GCC's optimiser (-O2)
// cannot see that and reports a mismatch through inlined library code.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
namespace {
std::atomic<bool> g_track{false};
std::atomic<size_t> g_max_alloc{0};
std::atomic<size_t> g_total_alloc{0};
}  // namespace

void* operator new(size_t n) {
  if (g_track.load(std::memory_order_relaxed)) {
    size_t m = g_max_alloc.load();
    while (n > m && !g_max_alloc.compare_exchange_weak(m, n)) {}
    g_total_alloc.fetch_add(n);
  }
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, size_t) noexcept { std::free(p); }

using namespace steadyhand::natnet;
using natnet_test::golden;

namespace {

Message parse_ok(const std::vector<uint8_t>& b, Version v) {
  Message m;
  ParseResult r = parse_message(b.data(), b.size(), v, m);
  EXPECT_TRUE(r.ok) << r.error << " at " << r.offset;
  return m;
}

void expect_golden_frame(const Frame& f, bool v41) {
  EXPECT_EQ(f.frame_number, 1234);
  EXPECT_TRUE(f.marker_sets.empty());
  EXPECT_TRUE(f.other_markers.empty());
  ASSERT_EQ(f.rigid_bodies.size(), 1u);
  const RigidBody& rb = f.rigid_bodies[0];
  EXPECT_EQ(rb.id, 1);
  EXPECT_EQ(rb.position_m.x, 0.5f);
  EXPECT_EQ(rb.position_m.y, 1.25f);
  EXPECT_EQ(rb.position_m.z, -0.75f);
  EXPECT_EQ(rb.orientation.x, 0.0f);
  EXPECT_EQ(rb.orientation.y, 0.70710677f);
  EXPECT_EQ(rb.orientation.z, 0.0f);
  EXPECT_EQ(rb.orientation.w, 0.70710677f);
  EXPECT_EQ(rb.mean_error_m, 0.0009765625f);
  EXPECT_EQ(rb.params, 0x0001);
  EXPECT_TRUE(rb.tracking_valid());
  EXPECT_TRUE(f.skeletons.empty());
  EXPECT_EQ(f.asset_count, 0);
  ASSERT_EQ(f.labeled_markers.size(), 1u);
  const LabeledMarker& m = f.labeled_markers[0];
  EXPECT_EQ(m.id, 0x00010001);
  EXPECT_EQ(m.position_m.x, 0.5f);
  EXPECT_EQ(m.position_m.y, 1.3125f);
  EXPECT_EQ(m.position_m.z, -0.75f);
  EXPECT_EQ(m.size_m, 0.015625f);
  EXPECT_EQ(m.params, 0x000A);
  EXPECT_FALSE(m.occluded());
  EXPECT_EQ(m.residual_m, 0.000244140625f);
  EXPECT_EQ(f.force_plate_count, 0);
  EXPECT_EQ(f.device_count, 0);
  EXPECT_EQ(f.timecode, 0u);
  EXPECT_EQ(f.timecode_subframe, 0u);
  EXPECT_EQ(f.timestamp_s, 12.5);
  EXPECT_EQ(f.mid_exposure_ticks, 1000000u);
  EXPECT_EQ(f.data_received_ticks, 1002000u);
  EXPECT_EQ(f.transmit_ticks, 1003500u);
  EXPECT_EQ(f.has_precision_timestamp, v41);
  EXPECT_EQ(f.precision_s, 0u);
  EXPECT_EQ(f.precision_fraction, 0u);
  EXPECT_EQ(f.params, 0);
}

void expect_golden_defs(const ModelDefinitions& d, bool names, bool rotation) {
  EXPECT_EQ(d.dataset_count, 2);
  EXPECT_FALSE(d.incomplete);
  ASSERT_EQ(d.rigid_bodies.size(), 1u);
  const RigidBodyDesc& rb = d.rigid_bodies[0];
  EXPECT_EQ(rb.name, "Hand");
  EXPECT_EQ(rb.id, 1);
  EXPECT_EQ(rb.parent_id, -1);
  EXPECT_EQ(rb.offset_m.x, 0.0f);
  EXPECT_EQ(rb.offset_m.y, 0.0f);
  EXPECT_EQ(rb.offset_m.z, 0.0f);
  EXPECT_EQ(rb.has_rotation_offset, rotation);
  if (rotation) {
    EXPECT_EQ(rb.rotation_offset.x, 0.0f);
    EXPECT_EQ(rb.rotation_offset.y, 0.0f);
    EXPECT_EQ(rb.rotation_offset.z, 0.0f);
    EXPECT_EQ(rb.rotation_offset.w, 1.0f);
  }
  ASSERT_EQ(rb.markers.size(), 1u);
  EXPECT_EQ(rb.markers[0].offset_m.x, 0.0625f);
  EXPECT_EQ(rb.markers[0].offset_m.y, 0.0f);
  EXPECT_EQ(rb.markers[0].offset_m.z, 0.0f);
  EXPECT_EQ(rb.markers[0].active_label, 0);
  EXPECT_EQ(rb.markers[0].name, names ? "Marker1" : "");
  ASSERT_EQ(d.marker_sets.size(), 1u);
  EXPECT_EQ(d.marker_sets[0].name, "Hand");
  ASSERT_EQ(d.marker_sets[0].marker_names.size(), 1u);
  EXPECT_EQ(d.marker_sets[0].marker_names[0], "Marker1");
}

}  // namespace

TEST(NatNetGolden, FrameV41) {
  Message m = parse_ok(golden("frame_v41_1rb_1lm.bin"), Version(4, 1));
  EXPECT_EQ(m.id, kFrameOfData);
  expect_golden_frame(m.frame, true);
  EXPECT_TRUE(m.frame.has_eod);
  // 4.2 .. 4.4 frames use the 4.1 layout.
  Message m42 = parse_ok(golden("frame_v41_1rb_1lm.bin"), Version(4, 2));
  expect_golden_frame(m42.frame, true);
}

TEST(NatNetGolden, FrameV41WithoutEndOfData) {
  Message m = parse_ok(golden("frame_v41_1rb_1lm_no_eod.bin"), Version(4, 1));
  expect_golden_frame(m.frame, true);
  EXPECT_FALSE(m.frame.has_eod);
}

TEST(NatNetGolden, FrameV31AsEveryPre41Version) {
  for (Version v : {Version(3, 0), Version(3, 1), Version(4, 0)}) {
    SCOPED_TRACE(v.to_string());
    Message m = parse_ok(golden("frame_v31_1rb_1lm.bin"), v);
    expect_golden_frame(m.frame, false);
    EXPECT_TRUE(m.frame.has_eod);
  }
}

TEST(NatNetGolden, FrameParsedWithTheWrongVersionIsRejected) {
  Message m;
  auto v31 = golden("frame_v31_1rb_1lm.bin");
  auto v41 = golden("frame_v41_1rb_1lm.bin");
  ParseResult a = parse_message(v31.data(), v31.size(), Version(4, 1), m);
  EXPECT_FALSE(a.ok);
  std::printf("3.1 frame as 4.1: %s\n", a.error.c_str());
  ParseResult b = parse_message(v41.data(), v41.size(), Version(3, 1), m);
  EXPECT_FALSE(b.ok);
  std::printf("4.1 frame as 3.1: %s\n", b.error.c_str());
  ParseResult c = parse_message(v41.data(), v41.size(), Version(2, 9), m);
  EXPECT_FALSE(c.ok);
  EXPECT_NE(c.error.find("2.9.0.0"), std::string::npos) << c.error;
}

TEST(NatNetGolden, ServerInfo) {
  for (bool mc : {true, false}) {
    Message m = parse_ok(golden(mc ? "serverinfo_motive310_natnet41_multicast.bin"
                                   : "serverinfo_motive310_natnet41_unicast.bin"),
                         Version());
    EXPECT_EQ(m.id, kServerInfo);
    const ServerInfo& s = m.server_info;
    EXPECT_EQ(s.app_name, "Motive");
    EXPECT_EQ(s.app_version, Version(3, 1, 0, 0));
    EXPECT_EQ(s.natnet_version, Version(4, 1, 0, 0));
    EXPECT_TRUE(s.has_connection_info);
    EXPECT_EQ(s.clock_hz, 10000000u);
    EXPECT_EQ(s.data_port, 1511);
    EXPECT_EQ(s.multicast, mc);
    EXPECT_EQ(s.multicast_group, (std::array<uint8_t, 4>{239, 255, 42, 99}));
  }
}

TEST(NatNetGolden, ServerInfoNameJunkAfterNulAndLegacyLength) {
  auto b = golden("serverinfo_motive310_natnet41_unicast.bin");
  std::memset(b.data() + 4 + 7, 'J', 200);  // junk after "Motive\0", as real Motive sends
  Message m = parse_ok(b, Version());
  EXPECT_EQ(m.server_info.app_name, "Motive");
  // A 264-byte (pre-3.0 style) payload: no connection block.
  b.resize(4 + 264);
  b[2] = 264 & 0xff;
  b[3] = 264 >> 8;
  Message m2 = parse_ok(b, Version());
  EXPECT_FALSE(m2.server_info.has_connection_info);
  EXPECT_EQ(m2.server_info.natnet_version, Version(4, 1, 0, 0));
}

TEST(NatNetGolden, ModelDefinitions) {
  {
    Message m = parse_ok(golden("modeldef_v31_hand.bin"), Version(3, 1));
    EXPECT_EQ(m.id, kModelDef);
    expect_golden_defs(m.model_defs, false, false);
    Message m30 = parse_ok(golden("modeldef_v31_hand.bin"), Version(3, 0));
    expect_golden_defs(m30.model_defs, false, false);
  }
  {
    Message m = parse_ok(golden("modeldef_v41_hand.bin"), Version(4, 1));
    expect_golden_defs(m.model_defs, true, false);
  }
  {
    Message m = parse_ok(golden("modeldef_v42_hand.bin"), Version(4, 2));
    expect_golden_defs(m.model_defs, true, true);
  }
}

TEST(NatNetGolden, HeaderOnlyMessages) {
  Message a = parse_ok(golden("request_modeldef.bin"), Version());
  EXPECT_EQ(a.id, kRequestModelDef);
  EXPECT_EQ(a.payload_size, 0u);
  Message b = parse_ok(golden("keepalive.bin"), Version());
  EXPECT_EQ(b.id, kKeepAlive);
}

TEST(NatNetClientEncoder, GoldenBytes) {
  ConnectRequest lib;
  lib.client_name = "NatNetLib";
  lib.client_app_version = Version(4, 4, 0, 0);
  lib.client_natnet_version = Version(4, 4, 0, 0);
  EXPECT_EQ(encode_connect(lib), golden("connect_libnatnet_style_269.bin"));

  ConnectRequest py;
  py.client_name = "Ping";
  py.requested_bitstream = Version(4, 1, 0, 0);
  py.trailing_zero_bytes = 2;
  EXPECT_EQ(encode_connect(py), golden("connect_python_sdk_style_271.bin"));

  EXPECT_EQ(encode_request_model_def(), golden("request_modeldef.bin"));
  EXPECT_EQ(encode_keep_alive(), golden("keepalive.bin"));
}

TEST(NatNetClientEncoder, OtherMessages) {
  EXPECT_EQ(encode_disconnect(), (std::vector<uint8_t>{9, 0, 0, 0}));
  EXPECT_EQ(encode_request("FrameRate"),
            (std::vector<uint8_t>{2, 0, 10, 0, 'F', 'r', 'a', 'm', 'e', 'R', 'a', 't', 'e', 0}));
  EXPECT_EQ(encode_echo_request(0x0102030405060708ULL),
            (std::vector<uint8_t>{12, 0, 8, 0, 8, 7, 6, 5, 4, 3, 2, 1}));
  auto c = encode_connect(default_connect_request());
  ASSERT_EQ(c.size(), 273u);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(c.data() + 4)), "steadyhand");
  EXPECT_EQ(c[4 + 260], 4);  // client NatNet 4.1
  EXPECT_EQ(c[4 + 265], 0);  // server-default bitstream
  ConnectRequest big;
  big.client_name.assign(300, 'x');
  EXPECT_THROW(encode_connect(big), std::invalid_argument);
}

TEST(NatNetVersion, ParseAndCompare) {
  Version v;
  ASSERT_TRUE(Version::parse("4.1", v));
  EXPECT_EQ(v, Version(4, 1, 0, 0));
  ASSERT_TRUE(Version::parse("3.0.1.2", v));
  EXPECT_EQ(v.to_string(), "3.0.1.2");
  EXPECT_FALSE(Version::parse("4", v));
  EXPECT_FALSE(Version::parse("4.x", v));
  EXPECT_FALSE(Version::parse("4.1.", v));
  EXPECT_FALSE(Version::parse("256.1", v));
  EXPECT_FALSE(Version::parse("1.2.3.4.5", v));
  EXPECT_TRUE(Version(4, 2).at_least(4, 1));
  EXPECT_FALSE(Version(4, 0).at_least(4, 1));
  EXPECT_TRUE(Version(5, 0).at_least(4, 1));
}

// ---- hostile input ---------------------------------------------------------------------

namespace {

void patch_size(std::vector<uint8_t>& b) {
  uint16_t n = static_cast<uint16_t>(b.size() - 4);
  std::memcpy(b.data() + 2, &n, 2);
}

struct Case {
  const char* file;
  Version v;
};
const Case kCases[] = {
    {"frame_v41_1rb_1lm.bin", Version(4, 1)},
    {"frame_v31_1rb_1lm.bin", Version(3, 1)},
    {"frame_v31_1rb_1lm.bin", Version(4, 0)},
    {"frame_v41_1rb_1lm_no_eod.bin", Version(4, 1)},
    {"modeldef_v41_hand.bin", Version(4, 1)},
    {"modeldef_v31_hand.bin", Version(3, 1)},
    {"modeldef_v42_hand.bin", Version(4, 2)},
    {"serverinfo_motive310_natnet41_unicast.bin", Version(4, 1)},
};

}  // namespace

TEST(NatNetHostile, EveryTruncationIsRejected) {
  size_t rejected = 0, total = 0;
  size_t raw_tried = 0, raw_rejected = 0, as_expected = 0;
  for (const Case& c : kCases) {
    auto full = golden(c.file);
    for (size_t len = 0; len < full.size(); ++len) {
      std::vector<uint8_t> b(full.begin(), full.begin() + static_cast<long>(len));
      Message m;
      // As received (header says more than the datagram holds) ...
      ParseResult r = parse_message(b.data(), b.size(), c.v, m);
      ++raw_tried;
      if (!r.ok) ++raw_rejected;
      EXPECT_FALSE(r.ok) << c.file << " cut at " << len;
      // ... and with a consistent header: the body itself is short.
      if (len >= 4) {
        patch_size(b);
        ParseResult r2 = parse_message(b.data(), b.size(), c.v, m);
        ++total;
        if (!r2.ok) ++rejected;
        // Only the no-EOD frame cut to the EOD-less length could be legal; none is here
        // except the exact 4-byte-shorter cut of a frame with EOD (that is "no EOD").
        bool legal_cut = std::string(c.file).rfind("frame_", 0) == 0 &&
                         std::string(c.file).find("no_eod") == std::string::npos &&
                         len == full.size() - 4;
        bool legal_si = std::string(c.file).rfind("serverinfo", 0) == 0 && len - 4 >= 264;
        if (!legal_cut && !legal_si) {
          EXPECT_FALSE(r2.ok) << c.file << " consistent cut at " << len;
        }
        if (!r2.ok || legal_cut || legal_si) ++as_expected;
      }
    }
  }
  std::printf("consistent truncations rejected: %zu of %zu\n", rejected, total);
  using steadyhand::testing::log_fault;
  log_fault("natnet",
            "truncated datagrams, header declaring the full size (every cut of 8 golden "
            "packets)",
            raw_tried, raw_rejected, "every one rejected (no crash, no out-of-bounds read)",
            std::to_string(raw_rejected) + " of " + std::to_string(raw_tried) + " rejected");
  log_fault("natnet",
            "truncated datagrams with a consistent header (every cut of 8 golden packets)", total,
            as_expected,
            "rejected, except the legal cuts (a frame without its end-of-data tag, a server info "
            "with the legacy length)",
            std::to_string(rejected) + " of " + std::to_string(total) + " rejected, " +
                std::to_string(total - rejected) + " parsed; " + std::to_string(as_expected) +
                " as expected");
}

TEST(NatNetHostile, LyingAndNegativeCounts) {
  size_t tried = 0, refused = 0;
  size_t worst_alloc = 0;
  auto b = golden("frame_v41_1rb_1lm.bin");
  const size_t rb_count_at = 0x18;
  for (int32_t lie : {0x7fffffff, -1, 2, 1000000, -2147483647 - 1}) {
    auto x = b;
    std::memcpy(x.data() + rb_count_at, &lie, 4);
    Message m;
    g_max_alloc = 0;
    g_track = true;
    ParseResult r = parse_message(x.data(), x.size(), Version(4, 1), m);
    g_track = false;
    ++tried;
    if (!r.ok && g_max_alloc.load() < 4096u) ++refused;
    worst_alloc = std::max(worst_alloc, g_max_alloc.load());
    EXPECT_FALSE(r.ok) << lie;
    EXPECT_LT(g_max_alloc.load(), 4096u) << "count " << lie << " sized an allocation";
    std::printf("count %d -> %s (largest allocation %zu bytes)\n", lie, r.error.c_str(),
                g_max_alloc.load());
  }
  // Section byte size lies.
  for (int32_t lie : {-1, 39, 37, 0x7fffffff}) {
    auto x = b;
    std::memcpy(x.data() + rb_count_at + 4, &lie, 4);
    Message m;
    const bool ok = parse_message(x.data(), x.size(), Version(4, 1), m).ok;
    ++tried;
    if (!ok) ++refused;
    EXPECT_FALSE(ok) << lie;
  }
  // 3.1 layout: a huge labeled-marker count.
  auto c = golden("frame_v31_1rb_1lm.bin");
  int32_t huge = 50000;
  std::memcpy(c.data() + 0x3e, &huge, 4);
  Message m;
  // Model definitions: huge marker count and dataset count.
  auto d = golden("modeldef_v41_hand.bin");
  std::memcpy(d.data() + 0x29, &huge, 4);
  auto e = golden("modeldef_v31_hand.bin");
  std::memcpy(e.data() + 4, &huge, 4);
  const bool ok_c = parse_message(c.data(), c.size(), Version(3, 1), m).ok;
  const bool ok_d = parse_message(d.data(), d.size(), Version(4, 1), m).ok;
  const bool ok_e = parse_message(e.data(), e.size(), Version(3, 1), m).ok;
  tried += 3;
  refused += !ok_c + !ok_d + !ok_e;
  EXPECT_FALSE(ok_c);
  EXPECT_FALSE(ok_d);
  EXPECT_FALSE(ok_e);
  steadyhand::testing::log_fault(
      "natnet", "lying and negative counts and section sizes (frames 3.1/4.1, model definitions)",
      tried, refused, "every one rejected without sizing an allocation from the count",
      std::to_string(refused) + " of " + std::to_string(tried) +
          " rejected; largest allocation while parsing a lying count " +
          std::to_string(worst_alloc) + " bytes");
}

TEST(NatNetHostile, RandomMutationsNeverCrashOrAllocateUnboundedly) {
  std::mt19937 rng(42);
  size_t ok = 0, bad = 0;
  size_t worst = 0;
  size_t bounded = 0;  // parsed or rejected, with every allocation under 64 KiB
  for (const Case& c : kCases) {
    auto base = golden(c.file);
    for (int iter = 0; iter < 4000; ++iter) {
      auto b = base;
      int edits = 1 + static_cast<int>(rng() % 4);
      for (int e = 0; e < edits; ++e) {
        size_t at = rng() % b.size();
        switch (rng() % 4) {
          case 0: b[at] = static_cast<uint8_t>(rng()); break;
          case 1: b[at] ^= static_cast<uint8_t>(1u << (rng() % 8)); break;
          case 2: {  // plant an extreme 32-bit value
            int32_t v = (rng() % 2) ? 0x7fffffff : static_cast<int32_t>(rng());
            if (at + 4 <= b.size()) std::memcpy(b.data() + at, &v, 4);
            break;
          }
          default: b.resize(4 + rng() % (b.size() - 3)); break;
        }
      }
      if (rng() % 2) patch_size(b);
      Message m;
      g_max_alloc = 0;
      g_track = true;
      ParseResult r = parse_message(b.data(), b.size(), c.v, m);
      g_track = false;
      worst = std::max(worst, g_max_alloc.load());
      if (g_max_alloc.load() < 64u * 1024u) ++bounded;
      (r.ok ? ok : bad)++;
    }
  }
  std::printf("mutations: %zu accepted, %zu rejected; largest single allocation %zu bytes\n", ok,
              bad, worst);
  steadyhand::testing::log_fault(
      "natnet", "random mutations of 8 golden packets (bytes, bit flips, extreme ints, cuts)",
      ok + bad, bounded,
      "each rejected or parsed without a crash, every allocation < 64 KiB, more rejected than "
      "parsed",
      std::to_string(bad) + " rejected, " + std::to_string(ok) + " parsed; largest allocation " +
          std::to_string(worst) + " bytes");
  EXPECT_LT(worst, 64u * 1024u);
  EXPECT_GT(bad, ok);
}

TEST(NatNetHostile, OversizedAndUnknown) {
  auto b = golden("frame_v41_1rb_1lm.bin");
  b.insert(b.end(), 100, 0xAB);
  Message m;
  ParseResult r = parse_message(b.data(), b.size(), Version(4, 1), m);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("oversized"), std::string::npos) << r.error;
  patch_size(b);
  const bool ok_patched = parse_message(b.data(), b.size(), Version(4, 1), m).ok;
  std::vector<uint8_t> unk{77, 0, 0, 0};
  const bool ok_unknown = parse_message(unk.data(), unk.size(), Version(4, 1), m).ok;
  const bool ok_empty = parse_message(nullptr, 0, Version(4, 1), m).ok;
  std::vector<uint8_t> nonul{1, 0, 3, 0, 'a', 'b', 'c'};
  const bool ok_nonul = parse_message(nonul.data(), nonul.size(), Version(4, 1), m).ok;
  EXPECT_FALSE(ok_patched);
  EXPECT_FALSE(ok_unknown);
  EXPECT_FALSE(ok_empty);
  EXPECT_FALSE(ok_nonul);
  const int refused = !r.ok + !ok_patched + !ok_unknown + !ok_empty + !ok_nonul;
  steadyhand::testing::log_fault(
      "natnet",
      "oversized frame (junk after, with and without a matching header), unknown "
      "message id, empty datagram, string without NUL",
      5, static_cast<uint64_t>(refused), "every one rejected",
      std::to_string(refused) + " of 5 rejected; oversized: '" + r.error + "'");
}

TEST(NatNetParser, NoAllocationPerFrameOnceWarm) {
  auto b = golden("frame_v41_1rb_1lm.bin");
  Frame f;
  ASSERT_TRUE(parse_frame(b.data() + 4, b.size() - 4, Version(4, 1), f).ok);
  g_total_alloc = 0;
  g_track = true;
  for (int i = 0; i < 1000; ++i) (void)parse_frame(b.data() + 4, b.size() - 4, Version(4, 1), f);
  g_track = false;
  EXPECT_EQ(g_total_alloc.load(), 0u);
}

// ---- clock alignment -----------------------------------------------------------------

TEST(NatNetClock, RecoversOffsetFromJitteredArrivals) {
  OpticalClock c;
  std::mt19937 rng(7);
  std::exponential_distribution<double> jitter(1.0 / 300e3);  // mean 0.3 ms extra delay
  const uint64_t hz = 10000000;
  const int64_t offset = 123456789000LL;  // host = server + offset
  const int64_t min_delay = 50000;        // 50 us
  double worst = 0;
  for (int i = 0; i < 2000; ++i) {
    uint64_t tx = 1000000 + static_cast<uint64_t>(i) * hz / 120;
    uint64_t mid = tx - 35000;
    int64_t arrival =
        OpticalClock::ticks_to_ns(tx, hz) + offset + min_delay + static_cast<int64_t>(jitter(rng));
    int64_t t = c.align(mid, tx, hz, arrival);
    int64_t truth = OpticalClock::ticks_to_ns(mid, hz) + offset;
    if (i > 120) worst = std::max(worst, std::abs(static_cast<double>(t - truth)));
    EXPECT_LE(t, arrival);
  }
  std::printf("clock alignment: worst error after 1 s %.1f us (min one-way delay 50 us)\n",
              worst / 1e3);
  EXPECT_LT(worst, 200e3);
  // A server restart with a new tick origin resets the estimate.
  int64_t arrival = 500000000000LL;
  int64_t t = c.align(0, 35000, hz, arrival);
  EXPECT_EQ(c.resets(), 1u);
  EXPECT_EQ(t, arrival - 3500000);
}

TEST(NatNetClock, TicksToNs) {
  EXPECT_EQ(OpticalClock::ticks_to_ns(10000000, 10000000), 1000000000);
  EXPECT_EQ(OpticalClock::ticks_to_ns(3312787ULL * 427590ULL, 3312787), 427590000000000LL);
  EXPECT_EQ(OpticalClock::ticks_to_ns(5, 0), 0);
}
