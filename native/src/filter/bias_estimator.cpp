#include "filter/bias_estimator.hpp"

#include <algorithm>
#include <cmath>

namespace steadyhand {
namespace {

/// | |a| - g | < tol, on |a|^2 (no square root per sample).
bool near_gravity(const Eigen::Vector3d& a, double g, double tol) {
  double a2 = a.squaredNorm(), hi = g + tol, lo = g - tol;
  return a2 < hi * hi && (lo <= 0 || a2 > lo * lo);
}

}  // namespace

void BiasEstimator::record_run() {
  Eigen::Vector3d mean = run_gyro_ / static_cast<double>(run_n_);
  double mid_s = time_s_ - 0.5 * run_s_;
  if (have_last_run_) {
    double span_s = mid_s - last_run_mid_s_;
    Eigen::Vector3d d = (mean - last_run_mean_) / span_s;
    double n = d.norm();
    if (n > kMaxBiasDrift_rad_s2) d *= kMaxBiasDrift_rad_s2 / n;
    drift_ = d;
    drift_left_s_ = span_s;
  }
  last_run_mean_ = mean;
  last_run_mid_s_ = mid_s;
  have_last_run_ = true;
}

void BiasEstimator::end_run() {
  if (run_n_ == 0) return;  // nothing to clear (the usual case in motion)
  if (p_.refine && valid_ && still()) record_run();
  run_s_ = 0;
  run_gyro_.setZero();
  run_accel_.setZero();
  run_mag_.setZero();
  run_n_ = run_mag_n_ = 0;
  have_run_start_ = false;
  if (filled_ > 0 || blocks_[static_cast<size_t>(head_)].n > 0) blocks_.fill(Block{});
  head_ = filled_ = 0;
}

Eigen::Vector3d BiasEstimator::window_mean() const {
  // The filling block plus the complete blocks before it, back to one window.
  Eigen::Vector3d sum = blocks_[static_cast<size_t>(head_)].gyro;
  uint64_t n = blocks_[static_cast<size_t>(head_)].n;
  for (int i = 1; i <= filled_; ++i) {
    const Block& b = blocks_[static_cast<size_t>((head_ - i + kBlocks + 1) % (kBlocks + 1))];
    sum += b.gyro;
    n += b.n;
  }
  return n ? Eigen::Vector3d(sum / static_cast<double>(n)) : Eigen::Vector3d::Zero();
}

bool BiasEstimator::SteadyRun::add(const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel,
                                   const Eigen::Vector3d* mag, double dt_s,
                                   const BiasEstimatorParams& p) {
  // Directions compared without square roots: the angle between u and v is below e when
  // (u.v)^2 >= cos^2(e) |u|^2 |v|^2 (and u.v > 0).
  auto within = [](const Eigen::Vector3d& u, const Eigen::Vector3d& v, double cos2) {
    double d = u.dot(v);
    return d > 0 && d * d >= cos2 * u.squaredNorm() * v.squaredNorm();
  };
  const double thr = p.still_gyro_rad_s;
  bool ok =
      gyro.squaredNorm() < thr * thr && near_gravity(accel, p.gravity_m_s2, p.still_accel_m_s2);
  if (ok && n > 0) {
    double inv = 1.0 / static_cast<double>(n);
    ok = (gyro - gyro_sum * inv).squaredNorm() < 0.0625 * thr * thr &&
         within(accel, accel_sum, kCos2MaxTilt) &&
         (!mag || mag_n == 0 || within(*mag, mag_sum, kCos2MaxTurn));
  }
  if (!ok) {
    if (n > 0) *this = SteadyRun{};
    return false;
  }
  gyro_sum += gyro;
  accel_sum += accel;
  ++n;
  if (mag) {
    mag_sum += *mag;
    ++mag_n;
  }
  s += dt_s;
  return true;
}

void BiasEstimator::update(const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel,
                           const Eigen::Vector3d* mag, double dt_s, bool estimate) {
  time_s_ += dt_s;
  // Still: the rate below the threshold and the specific force near g. IMPROVED, once a bias
  // is known, tests the unbiased rate against a quarter of the threshold: slow motion passing
  // through a low rate is not taken for stillness.
  Eigen::Vector3d test_rate = gyro;
  double threshold = p_.still_gyro_rad_s;
  if (p_.refine && valid_) {
    test_rate -= bias_;
    threshold *= 0.25;
  }
  bool still_sample = test_rate.squaredNorm() < threshold * threshold &&
                      near_gravity(accel, p_.gravity_m_s2, p_.still_accel_m_s2);
  if (p_.refine && valid_) {
    // The test above needs a right estimate: a bias that has drifted by more than a quarter
    // of the threshold would never be still again. A run that is still by the raw rate and
    // steady (its rate, accelerometer and magnetometer directions constant: no rotation) for
    // kSteadyRun_s is taken as still whatever the estimate says.
    if (steady_.add(gyro, accel, mag, dt_s, p_) &&
        steady_.s >= std::max(kSteadyRun_s, p_.window_s)) {
      still_sample = true;
    }
  }
  if (!still_sample) {
    end_run();
    if (drift_left_s_ > 0 && estimate) {
      // In motion the estimate follows the drift measured between the last still runs.
      bias_ += drift_ * dt_s;
      drift_left_s_ -= dt_s;
    }
    return;
  }
  run_s_ += dt_s;
  run_gyro_ += gyro;
  run_accel_ += accel;
  ++run_n_;
  if (mag) {
    run_mag_ += *mag;
    ++run_mag_n_;
  }
  // The window's blocks (SH_BIAS_AVERAGE_WINDOW only): each window_s / kBlocks long.
  if (p_.window_average) {
    Block& b = blocks_[static_cast<size_t>(head_)];
    b.gyro += gyro;
    ++b.n;
    b.s += dt_s;
    if (b.s >= p_.window_s / kBlocks) {
      head_ = (head_ + 1) % (kBlocks + 1);
      blocks_[static_cast<size_t>(head_)] = Block{};
      filled_ = std::min(filled_ + 1, kBlocks);
    }
  }

  if (!still() || !estimate) return;
  Eigen::Vector3d e =
      p_.window_average ? window_mean() : Eigen::Vector3d(run_gyro_ / static_cast<double>(run_n_));
  if (p_.refine && valid_) {
    // A run of length T counts T / (T + tau) against the estimate it started from.
    if (run_n_ == 1 || !have_run_start_) {
      run_start_bias_ = bias_;
      have_run_start_ = true;
    }
    double w = run_s_ / (run_s_ + p_.refine_tau_s);
    bias_ = run_start_bias_ + w * (e - run_start_bias_);
  } else {
    bias_ = e;
  }
  valid_ = true;
}

bool BiasEstimator::run_means(Eigen::Vector3d* accel, Eigen::Vector3d* mag, bool* has_mag) const {
  if (!still() || run_n_ == 0) return false;
  *accel = run_accel_ / static_cast<double>(run_n_);
  *has_mag = run_mag_n_ > 0;
  if (*has_mag) *mag = run_mag_ / static_cast<double>(run_mag_n_);
  return true;
}

}  // namespace steadyhand
