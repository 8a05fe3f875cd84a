// The filter stress suite's scenarios and bounds (docs/filter.md "Stress suite"): the
// simulated glove at its worst — shaking, impacts, spins, fast translations, magnets, an iron
// desk, gyro faults, accelerometer clipping, time-step jitter and sample gaps — each at any
// rate and seed, in simulated time. A run is a stream of per-sample errors of one IMU; the
// bounds are judged on that stream, the same way for every filter under test.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "common/orientation_metrics.hpp"
#include "drivers/sim/glove_model.hpp"
#include "drivers/sim/sample_clock.hpp"

namespace steadyhand::testing {

/// One scenario: a motion, disturbances, and when its disturbance ends (s; 0 = the motion's
/// own end for stress motions, else none: the disturbance lasts the whole run).
struct StressScenario {
  const char* name;
  sim::Motion motion;
  double duration_s;
  std::function<void(sim::GloveConfig&)> configure;  ///< disturbances (may be empty)
  bool magnetic = false;  ///< a field disturbance: the relaxed heading bound applies during it
  double disturbance_t0_s = 0, disturbance_t1_s = 0;  ///< magnetic disturbances only
  double jitter = 0;
  bool gaps = false;
  /// The same scenario as `sim:` URI keys (docs/uris.md), for the run through a tracker.
  std::string uri_keys = {};
};

/// Bounds, written before any run (issue 14): inclination never above 5 deg for longer than
/// 0.5 s and below 2 deg within 2 s of the end of a disturbance; heading <= 5 deg undisturbed,
/// <= 10 deg during a magnetic disturbance, back within 3 deg 10 s after it.
struct StressBounds {
  double incl_limit_deg = 5.0, incl_max_span_s = 0.5;
  double incl_settled_deg = 2.0, incl_settle_s = 2.0;
  double heading_deg = 5.0, heading_disturbed_deg = 10.0;
  double heading_recovered_deg = 3.0, heading_recover_s = 10.0;
};

/// The stress suite (the same list for every rate and seed).
inline std::vector<StressScenario> stress_scenarios() {
  using M = sim::Motion;
  std::vector<StressScenario> s;
  s.push_back({"shake", M::Shake, 40.0, {}});
  s.back().uri_keys = "motion=shake";
  s.push_back({"impacts", M::Impacts, 40.0, {}});
  s.back().uri_keys = "motion=impacts";
  s.push_back({"spin", M::Spin, 40.0, {}});
  s.back().uri_keys = "motion=spin";
  s.push_back({"fast_translation", M::FastTranslation, 75.0, {}});
  s.back().uri_keys = "motion=fast_translation";
  s.push_back({"impacts_clipped_16g", M::Impacts, 40.0,
               [](sim::GloveConfig& g) { g.accel_clip_m_s2 = 16 * 9.81; }});
  s.back().uri_keys = "motion=impacts&accel_clip_g=16";
  s.push_back({"shake_clipped_16g", M::Shake, 40.0,
               [](sim::GloveConfig& g) { g.accel_clip_m_s2 = 16 * 9.81; }});
  s.back().uri_keys = "motion=shake&accel_clip_g=16";
  StressScenario magnet{"magnet_2cm", M::SlowRotation, 40.0, [](sim::GloveConfig& g) {
                          g.magnet_distance_m = 0.02;
                          g.magnet_t0_s = 10.0;
                        }};
  magnet.magnetic = true;
  magnet.disturbance_t0_s = 10.0;
  magnet.disturbance_t1_s = 21.0;
  magnet.uri_keys = "motion=slow_rotation&magnet_cm=2";
  s.push_back(magnet);
  StressScenario desk{"iron_desk", M::SlowRotation, 60.0, [](sim::GloveConfig& g) {
                        g.desk_offset_uT = Eigen::Vector3d(6.0, -4.0, -14.0);
                        g.desk_t0_s = 10.0;
                        g.desk_duration_s = 30.0;
                      }};
  desk.magnetic = true;
  desk.disturbance_t0_s = 10.0;
  desk.disturbance_t1_s = 40.0;
  desk.uri_keys = "motion=slow_rotation&desk_uT=6,-4,-14";
  s.push_back(desk);
  s.push_back({"bias_drift_2dps", M::SlowRotation, 90.0, [](sim::GloveConfig& g) {
                 // Warming up: each bias grows by up to 2 deg/s over the 90 s (a quarter period).
                 g.gyro_bias_drift_rad_s = 2.0 * M_PI / 180.0;
                 g.gyro_bias_drift_period_s = 360.0;
               }});
  s.back().uri_keys = "motion=slow_rotation&bias_drift_dps=2&bias_drift_period_s=360";
  s.push_back({"gyro_scale_1pct", M::FastRotation, 60.0,
               [](sim::GloveConfig& g) { g.gyro_scale_error = 0.01; }});
  s.back().uri_keys = "motion=fast_rotation&gyro_scale_error=0.01";
  StressScenario jitter{"jitter_30pct", M::FastMotion, 40.0, {}};
  jitter.jitter = 0.3;
  jitter.uri_keys = "motion=fast_motion&jitter=0.3";
  s.push_back(jitter);
  StressScenario gaps{"gaps_50_200ms", M::FastRotation, 40.0, {}};
  gaps.gaps = true;
  gaps.uri_keys = "motion=fast_rotation&gaps=1";
  s.push_back(gaps);
  return s;
}

/// What a run showed, against the bounds.
struct StressOutcome {
  double longest_incl_span_s = 0;    ///< longest time continuously above incl_limit_deg
  double incl_after_settle_deg = 0;  ///< max inclination from disturbance end + settle on
  double heading_undisturbed_deg = 0;
  double heading_disturbed_deg = 0;
  double heading_after_recover_deg = 0;
  double max_incl_deg = 0;
  bool initialised = false;
  bool finite = true;

  bool within(const StressBounds& b) const {
    return initialised && finite && longest_incl_span_s <= b.incl_max_span_s &&
           incl_after_settle_deg <= b.incl_settled_deg &&
           heading_undisturbed_deg <= b.heading_deg &&
           heading_disturbed_deg <= b.heading_disturbed_deg &&
           heading_after_recover_deg <= b.heading_recovered_deg;
  }
  std::string describe() const {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "incl>5 for %.2fs, incl after settle %.2f, max incl %.1f | heading %.2f, "
                  "disturbed %.2f, after %.2f",
                  longest_incl_span_s, incl_after_settle_deg, max_incl_deg, heading_undisturbed_deg,
                  heading_disturbed_deg, heading_after_recover_deg);
    return buf;
  }
};

/// Scores a stream of (time, error) samples against the scenario's timeline.
class StressScorer {
 public:
  StressScorer(const StressScenario& s, double disturbance_end_s, const StressBounds& b = {})
      : s_(s), end_s_(disturbance_end_s), b_(b) {}

  /// A sample gap ended at t: a disturbance of its own (inclination back below
  /// incl_settled_deg within incl_settle_s, heading within heading_disturbed_deg and back
  /// below heading_deg heading_recover_s after it).
  void gap(double t) { last_gap_s_ = t; }

  void add(double t, const AngleError& e) {
    if (!std::isfinite(e.total_deg)) o_.finite = false;
    o_.initialised = true;
    if (t < kWarmup_s) return;
    o_.max_incl_deg = std::max(o_.max_incl_deg, e.inclination_deg);
    if (e.inclination_deg > b_.incl_limit_deg) {
      if (span_start_ < 0) span_start_ = t;
      o_.longest_incl_span_s = std::max(o_.longest_incl_span_s, t - span_start_);
    } else {
      span_start_ = -1;
    }
    bool after_gap = last_gap_s_ >= 0 && t < last_gap_s_ + b_.heading_recover_s;
    bool settling_gap = last_gap_s_ >= 0 && t < last_gap_s_ + b_.incl_settle_s;
    if (t >= end_s_ + b_.incl_settle_s && !settling_gap) {
      o_.incl_after_settle_deg = std::max(o_.incl_after_settle_deg, e.inclination_deg);
    }
    if (after_gap) {
      o_.heading_disturbed_deg = std::max(o_.heading_disturbed_deg, e.heading_deg);
      return;
    }
    bool in_mag = s_.magnetic && t >= s_.disturbance_t0_s && t < s_.disturbance_t1_s;
    bool recovering =
        s_.magnetic && t >= s_.disturbance_t1_s && t < s_.disturbance_t1_s + b_.heading_recover_s;
    if (in_mag) {
      o_.heading_disturbed_deg = std::max(o_.heading_disturbed_deg, e.heading_deg);
    } else if (s_.magnetic && !recovering && t >= s_.disturbance_t1_s) {
      o_.heading_after_recover_deg = std::max(o_.heading_after_recover_deg, e.heading_deg);
    } else if (!recovering) {
      o_.heading_undisturbed_deg = std::max(o_.heading_undisturbed_deg, e.heading_deg);
    }
  }
  const StressOutcome& outcome() const { return o_; }

  static constexpr double kWarmup_s = 2.0;  ///< the glove's lead-in of rest (initialisation)

 private:
  StressScenario s_;
  double end_s_;
  StressBounds b_;
  StressOutcome o_;
  double span_start_ = -1;
  double last_gap_s_ = -1;
};

/// Where a scenario's disturbance ends: the stress motion's end, the magnetic disturbance's,
/// or (a fault lasting the whole run, or timing faults) the run's end.
inline double disturbance_end_s(const StressScenario& s, const sim::GloveModel& model) {
  if (s.magnetic) return s.disturbance_t1_s;
  if (model.stress_end_s() > 0) return model.stress_end_s();
  if (s.gaps) return 0;  // each gap is its own disturbance (StressScorer::gap)
  return s.duration_s;
}

inline sim::GloveConfig stress_glove(const StressScenario& s, uint64_t seed) {
  sim::GloveConfig g;
  g.motion = s.motion;
  g.seed = seed;
  g.mag_disturbance = false;
  if (s.configure) s.configure(g);
  return g;
}

inline sim::SampleTiming stress_timing(const StressScenario& s, double rate_hz, uint64_t seed) {
  sim::SampleTiming t;
  t.rate_hz = rate_hz;
  t.jitter = s.jitter;
  t.gaps = s.gaps;
  t.seed = seed;
  return t;
}

/// One IMU's readings and truth along a scenario, sample by sample, to any consumer:
/// fn(t_s, dt_s, gyro, accel, mag, truth sensor->ENU) for each of the glove's IMUs in turn
/// (imu index first).
template <typename Fn>
void for_each_stress_sample(const StressScenario& s, double rate_hz, uint64_t seed, Fn&& fn) {
  sim::GloveModel model(stress_glove(s, seed));
  sim::SampleClock clock(stress_timing(s, rate_hz, seed));
  double last = clock.next();  // t = 0: no step before it
  for (;;) {
    double t = clock.next();
    if (t > s.duration_s) break;
    sim::GloveTruth truth = model.truth_at(t);
    auto r = model.measure_all(truth);
    for (int i = 0; i < sim::kImuCount; ++i) {
      fn(i, t, t - last, r[static_cast<size_t>(i)], truth.sensor_to_enu[static_cast<size_t>(i)]);
    }
    last = t;
  }
}

}  // namespace steadyhand::testing
