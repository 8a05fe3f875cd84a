// NatNet benchmarks:
//  1. parse cost of one frame with 1 rigid body + 20 labeled markers (NatNet 4.1 and 3.1);
//  2. latency from the emulator sending a frame to the position being readable through
//     sh_tracker_get_channel_state, and its stages from the channel statistics: one rigid body
//     at 120 Hz, and two at 240 Hz (one source each).
// The emulator encodes its send time into the streamed position (x = scene time, with the
// camera-latency model off), so each sample carries the instant its frame was built and sent.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "base/clock.hpp"
#include "drivers/natnet/natnet_parser.hpp"
#include "natnet/natnet_emulator.hpp"
#include "natnet/natnet_server_encoder.hpp"
#include "steadyhand/steadyhand.h"

using namespace steadyhand;

namespace {

std::string g_md;  // the markdown for bench/RESULTS.md

struct Stats {
  double mean = 0, p50 = 0, p99 = 0, max = 0;
  size_t n = 0;
};

Stats stats(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.n = v.size();
  for (double x : v) s.mean += x;
  s.mean /= static_cast<double>(v.size());
  s.p50 = v[v.size() / 2];
  s.p99 = v[std::min(v.size() - 1, static_cast<size_t>(static_cast<double>(v.size()) * 0.99))];
  s.max = v.back();
  return s;
}

void parse_bench(natnet_emu::Ver v) {
  natnet_emu::FrameOut f;
  f.frame_number = 1;
  f.rigid_bodies.push_back(natnet_emu::RigidBodyOut{});
  for (int k = 0; k < 20; ++k) {
    natnet_emu::LabeledMarkerOut m;
    m.id = 0x00010001 + k;
    m.position = {0.01f * static_cast<float>(k), 1.0f, -0.3f};
    m.params = 0x0A;
    f.labeled_markers.push_back(m);
  }
  natnet_emu::FrameLayout layout;
  layout.version = v;
  natnet_emu::Bytes b = natnet_emu::encode_frame(f, layout);
  natnet::Version pv(v[0], v[1], v[2], v[3]);
  natnet::Message m;
  const int warm = 1000, iters = 200000;
  for (int i = 0; i < warm; ++i) natnet::parse_message(b.data(), b.size(), pv, m);
  double best = 1e30;
  for (int rep = 0; rep < 5; ++rep) {
    auto t0 = std::chrono::steady_clock::now();
    size_t ok = 0;
    for (int i = 0; i < iters; ++i) ok += natnet::parse_message(b.data(), b.size(), pv, m).ok;
    auto t1 = std::chrono::steady_clock::now();
    if (ok != static_cast<size_t>(iters)) std::printf("parse failed!\n");
    best = std::min(best, std::chrono::duration<double, std::nano>(t1 - t0).count() / iters);
  }
  std::printf(
      "parse NatNet %d.%d frame, 1 rigid body + 20 labeled markers (%zu bytes): %.0f ns/frame "
      "(best of 5 x %d)\n",
      v[0], v[1], b.size(), best, iters);
}

/// `bodies` rigid bodies at `rate_hz`, one NatNet source (client) each, bound to the right and
/// the left wrist.
void latency_bench(double seconds, double rate_hz, int bodies) {
  natnet_emu::EmulatorConfig c;
  c.command_port = 0;
  c.data_port = 0;
  c.markers = 20;
  c.rate_hz = rate_hz;
  c.rigid_bodies = bodies;
  c.exposure_to_transmit_s = 0;  // mid-exposure = transmit = send time
  c.pose = [](double t) {
    natnet_emu::ScenePose p;
    p.position_m = {t, 1.0, -0.3};  // x carries the send time (float: ~1 us resolution < 16 s)
    return p;
  };
  natnet_emu::Emulator emu(c);
  emu.start();

  sh_tracker_desc d;
  sh_tracker_desc_init(&d);
  sh_tracker* tr = nullptr;
  sh_tracker_create(&d, &tr);
  std::vector<sh_source_id> src(static_cast<size_t>(bodies));
  std::vector<sh_channel_id> ch(static_cast<size_t>(bodies));
  for (int b = 0; b < bodies; ++b) {
    std::string uri = "natnet://127.0.0.1:" + std::to_string(emu.command_port()) +
                      "?rigid_body=" + std::to_string(1 + b) + "&hand=" + (b ? "left" : "right");
    if (sh_tracker_add_source(tr, uri.c_str(), &src[static_cast<size_t>(b)]) != SH_OK) {
      std::printf("add_source failed: %s\n", sh_get_last_error_message());
      return;
    }
  }
  sh_channel_info info[SH_MAX_CHANNELS];
  for (auto& i : info) i.struct_size = sizeof i;
  uint32_t n = 0;
  sh_tracker_enumerate_channels(tr, SH_MAX_CHANNELS, &n, info);
  for (uint32_t i = 0; i < n; ++i) {
    for (int b = 0; b < bodies; ++b) {
      if (info[i].source == src[static_cast<size_t>(b)]) ch[static_cast<size_t>(b)] = info[i].id;
    }
  }
  sh_tracker_start(tr);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  sh_tracker_reset_channel_statistics(tr, SH_INVALID_ID);

  std::vector<double> readable_us, stamp_err_us;
  std::vector<uint64_t> last(static_cast<size_t>(bodies), 0);
  const int64_t end = monotonic_ns() + static_cast<int64_t>(seconds * 1e9);
  while (monotonic_ns() < end) {
    for (int b = 0; b < bodies; ++b) {
      sh_channel_state s{};
      s.struct_size = sizeof s;
      sh_tracker_get_channel_state(tr, ch[static_cast<size_t>(b)], &s);
      const int64_t now = monotonic_ns();
      uint64_t& l = last[static_cast<size_t>(b)];
      if (s.samples != l && (s.flags & SH_CHANNEL_VALID)) {
        if (l != 0) {
          const double sent_ns = static_cast<double>(emu.start_ns()) +
                                 (static_cast<double>(s.position_m.x) - 0.2 * b) * 1e9;
          readable_us.push_back((static_cast<double>(now) - sent_ns) * 1e-3);
          stamp_err_us.push_back((static_cast<double>(s.timestamp_ns) - sent_ns) * 1e-3);
        }
        l = s.samples;
      }
    }
    // Busy read (an engine polls once per frame; this measures the pipeline, not the poll).
  }
  uint64_t gaps = 0, dropped = 0, malformed = 0;
  double rate = 1e9;
  std::vector<double> total_p99;
  for (int b = 0; b < bodies; ++b) {
    sh_source_status st{};
    st.struct_size = sizeof st;
    sh_tracker_get_source_status(tr, src[static_cast<size_t>(b)], &st);
    rate = std::min(rate, st.sample_rate_hz);
    dropped += st.dropped_frames;
    malformed += st.malformed_packets;
    sh_channel_statistics cs{};
    cs.struct_size = sizeof cs;
    sh_tracker_get_channel_statistics(tr, ch[static_cast<size_t>(b)], &cs);
    gaps += cs.sequence_gaps;
    total_p99.push_back(static_cast<double>(cs.total.p99_ns) * 1e-3);
    auto us = [](int64_t ns) { return static_cast<double>(ns) * 1e-3; };
    std::printf(
        "  body %d stages (us, p50/p99): transport wait %.0f/%.0f, decode %.1f/%.1f, "
        "filter %.1f/%.1f, solve %.1f/%.1f, publish %.1f/%.1f, total %.0f/%.0f\n",
        b + 1, us(cs.transport_wait.p50_ns), us(cs.transport_wait.p99_ns), us(cs.decode.p50_ns),
        us(cs.decode.p99_ns), us(cs.filter.p50_ns), us(cs.filter.p99_ns), us(cs.solve.p50_ns),
        us(cs.solve.p99_ns), us(cs.publish.p50_ns), us(cs.publish.p99_ns), us(cs.total.p50_ns),
        us(cs.total.p99_ns));
  }
  sh_tracker_destroy(tr);
  emu.stop();
  Stats r = stats(readable_us), e = stats(stamp_err_us);
  std::printf(
      "%d rigid bod%s at %.0f Hz: latency emulator send -> position readable via "
      "sh_tracker_get_channel_state, %zu frames: mean %.1f us, p50 %.1f us, p99 %.1f us, max "
      "%.1f us\n",
      bodies, bodies == 1 ? "y" : "ies", rate_hz, r.n, r.mean, r.p50, r.p99, r.max);
  std::printf(
      "sample timestamp (aligned optical time) minus true send time: mean %.1f us, p50 %.1f us, "
      "p99 %.1f us, max %.1f us\n",
      e.mean, e.p50, e.p99, e.max);
  std::printf(
      "sources: slowest %.1f Hz measured, %llu malformed, %llu dropped frames, %llu sequence "
      "gaps\n",
      rate, static_cast<unsigned long long>(malformed), static_cast<unsigned long long>(dropped),
      static_cast<unsigned long long>(gaps));
  char row[256];
  std::snprintf(row, sizeof row, "| %d at %.0f Hz | %.0f / %.0f / %.0f | %.0f Hz | %llu |\n",
                bodies, rate_hz, r.p50, r.p99, r.max, rate, static_cast<unsigned long long>(gaps));
  g_md += row;
}

}  // namespace

// natnet_bench [SECONDS] [--markdown FILE]
int main(int argc, char** argv) {
  double seconds = argc > 1 && argv[1][0] != '-' ? std::atof(argv[1]) : 5.0;
  std::string out;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--markdown") && i + 1 < argc) out = argv[++i];
  }
  parse_bench(natnet_emu::Ver{4, 1, 0, 0});
  parse_bench(natnet_emu::Ver{3, 1, 0, 0});
  g_md =
      "## Through the NatNet emulator (UDP, 127.0.0.1)\n\n"
      "`bench/natnet/natnet_bench.cpp`: one NatNet client (source) per rigid body, 20 labeled "
      "markers per frame. Latency: the emulator's send to the position readable through "
      "`sh_tracker_get_channel_state` (busy polling), µs p50 / p99 / max; the sequence gaps are "
      "from the frame numbers.\n\n"
      "| rigid bodies | latency | slowest source | sequence gaps |\n| --- | --- | --- | --- |\n";
  latency_bench(seconds, 120, 1);
  latency_bench(seconds, 240, 2);
  std::printf("\n%s", g_md.c_str());
  if (!out.empty()) std::ofstream(out) << g_md;
  return 0;
}
