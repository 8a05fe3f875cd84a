// The filter stress suite (docs/filter.md "Stress suite"): every scenario of
// common/stress_harness.hpp at 50, 100, 286 and 800 Hz and 1-3 seeds, through the public
// sh_filter_* API with the library's defaults, each of the glove's three IMUs; the bounds were
// written in stress_harness.hpp before any run. Simulated time only.
#include <array>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "common/faulty_filter.hpp"
#include "common/stress_harness.hpp"
#include "filter/filter_params_map.hpp"
#include "steadyhand/steadyhand.h"

using namespace steadyhand;
using namespace steadyhand::testing;

namespace {

/// Rates and seeds: several seeds where a run is cheap, fewer where it is long (CI's budget).
struct RateSeeds {
  double rate_hz;
  std::vector<uint64_t> seeds;
};
const RateSeeds kRuns[] = {{50.0, {1, 2, 3}}, {100.0, {1, 2, 3}}, {286.0, {1, 2}}, {800.0, {1}}};

/// The glove's three IMUs, each through its own public filter with the library's defaults.
std::array<StressOutcome, sim::kImuCount> run_public_filters(const StressScenario& s,
                                                             double rate_hz, uint64_t seed) {
  sh_filter_params p;
  sh_filter_params_init(&p);  // the library's defaults: what a user gets
  p.earth_frame = SH_CONVENTION_ENU;
  sh_filter* f[sim::kImuCount] = {};
  for (auto& fi : f) EXPECT_EQ(sh_filter_create(&p, &fi), SH_OK);
  sim::GloveModel model(stress_glove(s, seed));
  std::vector<StressScorer> scorers(sim::kImuCount, StressScorer(s, disturbance_end_s(s, model)));
  for_each_stress_sample(
      s, rate_hz, seed,
      [&](int i, double t, double dt, const sim::GloveReading& r, const Eigen::Quaterniond& truth) {
        Eigen::Vector3f g = r.gyro_rad_s.cast<float>(), a = r.accel_m_s2.cast<float>(),
                        m = r.mag_uT.cast<float>();
        sh_filter_update(f[i], g.data(), a.data(), m.data(), dt);
        if (dt > 3.0 / rate_hz) scorers[static_cast<size_t>(i)].gap(t);
        sh_quat q;
        if (sh_filter_get_orientation(f[i], &q) != SH_OK) return;
        Eigen::Quaterniond est(q.w, q.x, q.y, q.z);
        scorers[static_cast<size_t>(i)].add(t, orientation_error(est, truth));
      });
  std::array<StressOutcome, sim::kImuCount> out;
  for (int i = 0; i < sim::kImuCount; ++i) {
    sh_filter_destroy(f[i]);
    out[static_cast<size_t>(i)] = scorers[static_cast<size_t>(i)].outcome();
  }
  return out;
}

}  // namespace

class FilterStress : public ::testing::TestWithParam<StressScenario> {};

TEST_P(FilterStress, DefaultFilterHoldsTheBoundsAtEveryRateAndSeed) {
  const StressScenario& s = GetParam();
  StressBounds bounds;
  for (const RateSeeds& run : kRuns) {
    const double rate = run.rate_hz;
    for (uint64_t seed : run.seeds) {
      auto outcomes = run_public_filters(s, rate, seed);
      for (int imu = 0; imu < sim::kImuCount; ++imu) {
        const StressOutcome& o = outcomes[static_cast<size_t>(imu)];
        std::printf("%-20s %5.0f Hz seed %llu imu %d: %s\n", s.name, rate,
                    static_cast<unsigned long long>(seed), imu, o.describe().c_str());
        EXPECT_TRUE(o.within(bounds)) << s.name << " at " << rate << " Hz, seed " << seed
                                      << ", imu " << imu << ": " << o.describe();
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Suite, FilterStress, ::testing::ValuesIn(stress_scenarios()),
                         [](const ::testing::TestParamInfo<StressScenario>& i) {
                           return std::string(i.param.name);
                         });

// The same bounds catch broken filters: each deliberately broken variant (the test-only
// fault-injection build) fails at least one bound on the suite at 100 Hz.
TEST(FilterStress, EveryBrokenVariantFailsABound) {
  const FilterFault faults[] = {FilterFault::NoCorrections, FilterFault::InvertedCorrection,
                                FilterFault::AlphaZero, FilterFault::AlphaOne};
  const char* names[] = {"corrections off", "correction inverted", "alpha 0", "alpha 1"};
  StressBounds bounds;
  for (int k = 0; k < 4; ++k) {
    bool failed = false;
    for (const StressScenario& s : stress_scenarios()) {
      sh_filter_params p;
      sh_filter_params_init(&p);
      FaultyOrientationFilter f(filter_params_from_abi(p));
      f.set_fault(faults[k]);
      sim::GloveModel model(stress_glove(s, 1));
      StressScorer scorer(s, disturbance_end_s(s, model));
      for_each_stress_sample(s, 100.0, 1,
                             [&](int i, double t, double dt, const sim::GloveReading& r,
                                 const Eigen::Quaterniond& truth) {
                               if (i != 0) return;
                               f.update(r.gyro_rad_s, r.accel_m_s2, &r.mag_uT, dt);
                               if (f.initialised()) {
                                 scorer.add(t, orientation_error(f.orientation_enu(), truth));
                               }
                             });
      if (!scorer.outcome().within(bounds)) {
        std::printf("%-20s fails on %-20s %s\n", names[k], s.name,
                    scorer.outcome().describe().c_str());
        failed = true;
        break;
      }
    }
    EXPECT_TRUE(failed) << names[k] << " passed every bound";
  }
}
