// NatNet benchmarks:
//  1. parse cost of one frame with 1 rigid body + 20 labeled markers (NatNet 4.1 and 3.1);
//  2. latency from the emulator sending a frame to (a) the driver pushing the sample into the
//     core and (b) the position being readable through sh_tracker_get_channel_state.
// The emulator encodes its send time into the streamed position (x = scene time, with the
// camera-latency model off), so each sample carries the instant its frame was built and sent.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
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

void latency_bench(double seconds) {
  natnet_emu::EmulatorConfig c;
  c.command_port = 0;
  c.data_port = 0;
  c.markers = 20;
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
  std::string uri = "natnet://127.0.0.1:" + std::to_string(emu.command_port()) + "?rigid_body=1";
  sh_source_id src = 0;
  if (sh_tracker_add_source(tr, uri.c_str(), &src) != SH_OK) {
    std::printf("add_source failed: %s\n", sh_get_last_error_message());
    return;
  }
  sh_channel_info info[SH_MAX_CHANNELS];
  for (auto& i : info) i.struct_size = sizeof i;
  uint32_t n = 0;
  sh_tracker_enumerate_channels(tr, SH_MAX_CHANNELS, &n, info);
  sh_channel_id ch = info[0].id;
  sh_tracker_start(tr);

  std::vector<double> readable_us, stamp_err_us;
  uint64_t last = 0;
  const int64_t end = monotonic_ns() + static_cast<int64_t>(seconds * 1e9);
  while (monotonic_ns() < end) {
    sh_channel_state s{};
    s.struct_size = sizeof s;
    sh_tracker_get_channel_state(tr, ch, &s);
    const int64_t now = monotonic_ns();
    if (s.samples != last && (s.flags & SH_CHANNEL_VALID)) {
      if (last != 0) {
        const double sent_ns =
            static_cast<double>(emu.start_ns()) + static_cast<double>(s.position_m.x) * 1e9;
        readable_us.push_back((static_cast<double>(now) - sent_ns) * 1e-3);
        stamp_err_us.push_back((static_cast<double>(s.timestamp_ns) - sent_ns) * 1e-3);
      }
      last = s.samples;
    }
    // Busy read (an engine polls once per frame; this measures the pipeline, not the poll).
  }
  sh_source_status st{};
  st.struct_size = sizeof st;
  sh_tracker_get_source_status(tr, src, &st);
  sh_tracker_destroy(tr);
  emu.stop();
  Stats r = stats(readable_us), e = stats(stamp_err_us);
  std::printf(
      "latency emulator send -> position readable via sh_tracker_get_channel_state, %zu frames: "
      "mean %.1f us, p50 %.1f us, p99 %.1f us, max %.1f us\n",
      r.n, r.mean, r.p50, r.p99, r.max);
  std::printf(
      "sample timestamp (aligned optical time) minus true send time: mean %.1f us, p50 %.1f us, "
      "p99 %.1f us, max %.1f us\n",
      e.mean, e.p50, e.p99, e.max);
  std::printf("source: %.1f Hz measured, %llu packets, %llu malformed, %llu dropped\n",
              st.sample_rate_hz, static_cast<unsigned long long>(st.packets),
              static_cast<unsigned long long>(st.malformed_packets),
              static_cast<unsigned long long>(st.dropped_frames));
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = argc > 1 ? std::atof(argv[1]) : 5.0;
  parse_bench(natnet_emu::Ver{4, 1, 0, 0});
  parse_bench(natnet_emu::Ver{3, 1, 0, 0});
  latency_bench(seconds);
  return 0;
}
