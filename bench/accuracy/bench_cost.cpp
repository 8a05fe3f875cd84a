// Cost per call with Google Benchmark: sh_filter_update per sample (PAPER, IMPROVED) on a BROAD
// trial (or the simulator when the data are absent), the same through sh_filter_update_batch
// (per sample), and the tracker's pose reads beside their anchors (a memcpy and a bare seqlock
// read of a hand pose):
// sh_tracker_get_segment_pose and the whole-hand read, uncontended and while 3 writer threads
// (simulated gloves, 1 kHz each) publish. Prints figures; asserts nothing.
//   steadyhand_bench_cost [--data DIR] [Google Benchmark flags]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "accuracy_eval.hpp"
#include "base/seqlock.hpp"
#include "broad_trial.hpp"
#include "drivers/sim/glove_model.hpp"

#ifndef STEADYHAND_BROAD_DIR_DEFAULT
#  define STEADYHAND_BROAD_DIR_DEFAULT ""
#endif

namespace {

using namespace steadyhand;

struct Sample {
  float g[3], a[3], m[3];
};
std::vector<Sample> g_data;
double g_dt = 0.0035;

void load_data(const std::string& dir) {
  if (bench::broad_dir_present(dir)) {
    bench::BroadTrial t = bench::load_broad_trial(dir, "01_undisturbed_slow_rotation_A");
    g_dt = 1.0 / t.rate_hz;
    for (size_t k = 0; k < t.size(); ++k) {
      Sample s;
      for (size_t i = 0; i < 3; ++i) {
        s.g[i] = static_cast<float>(t.gyr[k][i]);
        s.a[i] = static_cast<float>(t.acc[k][i]);
        s.m[i] = static_cast<float>(t.mag[k][i]);
      }
      g_data.push_back(s);
    }
    return;
  }
  std::fprintf(stderr, "BROAD data not found at '%s': timing on simulated data\n", dir.c_str());
  sim::GloveConfig cfg;
  cfg.motion = sim::Motion::FastRotation;
  sim::GloveModel model(cfg);
  for (int k = 0; k < 60000; ++k) {
    auto r = model.measure(0, k * g_dt);
    Sample s;
    for (int i = 0; i < 3; ++i) {
      s.g[i] = static_cast<float>(r.gyro_rad_s[i]);
      s.a[i] = static_cast<float>(r.accel_m_s2[i]);
      s.m[i] = static_cast<float>(r.mag_uT[i]);
    }
    g_data.push_back(s);
  }
}

void BM_filter_update(benchmark::State& state, sh_filter_mode mode) {
  sh_filter_params p = bench::bench_params(mode);
  sh_filter* f = nullptr;
  sh_filter_create(&p, &f);
  size_t k = 0;
  for (auto _ : state) {
    const Sample& s = g_data[k];
    benchmark::DoNotOptimize(sh_filter_update(f, s.g, s.a, s.m, g_dt));
    if (++k == g_data.size()) k = 0;
  }
  sh_quat q;
  sh_filter_get_orientation(f, &q);
  benchmark::DoNotOptimize(q);
  sh_filter_destroy(f);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_CAPTURE(BM_filter_update, steadyhand_paper, SH_FILTER_MODE_PAPER);
BENCHMARK_CAPTURE(BM_filter_update, steadyhand_improved, SH_FILTER_MODE_IMPROVED);

// The same samples through sh_filter_update_batch, 1024 at a time (orientations out): the
// cost per sample, beside the single update's above.
void BM_filter_update_batch(benchmark::State& state, sh_filter_mode mode) {
  constexpr size_t kBatch = 1024;
  sh_filter_params p = bench::bench_params(mode);
  sh_filter* f = nullptr;
  sh_filter_create(&p, &f);
  std::vector<float> g, a, m;
  for (const Sample& s : g_data) {
    g.insert(g.end(), s.g, s.g + 3);
    a.insert(a.end(), s.a, s.a + 3);
    m.insert(m.end(), s.m, s.m + 3);
  }
  std::vector<sh_quat> q(kBatch);
  size_t k = 0;
  int64_t items = 0;
  for (auto _ : state) {
    const size_t n = std::min(kBatch, g_data.size() - k);
    benchmark::DoNotOptimize(sh_filter_update_batch(f, static_cast<uint32_t>(n), &g[3 * k],
                                                    &a[3 * k], &m[3 * k], nullptr, g_dt, q.data(),
                                                    nullptr));
    benchmark::DoNotOptimize(q.data());
    k = k + n == g_data.size() ? 0 : k + n;
    items += static_cast<int64_t>(n);
  }
  sh_filter_destroy(f);
  state.SetItemsProcessed(items);
}
BENCHMARK_CAPTURE(BM_filter_update_batch, steadyhand_paper, SH_FILTER_MODE_PAPER);
BENCHMARK_CAPTURE(BM_filter_update_batch, steadyhand_improved, SH_FILTER_MODE_IMPROVED);

sh_tracker* make_tracker(int writers, uint32_t flags = 0) {
  sh_tracker_desc d;
  sh_tracker_desc_init(&d);
  d.flags = flags;
  sh_tracker* t = nullptr;
  if (sh_tracker_create(&d, &t) != SH_OK) return nullptr;
  const char* uris[] = {"sim:?hand=right&rate_hz=1000&motion=demo",
                        "sim:?hand=left&rate_hz=1000&motion=demo",
                        "sim:?hand=right&rate_hz=1000&motion=flex&seed=2&marker=0"};
  for (int i = 0; i < writers; ++i) sh_tracker_add_source(t, uris[i], nullptr);
  if (writers == 0) sh_tracker_add_source(t, "sim:?rate_hz=1000&realtime=0&duration_s=2", nullptr);
  sh_tracker_start(t);
  std::this_thread::sleep_for(std::chrono::milliseconds(writers ? 300 : 500));
  return t;
}

void BM_segment_pose(benchmark::State& state) {
  sh_tracker* t = make_tracker(static_cast<int>(state.range(0)));
  sh_pose p;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        sh_tracker_get_segment_pose(t, SH_HAND_RIGHT, SH_SEGMENT_INDEX_TIP, &p));
  }
  sh_tracker_destroy(t);
}
BENCHMARK(BM_segment_pose)->ArgName("writers")->Arg(0)->Arg(3)->UseRealTime();

void BM_hand_pose(benchmark::State& state) {
  sh_tracker* t = make_tracker(static_cast<int>(state.range(0)));
  sh_hand_pose h;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sh_tracker_get_hand_pose(t, SH_HAND_RIGHT, &h));
  }
  sh_tracker_destroy(t);
}
BENCHMARK(BM_hand_pose)->ArgName("writers")->Arg(0)->Arg(3)->UseRealTime();

// A hand as one correction mode sees it, on a tracker running every mode
// (SH_TRACKER_COMPARE_MODES): the demo's panes read the hand this way, a mode each.
void BM_hand_pose_in_mode(benchmark::State& state) {
  sh_tracker* t = make_tracker(static_cast<int>(state.range(0)), SH_TRACKER_COMPARE_MODES);
  sh_hand_pose h;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        sh_tracker_get_hand_pose_in_mode(t, SH_HAND_RIGHT, SH_FILTER_MODE_PAPER, &h));
  }
  sh_tracker_destroy(t);
}
BENCHMARK(BM_hand_pose_in_mode)->ArgName("writers")->Arg(0)->Arg(3)->UseRealTime();

// A hand's ground truth (the simulator's): one call for its 26 segments, and the 26 segment
// calls it replaces (each of those solves the whole hand's truth too).
void BM_hand_truth(benchmark::State& state) {
  sh_tracker* t = make_tracker(0);
  sh_hand_pose h;
  for (auto _ : state) benchmark::DoNotOptimize(sh_tracker_get_hand_truth(t, SH_HAND_RIGHT, &h));
  sh_tracker_destroy(t);
}
BENCHMARK(BM_hand_truth)->UseRealTime();

void BM_segment_truth_whole_hand(benchmark::State& state) {
  sh_tracker* t = make_tracker(0);
  sh_pose p;
  for (auto _ : state) {
    for (int s = 0; s < SH_SEGMENT_COUNT; ++s) {
      benchmark::DoNotOptimize(
          sh_tracker_get_segment_truth(t, SH_HAND_RIGHT, static_cast<sh_segment>(s), &p));
    }
  }
  sh_tracker_destroy(t);
}
BENCHMARK(BM_segment_truth_whole_hand)->UseRealTime();

// The anchors of the reads, in the same run: a plain copy of a hand pose, and a bare seqlock
// read of one (the floor under a wait-free copy of a published value).
void BM_anchor_memcpy_hand_pose(benchmark::State& state) {
  static sh_hand_pose src{};
  sh_hand_pose dst;
  for (auto _ : state) {
    benchmark::DoNotOptimize(&src);
    std::memcpy(&dst, &src, sizeof(sh_hand_pose));
    benchmark::DoNotOptimize(&dst);
  }
}
BENCHMARK(BM_anchor_memcpy_hand_pose);

void BM_anchor_seqlock_hand_pose(benchmark::State& state) {
  static LatestValue<sh_hand_pose> value;
  sh_hand_pose dst;
  for (auto _ : state) {
    benchmark::DoNotOptimize(value.load(dst));
    benchmark::DoNotOptimize(&dst);
  }
}
BENCHMARK(BM_anchor_seqlock_hand_pose);

}  // namespace

int main(int argc, char** argv) {
  std::string dir = STEADYHAND_BROAD_DIR_DEFAULT;
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--data") == 0 && i + 1 < argc) {
      dir = argv[++i];
    } else {
      rest.push_back(argv[i]);
    }
  }
  try {
    load_data(dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
