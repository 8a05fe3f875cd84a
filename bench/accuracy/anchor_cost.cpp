// Native cost per sample of the anchors, with Google Benchmark: VQF's C++ core (vqf.cpp from
// its PyPI package) and x-io Fusion's C AHRS (from its sdist). tools/bench.sh compiles this
// against their sources inside the benchmark run; nothing of theirs is in the repository.
//   anchor_cost DATA.f64 RATE_HZ [Google Benchmark flags]   (DATA: N x 9 float64 gyr acc mag)
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <vector>

#include "vqf.hpp"
extern "C" {
#include "Fusion.h"
}

namespace {
std::vector<double> g_data;
double g_rate = 285.714;

void BM_vqf_9d(benchmark::State& state) {
  VQF vqf(1.0 / g_rate);
  size_t n = g_data.size() / 9, k = 0;
  double g[3], a[3], m[3], q[4];
  for (auto _ : state) {
    const double* s = &g_data[9 * k];
    for (int i = 0; i < 3; ++i) {
      g[i] = s[i];
      a[i] = s[3 + i];
      m[i] = s[6 + i];
    }
    vqf.update(g, a, m);
    if (++k == n) k = 0;
  }
  vqf.getQuat9D(q);
  benchmark::DoNotOptimize(q[0]);
}
BENCHMARK(BM_vqf_9d);

void BM_fusion_9d(benchmark::State& state) {
  FusionAhrs ahrs;
  FusionAhrsInitialise(&ahrs);
  FusionAhrsSettings st = fusionAhrsDefaultSettings;
  st.sampleRate = static_cast<float>(g_rate);
  st.convention = FusionConventionEnu;
  st.gain = 0.5f;
  st.gyroscopeRange = 2000.0f;
  st.accelerationRejection = 10.0f;
  st.magneticRejection = 10.0f;
  st.rejectionTimeout = 5.0f;
  FusionAhrsSetSettings(&ahrs, &st);
  size_t n = g_data.size() / 9, k = 0;
  const float kDeg = 57.29578f, kG = 1.0f / 9.81f;
  for (auto _ : state) {
    const double* s = &g_data[9 * k];
    FusionVector g = {{static_cast<float>(s[0]) * kDeg, static_cast<float>(s[1]) * kDeg,
                       static_cast<float>(s[2]) * kDeg}};
    FusionVector a = {{static_cast<float>(s[3]) * kG, static_cast<float>(s[4]) * kG,
                       static_cast<float>(s[5]) * kG}};
    FusionVector m = {
        {static_cast<float>(s[6]), static_cast<float>(s[7]), static_cast<float>(s[8])}};
    FusionAhrsUpdate(&ahrs, g, a, m);
    if (++k == n) k = 0;
  }
  FusionQuaternion q = FusionAhrsGetQuaternion(&ahrs);
  benchmark::DoNotOptimize(q.element.w);
}
BENCHMARK(BM_fusion_9d);
}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: anchor_cost DATA.f64 RATE_HZ [benchmark flags]\n");
    return 2;
  }
  std::ifstream in(argv[1], std::ios::binary);
  in.seekg(0, std::ios::end);
  auto bytes = static_cast<size_t>(in.tellg());
  in.seekg(0);
  g_data.resize(bytes / sizeof(double));
  in.read(reinterpret_cast<char*>(g_data.data()),
          static_cast<std::streamsize>(g_data.size() * sizeof(double)));
  g_rate = std::atof(argv[2]);
  if (!in || g_data.size() < 9 || g_rate <= 0) {
    std::fprintf(stderr, "anchor_cost: bad data file or rate\n");
    return 2;
  }
  argv[2] = argv[0];
  int n = argc - 2;
  benchmark::Initialize(&n, argv + 2);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
