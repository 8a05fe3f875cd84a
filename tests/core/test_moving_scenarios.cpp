// Moving scenarios from the simulator: the error against ground truth per segment and mode,
// with bounds stated in the table below (before any run). The same scenarios run with
// deliberately broken filters, and each broken filter must fail a bound in at least one
// scenario: that shows the bounds catch real faults.
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/faulty_filter.hpp"
#include "common/sim_harness.hpp"

using namespace steadyhand;
using namespace steadyhand::testing;

namespace {

struct Scenario {
  const char* name;
  sim::Motion motion;
  bool disturbance;
  double duration_s;
  // Bounds on the RMS total error (deg) over all samples after the 3 s warm-up, per mode.
  double paper_rms_deg;
  double improved_rms_deg;
};

// Bounds, written down before the run.
const Scenario kScenarios[] = {
    {"slow_rotation", sim::Motion::SlowRotation, false, 60.0, 3.0, 3.0},
    {"fast_rotation", sim::Motion::FastRotation, false, 60.0, 6.0, 5.0},
    {"fast_motion", sim::Motion::FastMotion, false, 60.0, 12.0, 6.0},
    {"flex", sim::Motion::Flex, false, 40.0, 3.0, 3.0},
    {"reach", sim::Motion::Reach, false, 40.0, 6.0, 4.0},
    {"mag_disturbance", sim::Motion::SlowRotation, true, 60.0, 15.0, 6.0},
};
constexpr double kWarmup_s = 3.0;
constexpr double kRate_hz = 100.0;

ScenarioResult run(const Scenario& s, sh_filter_mode mode, FilterFault fault) {
  sim::GloveConfig g;
  g.motion = s.motion;
  g.seed = 11;
  g.mag_disturbance = s.disturbance;
  return run_scenario<FaultyOrientationFilter>(
      g, params_for(mode), s.duration_s, kRate_hz, kWarmup_s,
      [fault](FaultyOrientationFilter& f) { f.set_fault(fault); });
}

double worst_rms(const ScenarioResult& r) {
  double w = 0;
  for (const auto& e : r.error) w = std::max(w, e.rms_total());
  return w;
}

void print(const char* label, const Scenario& s, const ScenarioResult& r, double bound) {
  std::printf("%-22s %-16s", label, s.name);
  for (int i = 0; i < sim::kImuCount; ++i) {
    std::printf("  %s rms %6.2f (head %6.2f incl %5.2f) max %6.2f",
                i == 0   ? "palm"
                : i == 1 ? "prox"
                         : "inter",
                r.error[i].rms_total(), r.error[i].rms_heading(), r.error[i].rms_incl(),
                r.error[i].max_total);
  }
  std::printf("  | bound %.1f -> %s\n", bound, worst_rms(r) <= bound ? "within" : "EXCEEDED");
}

}  // namespace

TEST(MovingScenarios, PaperModeWithinBounds) {
  for (const Scenario& s : kScenarios) {
    ScenarioResult r = run(s, SH_FILTER_MODE_PAPER, FilterFault::None);
    print("PAPER", s, r, s.paper_rms_deg);
    EXPECT_LE(worst_rms(r), s.paper_rms_deg) << s.name;
  }
}

TEST(MovingScenarios, ImprovedModeWithinBounds) {
  for (const Scenario& s : kScenarios) {
    ScenarioResult r = run(s, SH_FILTER_MODE_IMPROVED, FilterFault::None);
    print("IMPROVED", s, r, s.improved_rms_deg);
    EXPECT_LE(worst_rms(r), s.improved_rms_deg) << s.name;
  }
}

TEST(MovingScenarios, BrokenFiltersFailTheBounds) {
  struct Broken {
    const char* name;
    FilterFault fault;
  };
  const Broken broken[] = {{"corrections off", FilterFault::NoCorrections},
                           {"correction inverted", FilterFault::InvertedCorrection},
                           {"alpha stuck at 0", FilterFault::AlphaZero},
                           {"alpha stuck at 1", FilterFault::AlphaOne}};
  for (const Broken& b : broken) {
    int failed = 0;
    for (const Scenario& s : kScenarios) {
      ScenarioResult r = run(s, SH_FILTER_MODE_PAPER, b.fault);
      std::string label = std::string("PAPER, ") + b.name;
      print(label.c_str(), s, r, s.paper_rms_deg);
      if (worst_rms(r) > s.paper_rms_deg) ++failed;
    }
    EXPECT_GE(failed, 1) << "the bounds did not catch '" << b.name << "'";
  }
}
