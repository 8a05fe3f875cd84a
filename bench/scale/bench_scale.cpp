// Scale benchmark (issue 16, items 2-4), printed and never asserted:
//   latency  sample time -> pose readable, per stage, 3 IMUs at 200 Hz and 32 at 1 kHz,
//            unloaded and with a CPU hog on every core (sh_tracker_get_channel_statistics);
//   scale    32 IMUs at 1 kHz (both hands, 16 each) on one source thread and on two: CPU per
//            second of data, the read cost while it runs, sequence gaps and the source's lag
//            behind the wall clock per 10 s window;
//   growth   cost per sample and per read as the channels go 1, 3, 8, 16, 32 and the rate 100,
//            500, 1000 Hz.
// The simulated glove runs in real time in this process; its physics (the truth and the
// readings of every IMU) is part of the source thread's CPU, so it is measured on its own and
// shown beside it.
//   steadyhand_bench_scale [--quick] [--markdown FILE]
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "common/cpu_hog.hpp"
#include "drivers/sim/glove_model.hpp"
#include "steadyhand/steadyhand.h"

namespace {

using Clock = std::chrono::steady_clock;

int64_t cpu_ns(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

double pct(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(p * static_cast<double>(v.size() - 1))];
}

/// A glove configuration: the sources' URIs, channels and rate.
struct Setup {
  std::string label;
  std::vector<std::string> uris;
  int channels = 0;
  double rate_hz = 0;
};

Setup imus(int channels, double rate_hz, bool two_threads = false) {
  Setup s;
  s.channels = channels;
  s.rate_hz = rate_hz;
  const std::string rate = "&marker=0&rate_hz=" + std::to_string(static_cast<int>(rate_hz));
  if (channels <= 16) {
    s.uris = {"sim:?imus=" + std::to_string(channels) + rate};
  } else if (two_threads) {
    s.uris = {"sim:?imus=16&hand=left" + rate, "sim:?imus=16&hand=right&seed=2" + rate};
  } else {
    s.uris = {"sim:?imus=16&hands=both" + rate};
  }
  s.label = std::to_string(channels) + " x " + std::to_string(static_cast<int>(rate_hz)) + " Hz" +
            (channels > 16 ? (two_threads ? ", 2 source threads" : ", 1 source thread") : "");
  return s;
}

/// A running tracker on a setup.
struct Run {
  sh_tracker* t = nullptr;
  std::vector<sh_channel_id> channels;
  explicit Run(const Setup& s) {
    sh_tracker_desc d;
    sh_tracker_desc_init(&d);
    if (sh_tracker_create(&d, &t) != SH_OK) std::abort();
    for (const auto& u : s.uris) {
      if (sh_tracker_add_source(t, u.c_str(), nullptr) != SH_OK) {
        std::fprintf(stderr, "%s: %s\n", u.c_str(), sh_get_last_error_message());
        std::abort();
      }
    }
    std::vector<sh_channel_info> list(SH_MAX_CHANNELS);
    for (auto& c : list) c.struct_size = sizeof c;
    uint32_t n = 0;
    sh_tracker_enumerate_channels(t, SH_MAX_CHANNELS, &n, list.data());
    for (uint32_t i = 0; i < n; ++i) channels.push_back(list[i].id);
    sh_tracker_start(t);
  }
  ~Run() { sh_tracker_destroy(t); }
  sh_channel_statistics stats(sh_channel_id id) const {
    sh_channel_statistics s{};
    s.struct_size = sizeof s;
    sh_tracker_get_channel_statistics(t, id, &s);
    return s;
  }
};

/// Reads while the sources run: every millisecond, all 26 segments of both hands one by one
/// and both hands whole; the mean cost per call of each batch.
struct ReadCost {
  std::vector<double> segment_ns, hand_ns;
  void once(sh_tracker* t) {
    sh_pose p;
    int64_t a = now_ns();
    for (int h = 0; h < SH_HAND_COUNT; ++h) {
      for (int s = 0; s < SH_SEGMENT_COUNT; ++s) {
        sh_tracker_get_segment_pose(t, static_cast<sh_hand>(h), static_cast<sh_segment>(s), &p);
      }
    }
    int64_t b = now_ns();
    sh_hand_pose hp;
    sh_tracker_get_hand_pose(t, SH_HAND_LEFT, &hp);
    sh_tracker_get_hand_pose(t, SH_HAND_RIGHT, &hp);
    int64_t c = now_ns();
    segment_ns.push_back(static_cast<double>(b - a) / (2.0 * SH_SEGMENT_COUNT));
    hand_ns.push_back(static_cast<double>(c - b) / 2.0);
  }
};

/// What the tracker's threads used over a span (the process's CPU minus this thread's).
struct CpuSpan {
  int64_t p0 = cpu_ns(CLOCK_PROCESS_CPUTIME_ID), m0 = cpu_ns(CLOCK_THREAD_CPUTIME_ID);
  int64_t w0 = now_ns();
  double fraction_of_one_core() const {
    int64_t p = cpu_ns(CLOCK_PROCESS_CPUTIME_ID) - p0, m = cpu_ns(CLOCK_THREAD_CPUTIME_ID) - m0;
    return static_cast<double>(p - m) / static_cast<double>(now_ns() - w0);
  }
};

void run_reads_for(Run& r, double seconds, ReadCost* reads) {
  auto next = Clock::now();
  const auto end = next + std::chrono::duration<double>(seconds);
  while (Clock::now() < end) {
    if (reads) reads->once(r.t);
    next += std::chrono::milliseconds(1);
    std::this_thread::sleep_until(next);
  }
}

/// The simulator's physics per sample: truth and readings of `n` IMUs, one hand.
double physics_us_per_sample(int n) {
  steadyhand::sim::GloveConfig cfg;
  cfg.motion = steadyhand::sim::Motion::Demo;
  cfg.imu_count = std::min(n, 16);
  steadyhand::sim::GloveModel m(cfg);
  const int steps = 3000;
  int64_t a = cpu_ns(CLOCK_THREAD_CPUTIME_ID);
  double sink = 0;
  for (int k = 0; k < steps; ++k) {
    auto truth = m.truth_at(3.0 + k * 1e-3);
    auto r = m.measure_all(truth);
    sink += r[0].gyro_rad_s.x();
  }
  int64_t b = cpu_ns(CLOCK_THREAD_CPUTIME_ID);
  if (sink == 12345.678) std::printf(" ");
  return static_cast<double>(b - a) * 1e-3 / steps / cfg.imu_count;
}

std::ostringstream md;  // the markdown for bench/RESULTS.md

void md_row(const std::vector<std::string>& cells) {
  md << "|";
  for (const auto& c : cells) md << " " << c << " |";
  md << "\n";
}

std::string num(double v, int decimals) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

// --- latency ---------------------------------------------------------------------------------

void latency(const Setup& s, bool hog, double seconds) {
  steadyhand::bench::CpuHog h(hog);
  Run r(s);
  run_reads_for(r, 1.0, nullptr);  // warm-up: filters initialised
  sh_tracker_reset_channel_statistics(r.t, SH_INVALID_ID);
  run_reads_for(r, seconds, nullptr);
  // Per stage: the median of the channels' p50, the worst p99 and max.
  const char* names[] = {"transport wait", "decode", "filter", "solve", "publish", "total"};
  std::vector<std::vector<double>> p50(6);
  std::vector<double> p99(6, 0), mx(6, 0);
  uint64_t gaps = 0, samples = 0;
  for (sh_channel_id id : r.channels) {
    sh_channel_statistics st = r.stats(id);
    const sh_latency_stats* l[] = {&st.transport_wait, &st.decode,  &st.filter,
                                   &st.solve,          &st.publish, &st.total};
    for (int k = 0; k < 6; ++k) {
      p50[k].push_back(static_cast<double>(l[k]->p50_ns) * 1e-3);
      p99[k] = std::max(p99[k], static_cast<double>(l[k]->p99_ns) * 1e-3);
      mx[k] = std::max(mx[k], static_cast<double>(l[k]->max_ns) * 1e-3);
    }
    gaps += st.sequence_gaps;
    samples += st.total.count;
  }
  std::printf("latency %s%s, %.0f s, %llu samples, gaps %llu (us: p50 / p99 / max):\n",
              s.label.c_str(), hog ? ", CPU hog" : "", seconds,
              static_cast<unsigned long long>(samples), static_cast<unsigned long long>(gaps));
  std::vector<std::string> row = {s.label + (hog ? ", CPU hog on every core" : ", unloaded")};
  for (int k = 0; k < 6; ++k) {
    std::printf("  %-15s %8.1f %8.1f %9.1f\n", names[k], pct(p50[k], 0.5), p99[k], mx[k]);
    row.push_back(num(pct(p50[k], 0.5), 0) + " / " + num(p99[k], 0) + " / " + num(mx[k], 0));
  }
  row.push_back(p99[5] <= 1000 ? "met" : "not met");
  md_row(row);
}

// --- scale -----------------------------------------------------------------------------------

void scale(const Setup& s, double seconds, double window_s) {
  Run r(s);
  run_reads_for(r, 1.0, nullptr);
  sh_tracker_reset_channel_statistics(r.t, SH_INVALID_ID);
  ReadCost reads;
  CpuSpan cpu;
  std::vector<double> window_p99_ms;
  uint64_t gaps = 0;
  for (double done = 0; done + 1e-9 < seconds; done += window_s) {
    run_reads_for(r, window_s, &reads);
    double worst = 0;
    for (sh_channel_id id : r.channels) {
      sh_channel_statistics st = r.stats(id);
      worst = std::max(worst, static_cast<double>(st.total.p99_ns) * 1e-6);
      gaps += st.sequence_gaps;
    }
    window_p99_ms.push_back(worst);
    sh_tracker_reset_channel_statistics(r.t, SH_INVALID_ID);
  }
  const double core = cpu.fraction_of_one_core();
  uint64_t min_samples = UINT64_MAX;
  for (sh_channel_id id : r.channels) min_samples = std::min(min_samples, r.stats(id).samples);
  const double physics = physics_us_per_sample(16) * s.channels * s.rate_hz * 1e-6;
  std::string windows;
  for (double w : window_p99_ms) windows += (windows.empty() ? "" : ", ") + num(w, 2);
  const double lag = *std::max_element(window_p99_ms.begin(), window_p99_ms.end());
  std::printf(
      "scale %s, %.0f s: %.2f %% of one core (of which the simulator's physics %.2f %%); "
      "reads while running: segment %.0f ns (p99 %.0f), hand %.0f ns (p99 %.0f); sequence gaps "
      "%llu; fewest samples on a channel %llu; lag p99 per %.0f s window (ms): %s\n",
      s.label.c_str(), seconds, 100 * core, 100 * physics, pct(reads.segment_ns, 0.5),
      pct(reads.segment_ns, 0.99), pct(reads.hand_ns, 0.5), pct(reads.hand_ns, 0.99),
      static_cast<unsigned long long>(gaps), static_cast<unsigned long long>(min_samples), window_s,
      windows.c_str());
  md_row({s.label, num(seconds, 0) + " s", num(100 * core, 1) + " %",
          num(100 * (core - physics), 1) + " %", num(pct(reads.segment_ns, 0.5), 0),
          num(pct(reads.hand_ns, 0.5), 0), std::to_string(gaps), windows,
          core - physics < 0.10 && lag <= 5.0 && gaps == 0 ? "met" : "not met"});
}

// --- growth ----------------------------------------------------------------------------------

struct GrowthPoint {
  int channels;
  double rate_hz, us_per_sample, tracker_us_per_sample, read_ns, lag_p99_ms;
  uint64_t gaps;
  double cpu_us_per_s = 0;  ///< the tracker's threads, physics excluded
};

GrowthPoint growth_point(int channels, double rate_hz, double seconds) {
  Setup s = imus(channels, rate_hz);
  Run r(s);
  run_reads_for(r, 0.5, nullptr);
  sh_tracker_reset_channel_statistics(r.t, SH_INVALID_ID);
  std::vector<uint64_t> n0;
  for (sh_channel_id id : r.channels) n0.push_back(r.stats(id).samples);
  ReadCost reads;
  CpuSpan cpu;
  run_reads_for(r, seconds, &reads);
  const double core = cpu.fraction_of_one_core();
  GrowthPoint g{channels, rate_hz, 0, 0, pct(reads.hand_ns, 0.5), 0, 0};
  uint64_t samples = 0;
  for (size_t i = 0; i < r.channels.size(); ++i) {
    sh_channel_statistics st = r.stats(r.channels[i]);
    samples += st.samples - n0[i];
    g.gaps += st.sequence_gaps;
    g.lag_p99_ms = std::max(g.lag_p99_ms, static_cast<double>(st.total.p99_ns) * 1e-6);
  }
  g.us_per_sample = core * seconds * 1e6 / static_cast<double>(std::max<uint64_t>(samples, 1));
  g.tracker_us_per_sample = g.us_per_sample - physics_us_per_sample(std::min(channels, 16));
  g.cpu_us_per_s = g.tracker_us_per_sample * static_cast<double>(samples) / seconds;
  std::printf(
      "growth %2d channels x %4.0f Hz: %.2f us per sample (tracker %.2f), hand read %.0f ns, "
      "lag p99 %.2f ms, gaps %llu\n",
      channels, rate_hz, g.us_per_sample, g.tracker_us_per_sample, g.read_ns, g.lag_p99_ms,
      static_cast<unsigned long long>(g.gaps));
  return g;
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::string out;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) quick = true;
    if (!std::strcmp(argv[i], "--markdown") && i + 1 < argc) out = argv[++i];
  }
  const double lat_s = quick ? 2 : 10, scale_s = quick ? 4 : 60, scale2_s = quick ? 4 : 20;
  const double window_s = quick ? 2 : 10, growth_s = quick ? 1 : 3;
  std::printf("%u hardware threads\n", std::thread::hardware_concurrency());

  md << "## Latency, sample time to pose readable, per stage (µs: p50 / p99 / max)\n\n"
     << "`bench/scale/bench_scale.cpp`: the simulated glove in real time, its samples due on the "
        "host clock; the stages from `sh_tracker_get_channel_statistics` (p50: the median of "
        "the channels', p99 and max: the worst channel's), "
     << num(lat_s, 0)
     << " s each after a 1 s warm-up. The transport wait here is the driver thread's wake-up "
        "after the sample fell due; through the Yost emulator's pseudo-terminals it is the serial "
        "path (`bench_yost` below). Goal: total p99 ≤ 1 ms at 3 × 200 Hz.\n\n";
  md_row(
      {"setup", "transport wait", "decode", "filter", "solve", "publish", "total", "p99 ≤ 1 ms"});
  md_row({"---", "---", "---", "---", "---", "---", "---", "---"});
  for (bool hog : {false, true}) {
    latency(imus(3, 200), hog, lat_s);
    latency(imus(32, 1000), hog, lat_s);
  }

  md << "\n## 32 IMUs at 1 kHz\n\n"
     << "Both hands, 16 IMUs each, in real time. CPU: the tracker's threads (the process's CPU "
        "time minus the reading thread's) per second of wall time; `tracker` subtracts the "
        "simulator's physics, measured alone. Reads: every millisecond, 52 segment reads and 2 "
        "hand reads, median cost per call — a frame's reads, after the writers on the other core "
        "rewrote those cache lines, so above the hot-loop figures of the pose-read table. Lag: the "
        "worst channel's p99 of sample time to pose "
        "readable, per window. Goals: tracker < 10 % of one core, lag p99 ≤ 5 ms without "
        "growth, no sequence gaps.\n\n";
  md_row({"setup", "run", "CPU", "tracker", "segment read ns", "hand read ns", "sequence gaps",
          "lag p99 per window (ms)", "goals"});
  md_row({"---", "---", "---", "---", "---", "---", "---", "---", "---"});
  scale(imus(32, 1000), scale_s, window_s);
  scale(imus(32, 1000, true), scale2_s, window_s);

  const int channel_counts[] = {1, 3, 8, 16, 32};
  const double rates[] = {100, 500, 1000};
  std::vector<GrowthPoint> g;
  for (int c : channel_counts) {
    for (double r : rates) g.push_back(growth_point(c, r, growth_s));
  }
  md << "\n## Growth: cost per sample and per read\n\n"
     << "One source thread per hand's worth of IMUs (32: both hands in one), " << num(growth_s, 0)
     << " s each. µs of the tracker's threads per sample (with the simulator's physics, and "
        "without it), the median whole-hand read while they run, and the worst lag p99.\n\n";
  md_row({"channels", "rate", "µs per sample", "tracker µs per sample", "hand read ns",
          "lag p99 ms", "gaps"});
  md_row({"---", "---", "---", "---", "---", "---", "---"});
  std::string knee;
  for (const auto& p : g) {
    md_row({std::to_string(p.channels), num(p.rate_hz, 0) + " Hz", num(p.us_per_sample, 2),
            num(p.tracker_us_per_sample, 2), num(p.read_ns, 0), num(p.lag_p99_ms, 2),
            std::to_string(p.gaps)});
    if (knee.empty() && (p.lag_p99_ms > 5.0 || p.gaps > 0)) {
      knee = std::to_string(p.channels) + " channels at " + num(p.rate_hz, 0) + " Hz";
    }
  }
  // Where adding channels stops being cheaper per sample: per rate, the fewest channels whose
  // cost per sample is within 25 % of the 32-channel figure.
  auto at = [&](int c, double r) -> const GrowthPoint& {
    for (const auto& p : g) {
      if (p.channels == c && p.rate_hz == r) return p;
    }
    return g.front();
  };
  std::string knees;
  for (double r : rates) {
    const double c32 = at(32, r).tracker_us_per_sample;
    int knee_c = 32;
    for (int c : channel_counts) {
      if (at(c, r).tracker_us_per_sample <= 1.25 * c32) {
        knee_c = c;
        break;
      }
    }
    knees += (knees.empty() ? "" : "; ") + num(r, 0) + " Hz: " +
             (knee_c < 32 ? std::to_string(knee_c) + " channels"
                          : std::string("none up to 32 channels (still falling)"));
  }
  const double doubling = at(32, 1000).cpu_us_per_s / std::max(at(16, 1000).cpu_us_per_s, 1.0);
  std::printf("knees: %s; 16 -> 32 channels at 1 kHz: x%.2f CPU\n", knees.c_str(), doubling);
  md << "\nPer second, the tracker's cost (physics excluded) grows with the rate and with the "
        "channels, but less than in proportion to the channels: a source thread's wake-up costs "
        "more than a sample's processing, so channels that share a wake-up are cheaper (at 1 kHz, "
     << num(at(1, 1000).tracker_us_per_sample, 2) << " µs per sample with 1 channel, "
     << num(at(32, 1000).tracker_us_per_sample, 2)
     << " with 32; doubling 16 → 32 channels multiplies the CPU by " << num(doubling, 2)
     << "). The knee, from where one more channel costs about what the last did (cost per "
        "sample within 25 % of the 32-channel figure): "
     << knees << ". "
     << (knee.empty() ? std::string("No configuration lost a sample or lagged beyond 5 ms.")
                      : "The first to lag beyond 5 ms or lose samples: " + knee + ".")
     << "\n";
  std::printf("\n%s", md.str().c_str());
  if (!out.empty()) std::ofstream(out) << md.str();
  return 0;
}
