#include "filter/orientation_filter.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/raw_enum.hpp"
#include "filter/conventions.hpp"

namespace steadyhand {
namespace {

constexpr double kTiny = 1e-12;

double clamp01(double v) { return std::min(1.0, std::max(0.0, v)); }

Eigen::Quaterniond pure(const Eigen::Vector3d& v) { return Eigen::Quaterniond(0, v.x(), v.y(), v.z()); }

/// exp of a pure quaternion (0, v): (cos|v|, sin|v| v/|v|).
Eigen::Quaterniond exp_pure(const Eigen::Vector3d& v) {
  double n = v.norm();
  if (n < kTiny) return Eigen::Quaterniond(1, v.x(), v.y(), v.z()).normalized();
  double s = std::sin(n) / n;
  return Eigen::Quaterniond(std::cos(n), s * v.x(), s * v.y(), s * v.z());
}

void check(bool ok, const char* name, const std::string& rule) {
  if (!ok) {
    throw Error(SH_ERROR_INVALID_ARGUMENT,
                std::string("filter parameter '") + name + "' must be " + rule);
  }
}

bool finite_pos(float v) { return std::isfinite(v) && v > 0.0f; }

}  // namespace

sh_filter_params OrientationFilter::default_params() {
  sh_filter_params p{};
  p.struct_size = sizeof(sh_filter_params);
  p.mode = SH_FILTER_MODE_IMPROVED;
  p.earth_frame = SH_CONVENTION_ENU;
  p.bias_average = SH_BIAS_AVERAGE_RUN;
  p.bias_window_s = 0.25f;
  p.still_gyro_threshold_rad_s = 0.1f;
  p.still_accel_threshold_m_s2 = 0.5f;
  p.alpha_still = 0.98f;
  p.alpha_moving = 0.0f;
  p.alpha_gyro_scale_rad_s = 1.0f;
  p.alpha_accel_scale_m_s2 = 2.0f;
  p.gravity_m_s2 = 9.81f;
  p.init_timeout_s = 1.0f;
  p.improved_tilt_tau_s = 1.5f;
  p.improved_heading_tau_s = 30.0f;
  p.improved_bias_tau_s = 10.0f;
  p.improved_acc_lowpass_tau_s = 1.5f;
  p.improved_motion_bias_tau_s = 600.0f;
  p.improved_acc_reject_m_s2 = 50.0f;
  p.improved_acc_reject_max_s = 1.0f;
  p.improved_mag_norm_tolerance = 0.1f;
  p.improved_mag_dip_tolerance_rad = 0.1f;
  p.improved_mag_reject_max_s = 20.0f;
  p.improved_still_gain_boost = 1.0f;
  return p;
}

void OrientationFilter::validate(const sh_filter_params& p) {
  // The enums may hold any 32-bit value a caller put there: compared as integers.
  const int32_t mode = raw_enum(p.mode), bias_average = raw_enum(p.bias_average);
  check(mode == SH_FILTER_MODE_OFF || mode == SH_FILTER_MODE_PAPER ||
            mode == SH_FILTER_MODE_IMPROVED,
        "mode", "SH_FILTER_MODE_OFF, _PAPER or _IMPROVED");
  check(convention_is_valid(raw_enum(p.earth_frame)), "earth_frame", "a valid sh_convention");
  check(bias_average == SH_BIAS_AVERAGE_RUN || bias_average == SH_BIAS_AVERAGE_WINDOW,
        "bias_average", "SH_BIAS_AVERAGE_RUN or _WINDOW");
  check(finite_pos(p.bias_window_s) && p.bias_window_s <= 10.0f, "bias_window_s", "in (0, 10] s");
  check(finite_pos(p.still_gyro_threshold_rad_s), "still_gyro_threshold_rad_s", "> 0");
  check(finite_pos(p.still_accel_threshold_m_s2), "still_accel_threshold_m_s2", "> 0");
  check(std::isfinite(p.alpha_still) && p.alpha_still >= 0.0f && p.alpha_still <= 1.0f,
        "alpha_still", "in [0, 1]");
  check(std::isfinite(p.alpha_moving) && p.alpha_moving >= 0.0f && p.alpha_moving <= 1.0f,
        "alpha_moving", "in [0, 1]");
  check(finite_pos(p.alpha_gyro_scale_rad_s), "alpha_gyro_scale_rad_s", "> 0");
  check(finite_pos(p.alpha_accel_scale_m_s2), "alpha_accel_scale_m_s2", "> 0");
  check(finite_pos(p.gravity_m_s2), "gravity_m_s2", "> 0");
  check(std::isfinite(p.init_timeout_s) && p.init_timeout_s >= 0.0f, "init_timeout_s", ">= 0");
  check(finite_pos(p.improved_tilt_tau_s), "improved_tilt_tau_s", "> 0");
  check(finite_pos(p.improved_heading_tau_s), "improved_heading_tau_s", "> 0");
  check(finite_pos(p.improved_bias_tau_s), "improved_bias_tau_s", "> 0");
  check(finite_pos(p.improved_acc_lowpass_tau_s), "improved_acc_lowpass_tau_s", "> 0");
  check(std::isfinite(p.improved_motion_bias_tau_s) && p.improved_motion_bias_tau_s >= 0.0f,
        "improved_motion_bias_tau_s", ">= 0 (0 = off)");
  check(finite_pos(p.improved_acc_reject_m_s2), "improved_acc_reject_m_s2", "> 0");
  check(std::isfinite(p.improved_acc_reject_max_s) && p.improved_acc_reject_max_s >= 0.0f,
        "improved_acc_reject_max_s", ">= 0");
  check(finite_pos(p.improved_mag_norm_tolerance) && p.improved_mag_norm_tolerance < 1.0f,
        "improved_mag_norm_tolerance", "in (0, 1)");
  check(finite_pos(p.improved_mag_dip_tolerance_rad) && p.improved_mag_dip_tolerance_rad <= 3.2f,
        "improved_mag_dip_tolerance_rad", "in (0, pi]");
  check(std::isfinite(p.improved_mag_reject_max_s) && p.improved_mag_reject_max_s >= 0.0f,
        "improved_mag_reject_max_s", ">= 0");
  check(std::isfinite(p.improved_still_gain_boost) && p.improved_still_gain_boost >= 0.0f &&
            p.improved_still_gain_boost <= 100.0f,
        "improved_still_gain_boost", "in [0, 100]");
}

OrientationFilter::OrientationFilter(const sh_filter_params& params) {
  validate(params);
  params_ = params;
  params_.struct_size = sizeof(sh_filter_params);
}

void OrientationFilter::set_params(const sh_filter_params& params) {
  validate(params);
  if (params.mode != params_.mode) improved_ready_ = false;  // IMPROVED restarts its low-pass
  params_ = params;
  params_.struct_size = sizeof(sh_filter_params);
}

void OrientationFilter::reset() {
  sh_filter_params p = params_;
  FilterFault f = fault_;
  *this = OrientationFilter(p);
  fault_ = f;
}

Eigen::Quaterniond OrientationFilter::orientation() const {
  return orientation_from_enu(q_, params_.earth_frame);
}

// --- Equations ----------------------------------------------------------------------------

Eigen::Quaterniond OrientationFilter::integrate(const Eigen::Quaterniond& q0,
                                                const Eigen::Vector3d& w_body, double dt_s) {
  // Eq. 3: q_dot = 1/2 q0 (x) w_B.
  Eigen::Quaterniond q_dot = q0 * pure(w_body);
  q_dot.coeffs() *= 0.5;
  // Eq. 4: q_G = exp(dt * q_dot (x) q0*) (x) q0. q_dot (x) q0* is pure (1/2 w in earth frame).
  Eigen::Quaterniond r = q_dot * q0.conjugate();
  Eigen::Vector3d v = dt_s * r.vec();
  return (exp_pure(v) * q0).normalized();
}

Eigen::Vector3d OrientationFilter::predict(const Eigen::Quaterniond& q,
                                           const Eigen::Vector3d& ref_earth) {
  // Eq. 5 / 10: q* (x) ref (x) q.
  return (q.conjugate() * pure(ref_earth) * q).vec();
}

Eigen::Quaterniond OrientationFilter::correction(const Eigen::Vector3d& measured,
                                                 const Eigen::Vector3d& predicted) {
  // Eq. 7 / 12 and 8 / 13.
  Eigen::Vector3d v = measured.cross(predicted);
  double w = measured.norm() * predicted.norm() + measured.dot(predicted);
  Eigen::Quaterniond dq(w, v.x(), v.y(), v.z());
  double n = dq.norm();
  // Degenerate: a zero vector, or the two exactly opposite (no unique shortest rotation).
  if (n < 1e-9 * std::max(1.0, measured.norm() * predicted.norm())) {
    return Eigen::Quaterniond::Identity();
  }
  dq.coeffs() /= n;  // Eq. 6 / 11: H(v, w), normalised
  return dq;
}

Eigen::Quaterniond OrientationFilter::slerp(const Eigen::Quaterniond& q_gm,
                                            const Eigen::Quaterniond& q_ga, double alpha) {
  Eigen::Quaterniond ga = q_ga;
  double c = q_gm.dot(ga);  // Eq. 16
  if (c < 0) {              // q and -q are one rotation: take the shorter arc
    ga.coeffs() = -ga.coeffs();
    c = -c;
  }
  c = std::min(1.0, c);
  double omega = std::acos(c);
  double s = std::sin(omega);
  Eigen::Quaterniond out;
  if (s < 1e-9) {
    out.coeffs() = (1.0 - alpha) * q_gm.coeffs() + alpha * ga.coeffs();
  } else {  // Eq. 15
    out.coeffs() = (std::sin((1.0 - alpha) * omega) * q_gm.coeffs() +
                    std::sin(alpha * omega) * ga.coeffs()) / s;
  }
  return out.normalized();
}

Eigen::Quaterniond OrientationFilter::orientation_from_vectors(const Eigen::Vector3d& accel,
                                                               const Eigen::Vector3d* mag) {
  Eigen::Vector3d up = accel.normalized();
  Eigen::Vector3d east;
  if (mag && mag->cross(up).norm() > 1e-6 * mag->norm()) {
    east = mag->cross(up).normalized();  // m = Bh N - Bv U, so m x U = Bh E
  } else {
    Eigen::Vector3d x = Eigen::Vector3d::UnitX();
    east = x - x.dot(up) * up;
    if (east.norm() < 1e-6) east = Eigen::Vector3d::UnitY() - up.y() * up;
    east.normalize();
  }
  Eigen::Vector3d north = up.cross(east);
  Eigen::Matrix3d r;  // rows: the earth axes in sensor coordinates
  r.row(0) = east.transpose();
  r.row(1) = north.transpose();
  r.row(2) = up.transpose();
  return Eigen::Quaterniond(r).normalized();
}

// --- The per-sample pipeline ---------------------------------------------------------------

void OrientationFilter::initialise(const Eigen::Vector3d& accel, const Eigen::Vector3d* mag) {
  q_ = orientation_from_vectors(accel, mag);
  q_gyro_ = q_;
  a_int_ = Eigen::Vector3d(0, 0, accel.norm());  // A_int: gravity's specific force, ENU
  has_mag_ref_ = mag != nullptr && mag->norm() > 0;
  m_int_ = has_mag_ref_ ? Eigen::Vector3d(q_ * *mag) : Eigen::Vector3d::Zero();  // M_int
  initialised_ = true;
}

double OrientationFilter::stillness(const Eigen::Vector3d& w_b, const Eigen::Vector3d& accel) const {
  double sg = clamp01(1.0 - w_b.norm() / params_.alpha_gyro_scale_rad_s);
  double sa = clamp01(1.0 - std::abs(accel.norm() - params_.gravity_m_s2) /
                                params_.alpha_accel_scale_m_s2);
  return sg * sa;
}

void OrientationFilter::update_bias(const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel,
                                    const Eigen::Vector3d* mag, double dt_s) {
  // The still test: PAPER tests the raw rate, IMPROVED the unbiased rate (so a threshold well
  // below the bias works). Both also require |a| near g.
  Eigen::Vector3d test_rate = gyro;
  double rate_threshold = params_.still_gyro_threshold_rad_s;
  if (params_.mode == SH_FILTER_MODE_IMPROVED && bias_valid_) {
    // Once a bias is known, IMPROVED tests the unbiased rate against a quarter of the
    // threshold: slow motion passing through a low rate is not taken for stillness.
    test_rate -= bias_;
    rate_threshold *= 0.25;
  }
  bool still_sample = test_rate.norm() < rate_threshold &&
                      std::abs(accel.norm() - params_.gravity_m_s2) <
                          params_.still_accel_threshold_m_s2;
  if (!still_sample) {
    still_run_s_ = 0;
    run_gyro_sum_.setZero();
    run_accel_sum_.setZero();
    run_mag_sum_.setZero();
    run_count_ = run_mag_count_ = 0;
    window_head_ = window_size_ = 0;
    window_time_s_ = 0;
    return;
  }
  still_run_s_ += dt_s;
  run_gyro_sum_ += gyro;
  run_accel_sum_ += accel;
  ++run_count_;
  if (mag) {
    run_mag_sum_ += *mag;
    ++run_mag_count_;
  }
  // The sliding window of the last bias_window_s.
  size_t idx = (window_head_ + window_size_) % kWindowCapacity;
  if (window_size_ == kWindowCapacity) {
    window_time_s_ -= window_dt_[window_head_];
    window_head_ = (window_head_ + 1) % kWindowCapacity;
    --window_size_;
    idx = (window_head_ + window_size_) % kWindowCapacity;
  }
  window_gyro_[idx] = gyro;
  window_dt_[idx] = dt_s;
  ++window_size_;
  window_time_s_ += dt_s;
  while (window_size_ > 1 && window_time_s_ - window_dt_[window_head_] >= params_.bias_window_s) {
    window_time_s_ -= window_dt_[window_head_];
    window_head_ = (window_head_ + 1) % kWindowCapacity;
    --window_size_;
  }

  if (still_run_s_ + 1e-9 < params_.bias_window_s) return;
  if (params_.mode == SH_FILTER_MODE_OFF) return;  // OFF: no bias estimation
  Eigen::Vector3d estimate;
  if (params_.bias_average == SH_BIAS_AVERAGE_WINDOW) {
    estimate.setZero();
    for (size_t i = 0; i < window_size_; ++i) {
      estimate += window_gyro_[(window_head_ + i) % kWindowCapacity];
    }
    estimate /= static_cast<double>(window_size_);
  } else {
    estimate = run_gyro_sum_ / static_cast<double>(run_count_);
  }
  if (params_.mode == SH_FILTER_MODE_IMPROVED && bias_valid_) {
    double k = std::min(1.0, dt_s / params_.improved_bias_tau_s +
                                 1.0 / static_cast<double>(run_count_));
    bias_ += k * (estimate - bias_);
  } else {
    bias_ = estimate;
  }
  bias_valid_ = true;
}

void OrientationFilter::update(const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel,
                               const Eigen::Vector3d* mag, double dt_s) {
  ++samples_;
  elapsed_s_ += dt_s;
  update_bias(gyro, accel, mag, dt_s);
  if (!initialised_) {
    // Initialise from the mean accelerometer and magnetometer of the first still period, or
    // from the current sample once init_timeout_s has passed without one.
    if (still_run_s_ + 1e-9 >= params_.bias_window_s && run_count_ > 0) {
      Eigen::Vector3d a = run_accel_sum_ / static_cast<double>(run_count_);
      Eigen::Vector3d m;
      if (run_mag_count_ > 0) m = run_mag_sum_ / static_cast<double>(run_mag_count_);
      initialise(a, run_mag_count_ > 0 ? &m : nullptr);
    } else if (elapsed_s_ >= params_.init_timeout_s) {
      initialise(accel, mag);
    }
    return;
  }
  Eigen::Vector3d w_b = gyro;
  if (params_.mode != SH_FILTER_MODE_OFF) w_b -= bias_;  // Eq. 2
  if (params_.mode == SH_FILTER_MODE_OFF) {
    q_gyro_ = integrate(q_, w_b, dt_s);
    q_ = q_gyro_;
    dq_a_ = dq_m_ = Eigen::Quaterniond::Identity();
    alpha_ = 0;
  } else if (params_.mode == SH_FILTER_MODE_PAPER) {
    step_paper(w_b, accel, mag, dt_s);
  } else {
    step_improved(w_b, accel, mag, dt_s);
  }
}

void OrientationFilter::step_paper(const Eigen::Vector3d& w_b, const Eigen::Vector3d& accel,
                                   const Eigen::Vector3d* mag, double dt_s) {
  q_gyro_ = integrate(q_, w_b, dt_s);                              // Eqs. 3-4
  dq_a_ = correction(accel, predict(q_gyro_, a_int_));             // Eqs. 5-8
  dq_m_ = (mag && has_mag_ref_) ? correction(*mag, predict(q_gyro_, m_int_))  // Eqs. 10-13
                                : Eigen::Quaterniond::Identity();
  if (fault_ == FilterFault::NoCorrections) {
    dq_a_ = dq_m_ = Eigen::Quaterniond::Identity();
  } else if (fault_ == FilterFault::InvertedCorrection) {
    dq_a_ = dq_a_.conjugate();
    dq_m_ = dq_m_.conjugate();
  }
  Eigen::Quaterniond q_ga = q_gyro_ * dq_a_;  // Eq. 9
  Eigen::Quaterniond q_gm = q_gyro_ * dq_m_;  // Eq. 14
  double s = stillness(w_b, accel);
  alpha_ = params_.alpha_moving + (params_.alpha_still - params_.alpha_moving) * s;
  if (fault_ == FilterFault::AlphaZero) alpha_ = 0;
  if (fault_ == FilterFault::AlphaOne) alpha_ = 1;
  q_ = slerp(q_gm, q_ga, alpha_);  // Eqs. 15-16; q_OUT is q0 of the next sample
}

void OrientationFilter::improved_start(const Eigen::Vector3d& accel) {
  // Entering IMPROVED (at initialisation or by a mode switch): the low-pass starts at the
  // current specific force in the earth frame, the magnetic reference at M_int.
  acc_lp_ = q_ * accel;
  acc_rejected_s_ = mag_rejected_s_ = 0;
  double n = m_int_.norm();
  mag_ref_norm_ = mag_cand_norm_ = n;
  mag_ref_sin_dip_ = mag_cand_sin_dip_ = n > 0 ? -m_int_.z() / n : 0.0;
  mag_trusted_ = true;
  improved_time_s_ = 0;
  improved_ready_ = true;
}

void OrientationFilter::step_improved(const Eigen::Vector3d& w_b, const Eigen::Vector3d& accel,
                                      const Eigen::Vector3d* mag, double dt_s) {
  // The paper's structure with gains: gyro integration (Eqs. 3-4); a tilt correction towards
  // the accelerometer low-passed in the earth frame (linear accelerations average out), with
  // samples far from g rejected for at most improved_acc_reject_max_s; a heading-only
  // magnetic correction about the vertical, skipped while the field's norm or dip disagree
  // with the reference; both gains in 1/s, raised smoothly by stillness; and the bias
  // estimated slowly from the corrections during motion (besides the still periods).
  if (!improved_ready_) improved_start(accel);
  const auto& p = params_;
  // Eqs. 3-4 in the body-frame form q0 (x) exp(w dt / 2) (the same rotation), with sin/cos by
  // their series for the small angle of one sample (error < 1e-12 below 0.05 rad).
  {
    Eigen::Vector3d h = (0.5 * dt_s) * w_b;
    double t2 = h.squaredNorm();
    Eigen::Quaterniond e;
    if (t2 < 0.0025) {
      double c = 1.0 - t2 * (0.5 - t2 * (1.0 / 24.0 - t2 / 720.0));
      double sc = 1.0 - t2 * (1.0 / 6.0 - t2 * (1.0 / 120.0 - t2 / 5040.0));
      e = Eigen::Quaterniond(c, sc * h.x(), sc * h.y(), sc * h.z());
    } else {
      e = exp_pure(h);
    }
    q_gyro_ = (q_ * e).normalized();
  }
  // Smooth stillness in [0, 1]: 1 / (1 + x^2) per test, no threshold.
  double xg = w_b.norm() / p.alpha_gyro_scale_rad_s;
  double anorm = accel.norm();
  double xa = (anorm - p.gravity_m_s2) / p.alpha_accel_scale_m_s2;
  double s = 1.0 / ((1.0 + xg * xg) * (1.0 + xa * xa));
  alpha_ = s;
  double boost = 1.0 + p.improved_still_gain_boost * s;
  // Start-up: the time constants grow from 1 s to their values over the first seconds, so
  // an initial orientation taken in motion converges quickly.
  improved_time_s_ += dt_s;
  double ramp = 1.0 + improved_time_s_;
  double tilt_tau = std::min<double>(p.improved_tilt_tau_s, ramp);
  double heading_tau = std::min<double>(p.improved_heading_tau_s, ramp);

  // Tilt.
  Eigen::Quaterniond q = q_gyro_;
  Eigen::Vector3d a_e = q * accel;
  bool acc_ok = std::abs(anorm - p.gravity_m_s2) < p.improved_acc_reject_m_s2;
  if (!acc_ok) {
    acc_rejected_s_ += dt_s;
    if (acc_rejected_s_ > p.improved_acc_reject_max_s) acc_ok = true;  // bounded rejection
  } else {
    acc_rejected_s_ = 0;
  }
  Eigen::Vector3d corr_e = Eigen::Vector3d::Zero();  // rotation vector applied, earth frame
  if (acc_ok) acc_lp_ += std::min(1.0, dt_s / p.improved_acc_lowpass_tau_s) * (a_e - acc_lp_);
  double lp_n = acc_lp_.norm();
  dq_a_ = Eigen::Quaterniond::Identity();
  if (lp_n > kTiny && fault_ != FilterFault::NoCorrections) {
    // acc_lp x up = sin(angle) * axis of the rotation taking acc_lp to up.
    Eigen::Vector3d e(acc_lp_.y() / lp_n, -acc_lp_.x() / lp_n, 0.0);
    double gain = std::min(1.0, boost * dt_s / tilt_tau);
    if (fault_ == FilterFault::AlphaZero) gain = 0;
    if (fault_ == FilterFault::AlphaOne) gain = 1;
    if (fault_ == FilterFault::InvertedCorrection) e = -e;
    Eigen::Vector3d rv = gain * e;
    Eigen::Quaterniond r = Eigen::Quaterniond(1.0, 0.5 * rv.x(), 0.5 * rv.y(), 0.0).normalized();
    q = r * q;
    acc_lp_ = r * acc_lp_;  // the low-passed history lives in the corrected frame
    corr_e += rv;
    dq_a_ = q_gyro_.conjugate() * r * q_gyro_;
  }

  // Heading.
  dq_m_ = Eigen::Quaterniond::Identity();
  mag_trusted_ = false;
  if (mag && has_mag_ref_ && fault_ != FilterFault::NoCorrections) {
    Eigen::Vector3d m_e = q * *mag;
    double mn = m_e.norm();
    if (mn > kTiny && mag_ref_norm_ > kTiny) {
      double sin_dip = -m_e.z() / mn;
      double k_c = std::min(1.0, dt_s);  // the candidate reference: ~1 s low-pass
      mag_cand_norm_ += k_c * (mn - mag_cand_norm_);
      mag_cand_sin_dip_ += k_c * (sin_dip - mag_cand_sin_dip_);
      // Dip difference from the sines: d(sin dip) = cos(dip) d(dip), so no asin per sample.
      auto agrees = [&](double norm, double sdip) {
        double cos_dip = std::sqrt(std::max(0.0, 1.0 - sdip * sdip));
        return std::abs(mn - norm) < p.improved_mag_norm_tolerance * norm &&
               std::abs(sin_dip - sdip) < p.improved_mag_dip_tolerance_rad * std::max(cos_dip, 0.05);
      };
      bool ok = agrees(mag_ref_norm_, mag_ref_sin_dip_);
      if (ok) {
        mag_rejected_s_ = 0;
      } else {
        mag_rejected_s_ += dt_s;
        // Bounded: a field that has been steady long enough becomes the reference.
        if (mag_rejected_s_ > p.improved_mag_reject_max_s && agrees(mag_cand_norm_, mag_cand_sin_dip_)) {
          mag_ref_norm_ = mag_cand_norm_;
          mag_ref_sin_dip_ = mag_cand_sin_dip_;
          mag_rejected_s_ = 0;
          ok = true;
        }
      }
      double h = std::sqrt(m_e.x() * m_e.x() + m_e.y() * m_e.y());
      if (ok && h > 1e-6) {
        mag_trusted_ = true;
        // Heading error: angle from the measured horizontal field to the reference's.
        double err = std::atan2(m_e.x() * m_int_.y() - m_e.y() * m_int_.x(),
                                m_e.x() * m_int_.x() + m_e.y() * m_int_.y());
        if (fault_ == FilterFault::InvertedCorrection) err = -err;
        double gain = std::min(1.0, dt_s / heading_tau);
        if (fault_ == FilterFault::AlphaZero) gain = 0;
        double ang = gain * err;
        Eigen::Quaterniond r = Eigen::Quaterniond(1.0, 0, 0, 0.5 * ang).normalized();
        dq_m_ = q.conjugate() * r * q;  // the same rotation, in the sensor frame
        q = r * q;
        corr_e.z() += ang;
      }
    }
  }
  q_ = q.normalized();

  // Bias during motion: a persistent correction rate is a bias error (integral action).
  if (p.improved_motion_bias_tau_s > 0 && fault_ == FilterFault::None) {
    Eigen::Vector3d corr_s = q_.conjugate() * corr_e;  // sensor frame, rad
    bias_ -= corr_s / (p.improved_motion_bias_tau_s * boost);
  }
}

void OrientationFilter::get_state(sh_filter_state* out) const {
  sh_filter_state s{};
  s.struct_size = sizeof(sh_filter_state);
  s.flags = (initialised_ ? uint32_t{SH_FILTER_INITIALISED} : 0u) | (still() ? uint32_t{SH_FILTER_STILL} : 0u) |
            (bias_valid_ ? uint32_t{SH_FILTER_BIAS_VALID} : 0u);
  s.samples = samples_;
  s.orientation = to_sh(orientation());
  s.orientation_gyro = to_sh(orientation_from_enu(q_gyro_, params_.earth_frame));
  s.correction_gravity = to_sh(dq_a_);
  s.correction_mag = to_sh(dq_m_);
  s.gyro_bias_rad_s = to_sh(bias_);
  s.stillness_alpha = static_cast<float>(alpha_);
  s.correction_gravity_rad = static_cast<float>(rotation_angle(dq_a_));
  s.correction_mag_rad = static_cast<float>(rotation_angle(dq_m_));
  s.gravity_ref_m_s2 = to_sh(a_int_);
  s.mag_ref_uT = to_sh(m_int_);
  *out = s;
}

}  // namespace steadyhand
