// Yost 3-Space driver benchmark (printed, not asserted):
//  1. decode cost per streamed packet (FrameDecoder + component parse, in memory);
//  2. end-to-end latency, emulator writes a packet -> its sample is readable through the
//     C API (p50/p99/max), and its split into stages from the channel statistics: three
//     sensors at 200 Hz on pseudo-terminals, unloaded and with a CPU hog on every core;
//  3. CPU use of the tracker's threads (driver threads) while streaming, per thread;
//  4. with --scale: 8, 16, 24, 32 sensors at 1 kHz, until one is not sustained.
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

#include "common/cpu_hog.hpp"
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

// The paper's three segments, then the rest of a hand, then the other hand.
const char* const kSeg[] = {"palm",          "index_proximal",   "index_intermediate",
                            "index_distal",  "middle_proximal",  "middle_intermediate",
                            "middle_distal", "ring_proximal",    "ring_intermediate",
                            "ring_distal",   "little_proximal",  "little_intermediate",
                            "little_distal", "thumb_metacarpal", "thumb_proximal",
                            "thumb_distal"};

std::ostringstream md;

/// One configuration: `sensors` pty sensors at `rate_hz`, optionally with a CPU hog.
/// Returns true if every source kept its rate without errors and the latency p99 <= 5 ms.
bool run_config(int sensors, int rate_hz, bool hog, double seconds, bool cpu_phase) {
  char tmpl[] = "/tmp/steadyhand_yost_bench_XXXXXX";
  const char* dir = mkdtemp(tmpl);
  if (!dir) return false;
  yost_emu::Config cfg;
  cfg.sensors = sensors;
  cfg.glove.motion = sim::Motion::SlowRotation;
  cfg.link_dir = dir;
  yost_emu::Emulator emu(cfg);
  emu.start();
  emu.record_writes(true);
  steadyhand::bench::CpuHog h(hog);
  sh_tracker_desc desc;
  sh_tracker_desc_init(&desc);
  sh_tracker* tr = nullptr;
  if (sh_tracker_create(&desc, &tr) != SH_OK) return false;
  std::vector<sh_source_id> ids(static_cast<size_t>(sensors));
  for (int i = 0; i < sensors; ++i) {
    std::string uri = std::string("yost:") + dir + "/imu" + std::to_string(i) +
                      "?segment=" + kSeg[i % 16] + "&hand=" + (i < 16 ? "right" : "left") +
                      "&rate_hz=" + std::to_string(rate_hz);
    if (sh_tracker_add_source(tr, uri.c_str(), &ids[static_cast<size_t>(i)]) != SH_OK) {
      std::fprintf(stderr, "%s\n", sh_get_last_error_message());
      return false;
    }
  }
  std::vector<sh_channel_info> info(SH_MAX_CHANNELS);
  for (auto& c : info) c.struct_size = sizeof c;
  uint32_t nch = 0;
  sh_tracker_enumerate_channels(tr, SH_MAX_CHANNELS, &nch, info.data());
  sh_tracker_start(tr);
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const std::string label =
      std::to_string(sensors) + " x " + std::to_string(rate_hz) + " Hz" + (hog ? ", CPU hog" : "");

  if (cpu_phase) {  // CPU of the tracker's threads, nobody polling.
    const int self_tid = static_cast<int>(getpid());
    auto c0 = thread_cpu_s();
    int64_t w0 = now_ns();
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds / 2));
    auto c1 = thread_cpu_s();
    double wall = static_cast<double>(now_ns() - w0) * 1e-9;
    double drivers = 0;
    std::printf("threads over %.1f s (%s):\n", wall, label.c_str());
    for (auto& [tid, t] : c1) {
      double d = t - (c0.count(tid) ? c0[tid] : 0.0);
      std::string name = thread_name(tid);
      bool others = tid == self_tid || name == "sh-yost-emu";
      if (!others && name.rfind("sh-", 0) == 0) drivers += d;
      std::printf("  tid %d %-16s %.2f %% of one core%s\n", tid, name.c_str(), 100.0 * d / wall,
                  tid == self_tid         ? " (bench main)"
                  : name == "sh-yost-emu" ? " (emulator)"
                                          : "");
    }
    std::printf(
        "tracker/driver threads together: %.2f %% of one core (clock tick resolution %ld Hz)\n",
        100.0 * drivers / wall, sysconf(_SC_CLK_TCK));
  }

  // Latency. Poll every channel's state; when a new sample shows up, compare with the time
  // the emulator wrote that packet. The per-stage split comes from the channel statistics.
  sh_tracker_reset_channel_statistics(tr, SH_INVALID_ID);
  std::vector<uint64_t> p0;
  for (int i = 0; i < sensors; ++i) {
    sh_source_status st{};
    st.struct_size = sizeof st;
    sh_tracker_get_source_status(tr, ids[static_cast<size_t>(i)], &st);
    p0.push_back(st.packets);
  }
  const int64_t poll_us = sensors <= 3 ? 20 : 100;
  std::vector<double> lat_us;
  std::vector<uint64_t> last(nch, 0);
  const int64_t w0 = now_ns();
  const int64_t end = w0 + static_cast<int64_t>(seconds / 2 * 1e9);
  while (now_ns() < end) {
    for (uint32_t c = 0; c < nch; ++c) {
      sh_channel_state st{};
      st.struct_size = sizeof st;
      if (sh_tracker_get_channel_state(tr, info[c].id, &st) != SH_OK) continue;
      if (st.samples != last[c]) {
        int64_t seen = now_ns();
        int sensor = -1;
        for (int i = 0; i < sensors; ++i) {
          if (info[c].source == ids[static_cast<size_t>(i)]) sensor = i;
        }
        int64_t w = sensor >= 0 ? emu.write_time_ns(sensor, st.samples) : 0;
        // The newest sample's way (earlier ones of a burst were readable sooner).
        if (last[c] != 0 && w > 0) {
          lat_us.push_back(static_cast<double>(seen - w) * 1e-3);
        }
        last[c] = st.samples;
      }
    }
    std::this_thread::sleep_for(std::chrono::microseconds(poll_us));
  }
  const double wall = static_cast<double>(now_ns() - w0) * 1e-9;
  std::sort(lat_us.begin(), lat_us.end());
  auto pct = [&](double p) {
    return lat_us.empty() ? 0.0
                          : lat_us[static_cast<size_t>(p * static_cast<double>(lat_us.size() - 1))];
  };
  std::printf(
      "latency %s, emulator write -> sample readable (C API channel state), %zu samples: "
      "p50 %.0f us, p99 %.0f us, max %.0f us (poll period ~%lld us + call)\n",
      label.c_str(), lat_us.size(), pct(0.5), pct(0.99), lat_us.empty() ? 0.0 : lat_us.back(),
      static_cast<long long>(poll_us));
  // Stages: the median channel's p50, the worst channel's p99.
  const char* names[] = {"transport wait", "decode", "filter", "solve", "publish", "total"};
  std::vector<std::vector<double>> p50(6);
  std::vector<double> p99(6, 0);
  for (uint32_t c = 0; c < nch; ++c) {
    sh_channel_statistics st{};
    st.struct_size = sizeof st;
    sh_tracker_get_channel_statistics(tr, info[c].id, &st);
    const sh_latency_stats* l[] = {&st.transport_wait, &st.decode,  &st.filter,
                                   &st.solve,          &st.publish, &st.total};
    for (int k = 0; k < 6; ++k) {
      p50[k].push_back(static_cast<double>(l[k]->p50_ns) * 1e-3);
      p99[k] = std::max(p99[k], static_cast<double>(l[k]->p99_ns) * 1e-3);
    }
  }
  std::string stages;
  for (int k = 0; k < 6; ++k) {
    std::sort(p50[k].begin(), p50[k].end());
    double m = p50[k].empty() ? 0 : p50[k][p50[k].size() / 2];
    std::printf("  stage %-15s p50 %7.1f us, p99 %7.1f us\n", names[k], m, p99[k]);
    if (k < 5) stages += (stages.empty() ? "" : " / ") + std::to_string(static_cast<int>(m));
  }
  bool sustained = pct(0.99) <= 5000;
  uint64_t errors = 0;
  double worst_rate = 1e9;
  for (int i = 0; i < sensors; ++i) {
    sh_source_status s{};
    s.struct_size = sizeof s;
    sh_tracker_get_source_status(tr, ids[static_cast<size_t>(i)], &s);
    double rate = static_cast<double>(s.packets - p0[static_cast<size_t>(i)]) / wall;
    worst_rate = std::min(worst_rate, rate);
    errors += s.errors;
    if (sensors <= 3) {
      std::printf("source %d: %llu packets, %.1f Hz, errors %llu\n", i,
                  static_cast<unsigned long long>(s.packets), s.sample_rate_hz,
                  static_cast<unsigned long long>(s.errors));
    }
  }
  sustained = sustained && errors == 0 && worst_rate >= 0.98 * rate_hz;
  std::printf("%s: slowest source %.1f Hz, errors %llu: %s\n", label.c_str(), worst_rate,
              static_cast<unsigned long long>(errors), sustained ? "sustained" : "NOT sustained");
  char row[512];
  std::snprintf(row, sizeof row, "| %s | %.0f / %.0f / %.0f | %s | %.0f Hz | %llu | %s |\n",
                label.c_str(), pct(0.5), pct(0.99), lat_us.empty() ? 0.0 : lat_us.back(),
                stages.c_str(), worst_rate, static_cast<unsigned long long>(errors),
                sustained ? "yes" : "no");
  md << row;
  sh_tracker_destroy(tr);
  emu.stop();
  for (int i = 0; i < sensors; ++i) unlink((std::string(dir) + "/imu" + std::to_string(i)).c_str());
  rmdir(dir);
  return sustained;
}

}  // namespace

// bench_yost [SECONDS] [--scale] [--markdown FILE]: decode cost, then 3 sensors at 200 Hz
// unloaded and with a CPU hog; --scale: then 8, 16, 24, 32 sensors at 1 kHz until one is not
// sustained.
int main(int argc, char** argv) {
  double seconds = argc > 1 && argv[1][0] != '-' ? std::atof(argv[1]) : 10.0;
  bool scale = false;
  std::string out;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--scale")) scale = true;
    if (!std::strcmp(argv[i], "--markdown") && i + 1 < argc) out = argv[++i];
  }
  bench_decode();
  md << "## Through the Yost emulator's pseudo-terminals\n\n"
     << "`bench/yost/bench_yost.cpp`: one emulated 3-Space sensor per pseudo-terminal, one "
        "source thread each, in this process. Latency: from the emulator's `write()` of a packet "
        "to its sample readable through `sh_tracker_get_channel_state` (polled every 20 µs, 100 "
        "µs beyond 3 sensors), µs p50 / p99 / max. Stages (median channel's p50, µs): transport "
        "wait (the sensor's mapped time stamp to `read()` returning) / decode / filter / solve / "
        "publish. Sustained: every source at ≥ 98 % of its rate, no errors, p99 ≤ 5 ms. Sensors "
        "beyond the third carry the paper's three IMUs' motion again.\n\n"
     << "| setup | latency | stages | slowest source | errors | sustained |\n"
     << "| --- | --- | --- | --- | --- | --- |\n";
  run_config(3, 200, false, seconds, true);
  run_config(3, 200, true, seconds, false);
  if (scale) {
    int most = 0;
    for (int n : {8, 16, 24, 32}) {
      if (!run_config(n, 1000, false, seconds, n == 32)) break;
      most = n;
    }
    md << "\nAt 1 kHz this machine (" << std::thread::hardware_concurrency()
       << " hardware threads) sustained " << most << " pty sensors"
       << (most == 32 ? " (the most tried)" : "") << ".\n";
  }
  std::printf("\n%s", md.str().c_str());
  if (!out.empty()) std::ofstream(out) << md.str();
  return 0;
}
