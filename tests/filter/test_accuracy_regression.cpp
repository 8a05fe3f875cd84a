// Accuracy regression (issue 9). Bounds on BROAD's metric for both modes on one shared trial
// and on two simulator scenarios, each checked to catch a broken filter (corrections off on
// BROAD, correction inverted in the simulator).
// Figures from the full benchmark (tools/bench.sh) are in bench/RESULTS.md. No timing here.
//
// The BROAD trial is read from STEADYHAND_BROAD_DIR (environment) or the CMake cache variable
// of the same name. Absent: the test skips and says so; under CI=true it fails instead.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "accuracy_eval.hpp"
#include "broad_trial.hpp"
#include "common/faulty_filter.hpp"
#include "common/sim_harness.hpp"
#include "filter/filter_params_map.hpp"

using namespace steadyhand;
using namespace steadyhand::bench;

namespace {

const char* kTrial = "01_undisturbed_slow_rotation_A";

std::string broad_dir() {
  const char* env = std::getenv("STEADYHAND_BROAD_DIR");
  return env && *env ? env : STEADYHAND_BROAD_DIR_DEFAULT;
}

bool in_ci() {
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) == "true";
}

/// The trial through the internal filter with a fault injected (the C API has no faults).
Rmse run_with_fault(const BroadTrial& t, sh_filter_mode mode, FilterFault fault) {
  FaultyOrientationFilter f(filter_params_from_abi(bench_params(mode)));
  f.set_fault(fault);
  std::vector<std::array<double, 4>> q(t.size());
  for (size_t k = 0; k < t.size(); ++k) {
    Eigen::Vector3d g(t.gyr[k][0], t.gyr[k][1], t.gyr[k][2]);
    Eigen::Vector3d a(t.acc[k][0], t.acc[k][1], t.acc[k][2]);
    Eigen::Vector3d m(t.mag[k][0], t.mag[k][1], t.mag[k][2]);
    f.update(g, a, &m, 1.0 / t.rate_hz);
    const auto& e = f.orientation_enu();
    q[k] = {e.w(), e.x(), e.y(), e.z()};
  }
  return score(t, q);
}

double worst(const steadyhand::testing::ScenarioResult& r) {
  double w = 0;
  for (const auto& e : r.error) w = std::max(w, e.rms_total());
  return w;
}

}  // namespace

TEST(AccuracyRegression, BroadTrialBothModes) {
  std::string dir = broad_dir();
  if (!broad_dir_present(dir)) {
    if (in_ci()) FAIL() << "BROAD data missing at '" << dir << "' (CI=true requires it)";
    GTEST_SKIP() << "BROAD data not found at '" << dir
                 << "': skipped (set STEADYHAND_BROAD_DIR or -DSTEADYHAND_BROAD_DIR)";
  }
  BroadTrial t = load_broad_trial(dir, kTrial);
  // Bounds written from the benchmark's figures with margin: PAPER 4.75 deg measured (its
  // full-strength corrections copy sensor noise), IMPROVED 1.5 deg (VQF 9D: 2.0 deg).
  struct Case {
    sh_filter_mode mode;
    const char* name;
    double bound_total_deg;
  } cases[] = {{SH_FILTER_MODE_PAPER, "PAPER", 6.0}, {SH_FILTER_MODE_IMPROVED, "IMPROVED", 2.2}};
  for (const Case& c : cases) {
    TrialRun r = run_trial(t, bench_params(c.mode));
    std::printf(
        "%s %s: total %.2f heading %.2f inclination %.2f deg over %zu samples (bound %.1f)\n",
        kTrial, c.name, r.rmse.total_deg, r.rmse.heading_deg, r.rmse.inclination_deg,
        r.rmse.samples, c.bound_total_deg);
    EXPECT_EQ(r.rejected_samples, 0u);
    EXPECT_GT(r.rmse.samples, 30000u);
    EXPECT_LE(r.rmse.total_deg, c.bound_total_deg) << c.name;
    Rmse broken = run_with_fault(t, c.mode, FilterFault::NoCorrections);
    std::printf("  %s with corrections off: total %.2f deg\n", c.name, broken.total_deg);
    EXPECT_GT(broken.total_deg, c.bound_total_deg)
        << c.name << ": the bound misses a broken filter";
  }
}

TEST(AccuracyRegression, SimulatorBothModes) {
  struct Case {
    const char* name;
    sim::Motion motion;
    bool disturbance;
    double paper_bound_deg, improved_bound_deg;
  } cases[] = {{"slow_rotation", sim::Motion::SlowRotation, false, 1.5, 0.8},
               {"mag_disturbance", sim::Motion::SlowRotation, true, 15.0, 1.0}};
  for (const Case& c : cases) {
    sim::GloveConfig g;
    g.motion = c.motion;
    g.seed = 11;
    g.mag_disturbance = c.disturbance;
    for (sh_filter_mode mode : {SH_FILTER_MODE_PAPER, SH_FILTER_MODE_IMPROVED}) {
      double bound = mode == SH_FILTER_MODE_PAPER ? c.paper_bound_deg : c.improved_bound_deg;
      auto r = steadyhand::testing::run_scenario(g, bench_params(mode), 60.0, 100.0, 3.0);
      // In the simulator the still start gives an exact bias, so gyro integration alone stays
      // good for a minute: the fault that must be caught here is a correction of wrong sign.
      auto broken = steadyhand::testing::run_scenario<FaultyOrientationFilter>(
          g, bench_params(mode), 60.0, 100.0, 3.0,
          [](FaultyOrientationFilter& f) { f.set_fault(FilterFault::InvertedCorrection); });
      const char* mn = mode == SH_FILTER_MODE_PAPER ? "PAPER" : "IMPROVED";
      std::printf("sim %s %s: worst segment %.2f deg (bound %.1f), correction inverted %.2f deg\n",
                  c.name, mn, worst(r), bound, worst(broken));
      EXPECT_LE(worst(r), bound) << c.name << " " << mn;
      EXPECT_GT(worst(broken), bound) << c.name << " " << mn << ": bound misses a broken filter";
    }
  }
}

namespace {
std::string summary_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) return "cannot open " + path;
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const std::string b = "<!-- bench:summary:begin -->", e = "<!-- bench:summary:end -->";
  auto i = text.find(b);
  auto j = text.find(e);
  if (i == std::string::npos || j == std::string::npos || j < i)
    return "no summary markers in " + path;
  return text.substr(i + b.size(), j - i - b.size());
}
}  // namespace

TEST(BenchResults, ReadmeTableEqualsResultsFile) {
  std::string src = STEADYHAND_SOURCE_DIR;
  std::string readme = summary_table(src + "/README.md");
  std::string results = summary_table(src + "/bench/RESULTS.md");
  EXPECT_NE(results.find("| steadyhand IMPROVED"), std::string::npos) << results;
  EXPECT_EQ(readme, results) << "README.md's benchmark table differs from bench/RESULTS.md; "
                                "copy it (tools/bench.sh regenerates RESULTS.md)";
}
