// Yost 3-Space driver benchmark (printed, not asserted):
//  1. decode cost per streamed packet (FrameDecoder + component parse, in memory);
//  2. end-to-end latency, emulator writes a packet -> its sample is readable through the
//     C API (p50/p99), three sensors at 200 Hz on pseudo-terminals;
//  3. CPU use of the tracker's threads (driver threads) while streaming, per thread.
#include <dirent.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "drivers/yost/codec.hpp"
#include "steadyhand/steadyhand.h"
#include "yost_emulator.hpp"

using namespace steadyhand;

namespace {

int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::vector<uint8_t> make_packet(uint32_t ts) {
  // Header 0x4F + 36 bytes of 0x25 data.
  std::vector<uint8_t> d;
  auto f32 = [&](float v) {
    uint32_t u;
    std::memcpy(&u, &v, 4);
    for (int s = 24; s >= 0; s -= 8) d.push_back(static_cast<uint8_t>(u >> s));
  };
  for (int i = 0; i < 9; ++i) f32(0.1f * static_cast<float>(i + 1) + static_cast<float>(ts % 7));
  unsigned sum = 0;
  for (uint8_t b : d) sum += b;
  std::vector<uint8_t> p = {0,
                            static_cast<uint8_t>(ts >> 24),
                            static_cast<uint8_t>(ts >> 16),
                            static_cast<uint8_t>(ts >> 8),
                            static_cast<uint8_t>(ts),
                            0xFF,
                            static_cast<uint8_t>(sum),
                            36};
  p.insert(p.end(), d.begin(), d.end());
  return p;
}

void bench_decode() {
  const int n = 200000;
  std::vector<uint8_t> stream;
  for (int i = 0; i < 1000; ++i) {
    auto p = make_packet(static_cast<uint32_t>(i) * 5000u);
    stream.insert(stream.end(), p.begin(), p.end());
  }
  yost::FrameDecoder d;
  d.set_stream_length(36);
  float sink = 0;
  int64_t t0 = now_ns();
  for (int rep = 0; rep < n / 1000; ++rep) {
    for (size_t at = 0; at < stream.size(); at += 512) {
      d.push(stream.data() + at, std::min<size_t>(512, stream.size() - at));
      while (const yost::Frame* f = d.next()) {
        yost::Components c = yost::parse_components(f->data.data());
        sink += c.gyro.x() + c.mag.z();
      }
    }
  }
  int64_t t = now_ns() - t0;
  std::printf(
      "decode: %llu packets, %.1f ns per packet (header check, checksum, copy, 9 floats)%s\n",
      static_cast<unsigned long long>(d.stats().stream_frames),
      static_cast<double>(t) / static_cast<double>(d.stats().stream_frames),
      sink == 12345.0f ? " " : "");
}

std::map<int, double> thread_cpu_s() {
  std::map<int, double> out;
  DIR* dir = opendir("/proc/self/task");
  if (!dir) return out;
  const double tick = static_cast<double>(sysconf(_SC_CLK_TCK));
  while (dirent* e = readdir(dir)) {
    if (e->d_name[0] == '.') continue;
    std::ifstream f(std::string("/proc/self/task/") + e->d_name + "/stat");
    std::string line;
    std::getline(f, line);
    size_t rp = line.rfind(')');
    if (rp == std::string::npos) continue;
    std::istringstream is(line.substr(rp + 2));
    std::string field;
    std::vector<std::string> v;
    while (is >> field) v.push_back(field);
    if (v.size() < 13) continue;
    out[std::atoi(e->d_name)] = (std::atof(v[11].c_str()) + std::atof(v[12].c_str())) / tick;
  }
  closedir(dir);
  return out;
}

std::string thread_name(int tid) {
  std::ifstream f("/proc/self/task/" + std::to_string(tid) + "/comm");
  std::string s;
  std::getline(f, s);
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = argc > 1 ? std::atof(argv[1]) : 10.0;
  bench_decode();

  char tmpl[] = "/tmp/steadyhand_yost_bench_XXXXXX";
  const char* dir = mkdtemp(tmpl);
  if (!dir) return 1;
  yost_emu::Config cfg;
  cfg.sensors = 3;
  cfg.glove.motion = sim::Motion::SlowRotation;
  cfg.link_dir = dir;
  yost_emu::Emulator emu(cfg);
  emu.start();
  emu.record_writes(true);
  sh_tracker_desc desc;
  sh_tracker_desc_init(&desc);
  sh_tracker* tr = nullptr;
  if (sh_tracker_create(&desc, &tr) != SH_OK) return 1;
  static const char* const kSeg[] = {"palm", "index_proximal", "index_intermediate"};
  sh_source_id ids[3];
  for (int i = 0; i < 3; ++i) {
    std::string uri = std::string("yost:") + dir + "/imu" + std::to_string(i) +
                      "?segment=" + kSeg[i] + "&rate_hz=200";
    if (sh_tracker_add_source(tr, uri.c_str(), &ids[i]) != SH_OK) {
      std::fprintf(stderr, "%s\n", sh_get_last_error_message());
      return 1;
    }
  }
  sh_channel_info info[8];
  for (auto& c : info) c.struct_size = sizeof c;
  uint32_t nch = 0;
  sh_tracker_enumerate_channels(tr, 8, &nch, info);
  sh_tracker_start(tr);
  std::this_thread::sleep_for(std::chrono::seconds(1));

  // Phase 1: CPU of the tracker's threads, nobody polling.
  const int self_tid = static_cast<int>(getpid());
  auto c0 = thread_cpu_s();
  int64_t w0 = now_ns();
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds / 2));
  auto c1 = thread_cpu_s();
  double wall = static_cast<double>(now_ns() - w0) * 1e-9;
  double drivers = 0;
  std::printf("threads over %.1f s (3 sensors x 200 Hz):\n", wall);
  for (auto& [tid, t] : c1) {
    double d = t - (c0.count(tid) ? c0[tid] : 0.0);
    std::string name = thread_name(tid);
    bool others = tid == self_tid || name == "sh-yost-emu";
    if (!others) drivers += d;
    std::printf("  tid %d %-16s %.2f %% of one core%s\n", tid, name.c_str(), 100.0 * d / wall,
                tid == self_tid         ? " (bench main)"
                : name == "sh-yost-emu" ? " (emulator)"
                                        : "");
  }
  std::printf(
      "tracker/driver threads together: %.2f %% of one core (clock tick resolution %ld Hz)\n",
      100.0 * drivers / wall, sysconf(_SC_CLK_TCK));

  // Phase 2: latency. Poll every channel's state; when a new sample shows up, compare with the
  // time the emulator wrote that packet.
  std::vector<double> lat_us;
  uint64_t last[8] = {0};
  const int64_t end = now_ns() + static_cast<int64_t>(seconds / 2 * 1e9);
  while (now_ns() < end) {
    for (uint32_t c = 0; c < nch && c < 8; ++c) {
      sh_channel_state st{};
      st.struct_size = sizeof st;
      if (sh_tracker_get_channel_state(tr, info[c].id, &st) != SH_OK) continue;
      if (st.samples != last[c]) {
        int64_t seen = now_ns();
        int sensor = -1;
        for (int i = 0; i < 3; ++i) {
          if (info[c].source == ids[i]) sensor = i;
        }
        int64_t w = sensor >= 0 ? emu.write_time_ns(sensor, st.samples) : 0;
        if (last[c] != 0 && w > 0 && st.samples == last[c] + 1) {
          lat_us.push_back(static_cast<double>(seen - w) * 1e-3);
        }
        last[c] = st.samples;
      }
    }
    std::this_thread::sleep_for(std::chrono::microseconds(20));
  }
  std::sort(lat_us.begin(), lat_us.end());
  if (!lat_us.empty()) {
    auto pct = [&](double p) {
      return lat_us[static_cast<size_t>(p * static_cast<double>(lat_us.size() - 1))];
    };
    std::printf(
        "latency emulator write -> sample readable (C API channel state), %zu samples: "
        "p50 %.0f us, p99 %.0f us, max %.0f us (poll period ~20 us + call)\n",
        lat_us.size(), pct(0.5), pct(0.99), lat_us.back());
  }
  for (int i = 0; i < 3; ++i) {
    sh_source_status s{};
    s.struct_size = sizeof s;
    sh_tracker_get_source_status(tr, ids[i], &s);
    std::printf("source %d: %llu packets, %.1f Hz, errors %llu\n", i,
                static_cast<unsigned long long>(s.packets), s.sample_rate_hz,
                static_cast<unsigned long long>(s.errors));
  }
  sh_tracker_destroy(tr);
  emu.stop();
  rmdir(dir);
  return 0;
}
