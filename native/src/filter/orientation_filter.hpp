// The seed paper's orientation-correction filter (DESIGN.md §1, paper Eqs. 2-16), plus mode
// OFF (integration only) and IMPROVED. One instance per IMU; not thread safe.
// Internally in double precision, ENU earth frame; conversions at the edges.
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Geometry>

#include "steadyhand/steadyhand.h"

namespace steadyhand {

/// Deliberately broken variants, used only by tests to show the accuracy bounds catch faults.
enum class FilterFault {
  None,
  NoCorrections,       ///< dq_A = dq_M = identity (bias estimation still on)
  InvertedCorrection,  ///< dq_A and dq_M conjugated
  AlphaZero,           ///< alpha stuck at 0
  AlphaOne,            ///< alpha stuck at 1
};

class OrientationFilter {
 public:
  /// Defaults (docs/filter.md).
  static sh_filter_params default_params();
  /// Throws Error(SH_ERROR_INVALID_ARGUMENT) naming the first bad parameter.
  static void validate(const sh_filter_params& params);

  explicit OrientationFilter(const sh_filter_params& params = default_params());

  const sh_filter_params& params() const { return params_; }
  /// Replaces the parameters, keeping the state (a mode switch mid-stream is allowed).
  void set_params(const sh_filter_params& params);
  void set_fault(FilterFault fault) { fault_ = fault; }
  void reset();

  /// One sample: gyro rad/s, accel m/s^2 (specific force), mag uT or nullptr, dt in s.
  /// Callers validate finiteness and dt (the C shim does).
  void update(const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel,
              const Eigen::Vector3d* mag, double dt_s);

  bool initialised() const { return initialised_; }
  /// Sensor -> ENU. Identity before initialisation.
  const Eigen::Quaterniond& orientation_enu() const { return q_; }
  /// Sensor -> params().earth_frame.
  Eigen::Quaterniond orientation() const;

  const Eigen::Vector3d& bias() const { return bias_; }
  bool bias_valid() const { return bias_valid_; }
  bool still() const { return still_run_s_ >= params_.bias_window_s; }
  double alpha() const { return alpha_; }
  const Eigen::Quaterniond& gyro_orientation_enu() const { return q_gyro_; }
  const Eigen::Quaterniond& correction_gravity() const { return dq_a_; }
  const Eigen::Quaterniond& correction_mag() const { return dq_m_; }
  const Eigen::Vector3d& gravity_ref() const { return a_int_; }
  const Eigen::Vector3d& mag_ref() const { return m_int_; }
  uint64_t samples() const { return samples_; }
  /// IMPROVED: whether the last magnetometer sample was trusted (not a disturbance).
  bool mag_trusted() const { return mag_trusted_; }

  /// Fills the C read-out struct (orientations in params().earth_frame).
  void get_state(sh_filter_state* out) const;

  // Building blocks, public for the per-equation unit tests.
  /// Eq. 3-4: q_G = exp(dt * q_dot (x) q0*) (x) q0 with q_dot = 1/2 q0 (x) w.
  static Eigen::Quaterniond integrate(const Eigen::Quaterniond& q0, const Eigen::Vector3d& w_body,
                                      double dt_s);
  /// Eq. 5 / 10: the earth-frame reference seen in the sensor frame, q* (x) ref (x) q.
  static Eigen::Vector3d predict(const Eigen::Quaterniond& q, const Eigen::Vector3d& ref_earth);
  /// Eq. 6-8 / 11-13: normalize([measured x predicted, |m||p| + m.p]); identity when degenerate.
  static Eigen::Quaterniond correction(const Eigen::Vector3d& measured,
                                       const Eigen::Vector3d& predicted);
  /// Eq. 15-16 SLERP(q_GM, q_GA; alpha) (alpha = 1 gives q_GA), along the shorter arc.
  static Eigen::Quaterniond slerp(const Eigen::Quaterniond& q_gm, const Eigen::Quaterniond& q_ga,
                                  double alpha);
  /// Sensor -> ENU from one accelerometer and magnetometer reading (TRIAD; heading from
  /// magnetic north). Without mag (nullptr) the sensor's x axis is taken as east.
  static Eigen::Quaterniond orientation_from_vectors(const Eigen::Vector3d& accel,
                                                     const Eigen::Vector3d* mag);

 private:
  void initialise(const Eigen::Vector3d& accel, const Eigen::Vector3d* mag);
  void update_bias(const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel,
                   const Eigen::Vector3d* mag, double dt_s);
  double stillness(const Eigen::Vector3d& w_b, const Eigen::Vector3d& accel) const;
  void step_paper(const Eigen::Vector3d& w_b, const Eigen::Vector3d& accel,
                  const Eigen::Vector3d* mag, double dt_s);
  void step_improved(const Eigen::Vector3d& w_b, const Eigen::Vector3d& accel,
                     const Eigen::Vector3d* mag, double dt_s);
  void improved_start(const Eigen::Vector3d& accel);

  sh_filter_params params_;
  FilterFault fault_ = FilterFault::None;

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

  // IMPROVED: the accelerometer low-passed in the earth frame, disturbance timers, and the
  // magnetic reference's norm and dip (re-learnt after a long steady disturbance).
  bool improved_ready_ = false;
  Eigen::Vector3d acc_lp_ = Eigen::Vector3d(0, 0, 9.81);
  double improved_time_s_ = 0;  ///< since IMPROVED started (gain start-up ramp)
  double acc_rejected_s_ = 0;
  double mag_rejected_s_ = 0;
  double mag_ref_norm_ = 0, mag_ref_sin_dip_ = 0;
  double mag_cand_norm_ = 0, mag_cand_sin_dip_ = 0;
  bool mag_trusted_ = true;

  // Bias estimation: the current still run.
  Eigen::Vector3d bias_ = Eigen::Vector3d::Zero();
  bool bias_valid_ = false;
  double still_run_s_ = 0;
  Eigen::Vector3d run_gyro_sum_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d run_accel_sum_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d run_mag_sum_ = Eigen::Vector3d::Zero();
  uint64_t run_count_ = 0;
  uint64_t run_mag_count_ = 0;
  // The last bias_window_s of still samples (for SH_BIAS_AVERAGE_WINDOW).
  static constexpr size_t kWindowCapacity = 4096;
  std::array<Eigen::Vector3d, kWindowCapacity> window_gyro_{};
  std::array<double, kWindowCapacity> window_dt_{};
  size_t window_head_ = 0, window_size_ = 0;
  double window_time_s_ = 0;
};

}  // namespace steadyhand
