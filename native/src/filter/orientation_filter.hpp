// The seed paper's orientation-correction filter (DESIGN.md §1, paper Eqs. 2-16), plus mode
// OFF (integration only) and IMPROVED (docs/filter.md). One instance per IMU; not thread safe.
// Internally in double precision, ENU earth frame; conversions at the edges.
//
// Pieces: the paper's equations are pure functions (paper_equations.hpp), the bias estimator
// its own unit (bias_estimator.hpp). Fault injection for the deliberately broken variants
// exists only in BasicOrientationFilter<true>, which only a test library instantiates; the
// production filter (OrientationFilter) compiles every fault check out.
#pragma once

#include <cstdint>
#include <type_traits>

#include <Eigen/Geometry>

#include "filter/bias_estimator.hpp"
#include "filter/conventions.hpp"
#include "filter/filter_params.hpp"
#include "filter/gap_bridge.hpp"
#include "filter/paper_equations.hpp"
#include "steadyhand/steadyhand.h"

namespace steadyhand {

/// Deliberately broken variants, used only by tests to show the accuracy bounds catch faults.
enum class FilterFault {
  None,
  NoCorrections,       ///< dq_A = dq_M = identity (bias estimation still on)
  InvertedCorrection,  ///< dq_A and dq_M conjugated
  AlphaZero,           ///< alpha stuck at 0 (IMPROVED: correction gains 0)
  AlphaOne,            ///< alpha stuck at 1 (IMPROVED: snapped to the raw accelerometer)
};

template <bool kFaultInjection>
class BasicOrientationFilter {
 public:
  /// Parameters as the filter reads them (filter_params.hpp; the ABI struct is mapped and
  /// validated in filter/filter_params_map.hpp). The defaults are the documented ones.
  explicit BasicOrientationFilter(const FilterParams& params = FilterParams{});

  const FilterParams& params() const { return params_; }
  /// Replaces the parameters, keeping the state (a mode switch mid-stream is allowed).
  void set_params(const FilterParams& params);
  /// The test build only (it does not exist in OrientationFilter).
  template <bool kEnabled = kFaultInjection, typename = std::enable_if_t<kEnabled>>
  void set_fault(FilterFault fault) {
    fault_ = fault;
  }
  void reset();

  /// One sample: gyro rad/s, accel m/s^2 (specific force), mag uT or nullptr, dt in s.
  /// Callers validate finiteness and dt (the C shim does).
  void update(const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel, const Eigen::Vector3d* mag,
              double dt_s);

  bool initialised() const { return initialised_; }
  /// Sensor -> ENU. Identity before initialisation.
  const Eigen::Quaterniond& orientation_enu() const { return q_; }
  /// Sensor -> params().earth_frame.
  Eigen::Quaterniond orientation() const;

  const Eigen::Vector3d& bias() const { return bias_.bias(); }
  bool bias_valid() const { return bias_.valid(); }
  bool still() const { return bias_.still(); }
  double alpha() const { return alpha_; }
  /// This sample's gyro prediction (before its corrections), sensor -> ENU.
  Eigen::Quaterniond gyro_orientation_enu() const {
    return improved_active() ? Eigen::Quaterniond(q_corr_prev_ * q_ins_) : q_gyro_;
  }
  /// This sample's corrections as rotations in the sensor frame (Eqs. 6 and 11).
  Eigen::Quaterniond correction_gravity() const {
    if (!improved_active()) return dq_a_;
    Eigen::Quaterniond g = gyro_orientation_enu();
    return g.conjugate() * r_a_ * g;
  }
  Eigen::Quaterniond correction_mag() const {
    if (!improved_active()) return dq_m_;
    Eigen::Quaterniond t = r_a_ * gyro_orientation_enu();
    return t.conjugate() * r_m_ * t;
  }
  /// Their angles, rad (cheap: a conjugation keeps the angle).
  double correction_gravity_rad() const { return rotation_angle(improved_active() ? r_a_ : dq_a_); }
  double correction_mag_rad() const { return rotation_angle(improved_active() ? r_m_ : dq_m_); }
  const Eigen::Vector3d& gravity_ref() const { return a_int_; }
  const Eigen::Vector3d& mag_ref() const { return m_int_; }
  uint64_t samples() const { return samples_; }
  /// IMPROVED: whether the last magnetometer sample was trusted (not a disturbance).
  bool mag_trusted() const { return mag_trusted_; }

  /// Fills the C read-out struct (orientations in params().earth_frame).
  void get_state(sh_filter_state* out) const;

  // The paper's equations (paper_equations.hpp), here for the per-equation unit tests.
  static Eigen::Quaterniond integrate(const Eigen::Quaterniond& q0, const Eigen::Vector3d& w,
                                      double dt_s) {
    return paper::integrate(q0, w, dt_s);
  }
  static Eigen::Vector3d predict(const Eigen::Quaterniond& q, const Eigen::Vector3d& ref) {
    return paper::predict(q, ref);
  }
  static Eigen::Quaterniond correction(const Eigen::Vector3d& m, const Eigen::Vector3d& p) {
    return paper::correction(m, p);
  }
  static Eigen::Quaterniond slerp(const Eigen::Quaterniond& gm, const Eigen::Quaterniond& ga,
                                  double alpha) {
    return paper::slerp(gm, ga, alpha);
  }
  static Eigen::Quaterniond orientation_from_vectors(const Eigen::Vector3d& accel,
                                                     const Eigen::Vector3d* mag) {
    return paper::orientation_from_vectors(accel, mag);
  }

 private:
  bool fault(FilterFault f) const {
    if constexpr (kFaultInjection) return fault_ == f;
    return false;
  }
  void initialise(const Eigen::Vector3d& accel, const Eigen::Vector3d* mag);
  void step_paper(const Eigen::Vector3d& w_b, const Eigen::Vector3d& accel,
                  const Eigen::Vector3d* mag, double dt_s);
  void step_improved(const Eigen::Vector3d& w_b, const Eigen::Vector3d& accel,
                     const Eigen::Vector3d* mag, double dt_s);
  void improved_start(const Eigen::Vector3d& accel);
  bool improved_active() const { return params_.mode == FilterMode::Improved && improved_ready_; }
  /// The tilt correction over dt_s (a rotation in ENU, applied on the left of q); `shock`:
  /// this sample is one.
  Eigen::Quaterniond improved_tilt(const Eigen::Vector3d& accel, double dt_s, double stillness,
                                   bool shock, double tilt_tau_s);
  /// The heading correction over dt_s (about ENU's up); corr_tilted is q_corr after the tilt.
  Eigen::Quaterniond improved_heading(const Eigen::Vector3d* mag, double dt_s, double heading_tau_s,
                                      const Eigen::Quaterniond& corr_tilted);

  FilterParams params_;
  FilterFault fault_ = FilterFault::None;  ///< read only when kFaultInjection

  bool initialised_ = false;
  Eigen::Quaterniond q_ = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond q_gyro_ = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond dq_a_ = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond dq_m_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d a_int_ = Eigen::Vector3d(0, 0, 9.81);
  Eigen::Vector3d m_int_ = Eigen::Vector3d::Zero();
  bool has_mag_ref_ = false;
  double alpha_ = 0;
  uint64_t samples_ = 0;
  double elapsed_s_ = 0;
  BiasEstimator bias_;

  // IMPROVED (docs/filter.md "IMPROVED"). The orientation is q = q_corr (x) q_ins: q_ins
  // integrates the gyro only (sensor -> an almost inertial frame I), q_corr takes I to ENU
  // and holds every correction. The accelerometer is low-passed in I, where the corrections
  // never reach it, so the low-pass and the orientation cannot disagree about a correction.
  bool improved_ready_ = false;
  Eigen::Quaterniond q_ins_ = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond q_corr_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d acc_lp1_ = Eigen::Vector3d(0, 0, 9.81), acc_lp2_ = Eigen::Vector3d(0, 0, 9.81);
  Eigen::Vector3d w_prev_ = Eigen::Vector3d::Zero();         ///< the last unbiased rate, rad/s
  Eigen::Quaterniond r_a_ = Eigen::Quaterniond::Identity();  ///< this sample's tilt correction, ENU
  Eigen::Quaterniond r_m_ = Eigen::Quaterniond::Identity();  ///< and heading correction, ENU
  /// The corrections run every kCorrectionPeriod_s of samples (every sample at 100 Hz and
  /// below); corr_dt_s_ is the time since they last ran.
  static constexpr double kCorrectionPeriod_s = 0.01;
  double corr_dt_s_ = 0;
  Eigen::Quaterniond q_corr_prev_ = Eigen::Quaterniond::Identity();  ///< q_corr before this sample
  double dt_usual_s_ = 0;  ///< the usual time step (slow low-pass; gaps are found against it)
  /// Sample gaps (docs/filter.md "Sample gaps"): the rate's slope before a gap and, once the
  /// samples after it give the slope there, the gap re-integrated along the Hermite cubic.
  RateSlope slope_;
  struct PendingGap {
    bool active = false;
    Eigen::Quaterniond q_before = Eigen::Quaterniond::Identity();   ///< q_ins before the gap
    Eigen::Quaterniond trapezoid = Eigen::Quaterniond::Identity();  ///< applied over it (body)
    /// The rate and slope before it, the rate after it.
    Eigen::Vector3d w0 = Eigen::Vector3d::Zero(), m0 = Eigen::Vector3d::Zero(),
                    w1 = Eigen::Vector3d::Zero();
    double gap_s = 0;  ///< the gap's step (s)
  } gap_;
  double improved_time_s_ = 0;  ///< since IMPROVED started (gain start-up ramp)
  double shock_s_ = 0;          ///< time the tilt correction has been held for shocks
  double mag_rejected_s_ = 0;
  double mag_home_norm_ = 0, mag_home_sin_dip_ = 0;  ///< the field at initialisation
  double mag_ref_norm_ = 0, mag_ref_sin_dip_ = 0;    ///< the field trusted now
  double mag_ref_cos_dip_ = -1;                      ///< its cos(dip), floored; < 0: to compute
  double mag_cand_norm_ = 0, mag_cand_sin_dip_ = 0;  ///< ~1 s low-pass of the field seen
  bool mag_trusted_ = true;
};

using OrientationFilter = BasicOrientationFilter<false>;
extern template class BasicOrientationFilter<false>;

}  // namespace steadyhand
