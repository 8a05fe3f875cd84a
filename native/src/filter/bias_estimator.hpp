// Gyro bias estimation in still periods (paper Eq. 2 and IMPROVED's refinement,
// docs/filter.md): finds runs of still samples, and once a run is bias_window_s long takes the
// bias as the mean of the run (SH_BIAS_AVERAGE_RUN) or of its last bias_window_s
// (SH_BIAS_AVERAGE_WINDOW). The window is a running estimate over kBlocks sub-blocks of
// window/kBlocks each, so its memory does not depend on the sample rate (any window at any
// rate; the mean covers the last window to within one block). Not thread safe.
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Core>

namespace steadyhand {

struct BiasEstimatorParams {
  bool window_average = false;    ///< SH_BIAS_AVERAGE_WINDOW (else the whole run)
  double window_s = 0.25;         ///< still time before an estimate, s
  double still_gyro_rad_s = 0.1;  ///< rate threshold of a still sample, rad/s
  double still_accel_m_s2 = 0.5;  ///< | |a| - g | threshold of a still sample, m/s^2
  double gravity_m_s2 = 9.81;
  /// IMPROVED: once a bias is known, test the unbiased rate against a quarter of the
  /// threshold (slow motion is not stillness); a run still by the raw rate and steady for 1 s
  /// counts too (a drifted bias is found again); a run of length T moves the estimate the
  /// fraction T / (T + refine_tau_s) of the way to its mean.
  bool refine = false;
  double refine_tau_s = 10.0;
};

/// IMPROVED's drift model of the bias: a gyro warming up drifts steadily, so two still runs
/// apart give the bias's rate of change, and between still runs the estimate follows it, for no
/// longer than the span the rate was measured over. A MEMS gyro's bias drifts by far less than
/// kMaxBiasDrift_rad_s2 (0.1 deg/s per s); a faster apparent drift is a slow motion taken for
/// stillness, and is limited to it.
constexpr double kMaxBiasDrift_rad_s2 = 0.1 * 3.14159265358979323846 / 180.0;

class BiasEstimator {
 public:
  static constexpr int kBlocks = 32;

  explicit BiasEstimator(const BiasEstimatorParams& p = {}) : p_(p) {}
  void set_params(const BiasEstimatorParams& p) { p_ = p; }

  /// One sample; `estimate` false (mode OFF) tracks stillness without estimating.
  void update(const Eigen::Vector3d& gyro_rad_s, const Eigen::Vector3d& accel_m_s2,
              const Eigen::Vector3d* mag_uT, double dt_s, bool estimate);

  const Eigen::Vector3d& bias() const { return bias_; }
  bool valid() const { return valid_; }
  /// The current still run is at least window_s long.
  bool still() const { return run_s_ + 1e-9 >= p_.window_s; }
  /// Adds a correction to the estimate (bias estimation in motion).
  void adjust(const Eigen::Vector3d& delta_rad_s) { bias_ += delta_rad_s; }

  /// Means of the current still run (for initialisation); false when there is none.
  bool run_means(Eigen::Vector3d* accel, Eigen::Vector3d* mag, bool* has_mag) const;

 private:
  void end_run();
  /// A still run that gave an estimate ended: its mean at its middle measures the drift.
  void record_run();
  Eigen::Vector3d window_mean() const;

  BiasEstimatorParams p_;
  Eigen::Vector3d bias_ = Eigen::Vector3d::Zero();
  bool valid_ = false;
  double run_s_ = 0;
  Eigen::Vector3d run_gyro_ = Eigen::Vector3d::Zero(), run_accel_ = Eigen::Vector3d::Zero(),
                  run_mag_ = Eigen::Vector3d::Zero();
  uint64_t run_n_ = 0, run_mag_n_ = 0;
  Eigen::Vector3d run_start_bias_ = Eigen::Vector3d::Zero();
  bool have_run_start_ = false;
  // The drift model (refine only): the last still run's mean and middle, the rate.
  double time_s_ = 0;
  Eigen::Vector3d last_run_mean_ = Eigen::Vector3d::Zero();
  double last_run_mid_s_ = 0;
  bool have_last_run_ = false;
  Eigen::Vector3d drift_ = Eigen::Vector3d::Zero();
  double drift_left_s_ = 0;  ///< how much longer the estimate follows drift_
  // The window: a ring of block sums; block `head_` is filling.
  struct Block {
    Eigen::Vector3d gyro = Eigen::Vector3d::Zero();
    uint64_t n = 0;
    double s = 0;
  };
  std::array<Block, kBlocks + 1> blocks_{};
  // IMPROVED: a run still by the raw rate and steady (no rotation seen by any sensor).
  static constexpr double kSteadyRun_s = 1.0;
  /// cos^2 of the largest angle of the accelerometer (0.01 rad) and magnetometer (0.02 rad)
  /// directions from the run's mean.
  static constexpr double kCos2MaxTilt = 0.99990000333;  // cos^2(0.01)
  static constexpr double kCos2MaxTurn = 0.99960005333;  // cos^2(0.02)
  struct SteadyRun {
    Eigen::Vector3d gyro_sum = Eigen::Vector3d::Zero(), accel_sum = Eigen::Vector3d::Zero(),
                    mag_sum = Eigen::Vector3d::Zero();
    uint64_t n = 0, mag_n = 0;
    double s = 0;
    /// Adds a sample; false (and the run restarts) when it is not still and steady.
    bool add(const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel, const Eigen::Vector3d* mag,
             double dt_s, const BiasEstimatorParams& p);
  };
  SteadyRun steady_;
  int head_ = 0, filled_ = 0;  ///< filled_: complete blocks behind head_ (at most kBlocks)
};

}  // namespace steadyhand
