// The rotation across a sample gap (docs/filter.md "Sample gaps"). Inside a gap the gyro saw
// nothing; the trapezoid of the rates at its two ends misses the rotation whenever the rate
// changes inside it (a motion starting or stopping). A hand's rate is smooth at the scale of a
// gap (its bandwidth is a few Hz), so the cubic that matches the rate and its slope at both
// ends (Hermite) is a far better guess. The slope after the gap needs a few samples after it:
// the bridge re-integrates the gap once they have come, and the filter applies the difference.
#pragma once

#include <Eigen/Geometry>

namespace steadyhand {

/// The rate's slope (rad/s^2) at either end of the latest samples: the derivative of the
/// quadratic through three of them kSpan_s or more apart (exact for a rate that is quadratic
/// in time; the secant of two would be off by half its span times the curvature).
class RateSlope {
 public:
  static constexpr double kSpan_s = 0.015;
  /// A sample of rate w (rad/s) dt_s after the last one.
  void add(const Eigen::Vector3d& w, double dt_s) {
    t_s_ += dt_s;
    if (n_ > 0 && t_s_ - t_[n_ - 1] < kSpan_s) return;
    if (n_ == 3) {
      w_[0] = w_[1], w_[1] = w_[2];
      t_[0] = t_[1], t_[1] = t_[2];
      n_ = 2;
    }
    w_[n_] = w;
    t_[n_] = t_s_;
    ++n_;
  }
  /// Starts again at a sample of rate w (after a gap: no span may cross it).
  void restart(const Eigen::Vector3d& w) {
    n_ = 0;
    add(w, 0.0);
  }
  /// Three points held: the slopes can be read.
  bool valid() const { return n_ == 3; }
  /// The slope at the latest sample added and at the oldest point held (valid() only).
  Eigen::Vector3d slope_latest() const { return slope_at(t_s_); }
  Eigen::Vector3d slope_oldest() const { return slope_at(t_[0]); }

 private:
  Eigen::Vector3d slope_at(double t) const {
    double a = t_[0], b = t_[1], c = t_[2];
    return w_[0] * ((2 * t - b - c) / ((a - b) * (a - c))) +
           w_[1] * ((2 * t - a - c) / ((b - a) * (b - c))) +
           w_[2] * ((2 * t - a - b) / ((c - a) * (c - b)));
  }
  Eigen::Vector3d w_[3] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                           Eigen::Vector3d::Zero()};
  double t_[3] = {0, 0, 0};
  double t_s_ = 0;
  int n_ = 0;
};

/// The body-frame rotation over a gap of gap_s (s) whose rate goes from w0 with slope m0 to w1
/// with slope m1 (rad/s, rad/s^2) along the cubic Hermite curve, integrated in sub-steps (the
/// rotation's axis turns inside a long gap).
Eigen::Quaterniond hermite_gap_rotation(const Eigen::Vector3d& w0, const Eigen::Vector3d& m0,
                                        const Eigen::Vector3d& w1, const Eigen::Vector3d& m1,
                                        double gap_s);

}  // namespace steadyhand
