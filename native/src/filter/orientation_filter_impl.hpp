// Definitions of BasicOrientationFilter (orientation_filter.hpp). Included by
// orientation_filter.cpp (the production filter) and by the tests' fault-injection build only.
#pragma once

#include <algorithm>
#include <cmath>

#include "filter/conventions.hpp"
#include "filter/orientation_filter.hpp"

namespace steadyhand {
namespace filter_detail {

constexpr double kTiny = 1e-12;

inline double clamp01(double v) { return std::min(1.0, std::max(0.0, v)); }

/// The gain of a first-order low-pass with time constant tau over dt, 1 - e^(-dt/tau): exact
/// for any rate (its series for the small x of one sample, error < x^5 / 120).
inline double lowpass_gain(double dt_s, double tau_s) {
  double x = dt_s / tau_s;
  if (x < 0.02) return x * (1.0 - x * (0.5 - x * (1.0 / 6.0 - x / 24.0)));
  return -std::expm1(-x);
}

/// atan2(y, x); by its series when |y| is small against x > 0 (the error of one sample;
/// error < 1e-11 rad below 0.1).
inline double angle_of(double y, double x) {
  if (x > 0 && std::abs(y) < 0.1 * x) {
    double r = y / x, r2 = r * r;
    return r * (1.0 - r2 * (1.0 / 3.0 - r2 * (1.0 / 5.0 - r2 * (1.0 / 7.0 - r2 / 9.0))));
  }
  return std::atan2(y, x);
}

/// q / |q| for a q within rounding of unit length, by one Newton step (no sqrt, no division;
/// the remaining error is the square of the one it had).
inline Eigen::Quaterniond renormalised(const Eigen::Quaterniond& q) {
  Eigen::Quaterniond r = q;
  r.coeffs() *= 0.5 * (3.0 - q.coeffs().squaredNorm());
  return r;
}

/// q0 (x) exp(w dt / 2), the body-frame form of Eqs. 3-4 (the same rotation), with sin/cos by
/// their series for the small angle of one sample (error < 1e-12 below 0.05 rad).
inline Eigen::Quaterniond integrate_body(const Eigen::Quaterniond& q0, const Eigen::Vector3d& w,
                                         double dt_s) {
  Eigen::Vector3d h = (0.5 * dt_s) * w;
  double t2 = h.squaredNorm();
  Eigen::Quaterniond e;
  if (t2 < 0.0025) {
    double c = 1.0 - t2 * (0.5 - t2 * (1.0 / 24.0 - t2 / 720.0));
    double sc = 1.0 - t2 * (1.0 / 6.0 - t2 * (1.0 / 120.0 - t2 / 5040.0));
    e = Eigen::Quaterniond(c, sc * h.x(), sc * h.y(), sc * h.z());
  } else {
    e = paper::exp_pure(h);
  }
  return renormalised(q0 * e);
}

/// A rotation about a unit axis by `angle` (rad); sin and cos of the half angle by their
/// series for the small angle of one correction (error < 1e-13 below 0.01 rad).
inline Eigen::Quaterniond rotation_about(const Eigen::Vector3d& unit_axis, double angle) {
  double h = 0.5 * angle, c, s;
  if (std::abs(h) < 0.005) {
    double h2 = h * h;
    c = 1.0 - h2 * (0.5 - h2 / 24.0);
    s = h * (1.0 - h2 * (1.0 / 6.0 - h2 / 120.0));
  } else {
    c = std::cos(h);
    s = std::sin(h);
  }
  return Eigen::Quaterniond(c, s * unit_axis.x(), s * unit_axis.y(), s * unit_axis.z());
}

}  // namespace filter_detail

template <bool F>
BasicOrientationFilter<F>::BasicOrientationFilter(const FilterParams& params)
    : params_(params), bias_(params.bias) {}

template <bool F>
void BasicOrientationFilter<F>::set_params(const FilterParams& params) {
  if (params.mode != params_.mode) improved_ready_ = false;  // IMPROVED restarts its low-pass
  params_ = params;
  bias_.set_params(params_.bias);
}

template <bool F>
void BasicOrientationFilter<F>::reset() {
  FilterParams p = params_;
  FilterFault f = fault_;
  *this = BasicOrientationFilter(p);
  fault_ = f;
}

template <bool F>
Eigen::Quaterniond BasicOrientationFilter<F>::orientation() const {
  return orientation_from_enu(q_, params_.earth_frame);
}

// --- The per-sample pipeline ---------------------------------------------------------------

template <bool F>
void BasicOrientationFilter<F>::initialise(const Eigen::Vector3d& accel,
                                           const Eigen::Vector3d* mag) {
  q_ = paper::orientation_from_vectors(accel, mag);
  q_gyro_ = q_;
  a_int_ = Eigen::Vector3d(0, 0, accel.norm());  // A_int: gravity's specific force, ENU
  has_mag_ref_ = mag != nullptr && mag->norm() > 0;
  m_int_ = has_mag_ref_ ? Eigen::Vector3d(q_ * *mag) : Eigen::Vector3d::Zero();  // M_int
  initialised_ = true;
}

template <bool F>
void BasicOrientationFilter<F>::update(const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel,
                                       const Eigen::Vector3d* mag, double dt_s) {
  ++samples_;
  elapsed_s_ += dt_s;
  bias_.update(gyro, accel, mag, dt_s, params_.mode != FilterMode::Off);
  if (!initialised_) {
    // Initialise from the mean accelerometer and magnetometer of the first still period, or
    // from the current sample once init_timeout_s has passed without one.
    Eigen::Vector3d a, m;
    bool has_m = false;
    if (bias_.run_means(&a, &m, &has_m)) {
      initialise(a, has_m ? &m : nullptr);
    } else if (elapsed_s_ >= params_.init_timeout_s) {
      initialise(accel, mag);
    }
    return;
  }
  Eigen::Vector3d w_b = gyro;
  if (params_.mode != FilterMode::Off) w_b -= bias_.bias();  // Eq. 2
  if (params_.mode == FilterMode::Off) {
    q_gyro_ = paper::integrate(q_, w_b, dt_s);
    q_ = q_gyro_;
    dq_a_ = dq_m_ = Eigen::Quaterniond::Identity();
    alpha_ = 0;
  } else if (params_.mode == FilterMode::Paper) {
    step_paper(w_b, accel, mag, dt_s);
  } else {
    step_improved(w_b, accel, mag, dt_s);
  }
}

template <bool F>
void BasicOrientationFilter<F>::step_paper(const Eigen::Vector3d& w_b, const Eigen::Vector3d& accel,
                                           const Eigen::Vector3d* mag, double dt_s) {
  using namespace paper;
  q_gyro_ = integrate(q_, w_b, dt_s);                                         // Eqs. 3-4
  dq_a_ = correction(accel, predict(q_gyro_, a_int_));                        // Eqs. 5-8
  dq_m_ = (mag && has_mag_ref_) ? correction(*mag, predict(q_gyro_, m_int_))  // Eqs. 10-13
                                : Eigen::Quaterniond::Identity();
  if (fault(FilterFault::NoCorrections)) {
    dq_a_ = dq_m_ = Eigen::Quaterniond::Identity();
  } else if (fault(FilterFault::InvertedCorrection)) {
    dq_a_ = dq_a_.conjugate();
    dq_m_ = dq_m_.conjugate();
  }
  Eigen::Quaterniond q_ga = q_gyro_ * dq_a_;  // Eq. 9
  Eigen::Quaterniond q_gm = q_gyro_ * dq_m_;  // Eq. 14
  double sg = filter_detail::clamp01(1.0 - w_b.norm() / params_.stillness_gyro_scale_rad_s);
  double sa = filter_detail::clamp01(1.0 - std::abs(accel.norm() - params_.gravity_m_s2) /
                                               params_.stillness_accel_scale_m_s2);
  alpha_ = params_.alpha_moving + (params_.alpha_still - params_.alpha_moving) * sg * sa;
  if (fault(FilterFault::AlphaZero)) alpha_ = 0;
  if (fault(FilterFault::AlphaOne)) alpha_ = 1;
  q_ = slerp(q_gm, q_ga, alpha_);  // Eqs. 15-16; q_OUT is q0 of the next sample
}

template <bool F>
void BasicOrientationFilter<F>::improved_start(const Eigen::Vector3d& accel) {
  // Entering IMPROVED (at initialisation or by a mode switch): I is ENU at this instant, so
  // q_ins starts at the estimate and q_corr at identity; the low-pass at the current specific
  // force; the magnetic references at M_int.
  q_ins_ = q_;
  q_corr_ = q_corr_prev_ = r_a_ = r_m_ = Eigen::Quaterniond::Identity();
  acc_lp1_ = acc_lp2_ = q_ins_ * accel;
  w_prev_ = Eigen::Vector3d::Zero();
  dt_usual_s_ = 0;
  slope_ = RateSlope();
  gap_ = PendingGap();
  shock_s_ = mag_rejected_s_ = corr_dt_s_ = 0;
  double n = m_int_.norm();
  mag_home_norm_ = mag_ref_norm_ = mag_cand_norm_ = n;
  mag_home_sin_dip_ = mag_ref_sin_dip_ = mag_cand_sin_dip_ = n > 0 ? -m_int_.z() / n : 0.0;
  mag_ref_cos_dip_ = -1;
  mag_trusted_ = true;
  improved_time_s_ = 0;
  improved_ready_ = true;
}

template <bool F>
void BasicOrientationFilter<F>::step_improved(const Eigen::Vector3d& w_b,
                                              const Eigen::Vector3d& accel,
                                              const Eigen::Vector3d* mag, double dt_s) {
  // The paper's structure, arranged so no correction can feed back into what it measures
  // (docs/filter.md "IMPROVED"): the gyro is integrated alone (q_ins, Eqs. 3-4); every
  // accelerometer sample is low-passed in q_ins's frame I; q_corr is pulled towards the
  // rotation that makes that low-pass vertical (tilt), and about the vertical towards
  // magnetic north (heading); q = q_corr (x) q_ins. The bias is estimated in still periods
  // and, slowly, from the corrections during motion.
  if (!improved_ready_) improved_start(accel);
  const auto& p = params_;
  // A gap in the samples (a step far above the usual one): the trapezoid of its two ends
  // stands in for the rotation inside it until the samples after it give the rate's slope
  // there; then the gap is re-integrated along the cubic matching the rate and its slope at
  // both ends, and q_ins takes the difference (docs/filter.md "Sample gaps").
  bool gap = dt_usual_s_ > 0 && dt_s > 4.0 * dt_usual_s_;
  dt_usual_s_ = dt_usual_s_ > 0
                    ? dt_usual_s_ + 0.01 * (std::min(dt_s, 2.0 * dt_usual_s_) - dt_usual_s_)
                    : dt_s;
  // The gyro samples the rate at the sample instants: the rotation over the step is the
  // trapezoid of the last two (the rectangle of the newest alone lags by half a step, an
  // error that rectifies with linear acceleration in the same rhythm, as in shaking).
  Eigen::Quaterniond q_before = q_ins_;
  q_ins_ = filter_detail::integrate_body(q_ins_, 0.5 * (w_prev_ + w_b), dt_s);
  if (gap) {
    improved_time_s_ = 0;
    gap_.active = slope_.valid();
    if (gap_.active) {
      gap_.q_before = q_before;
      gap_.trapezoid = q_before.conjugate() * q_ins_;
      gap_.w0 = w_prev_;
      gap_.m0 = slope_.slope_latest();
      gap_.w1 = w_b;
      gap_.gap_s = dt_s;
    }
    slope_.restart(w_b);
  } else {
    slope_.add(w_b, dt_s);
    if (gap_.active && slope_.valid()) {
      Eigen::Quaterniond h =
          hermite_gap_rotation(gap_.w0, gap_.m0, gap_.w1, slope_.slope_oldest(), gap_.gap_s);
      Eigen::Quaterniond c =
          gap_.q_before * h * gap_.trapezoid.conjugate() * gap_.q_before.conjugate();
      q_ins_ = filter_detail::renormalised(c * q_ins_);
      gap_.active = false;
    }
  }
  w_prev_ = w_b;
  q_corr_prev_ = q_corr_;  // q_corr_prev_ (x) q_ins_: this sample's prediction (read lazily)

  // Every accelerometer sample enters the low-pass, shocks included: the mean of the linear
  // acceleration over any span is the change of velocity over it divided by its length, so it
  // averages out only if no sample is left out (docs/filter.md "The divergence"). Two
  // first-order stages of tau/2: a ripple at f is attenuated by (pi f tau)^2, not 2 pi f tau.
  double k_lp = filter_detail::lowpass_gain(dt_s, 0.5 * p.acc_lowpass_tau_s);
  acc_lp1_ += k_lp * (q_ins_ * accel - acc_lp1_);
  acc_lp2_ += k_lp * (acc_lp1_ - acc_lp2_);
  // A shock (| |a| - g | above shock_m_s2, compared squared) holds the correction, never the
  // low-pass, for at most shock_hold_max_s.
  double a2 = accel.squaredNorm();
  double hi = p.gravity_m_s2 + p.shock_m_s2, lo = p.gravity_m_s2 - p.shock_m_s2;
  bool shock = a2 > hi * hi || (lo > 0 && a2 < lo * lo);
  shock_s_ = shock ? shock_s_ + dt_s : 0.0;

  // The corrections act over seconds (tilt_tau_s, heading_tau_s): they run every
  // kCorrectionPeriod_s of samples, on the time since the last, not on every sample (the
  // integration and the low-pass do). At 100 Hz and below that is every sample.
  corr_dt_s_ += dt_s;
  improved_time_s_ += dt_s;
  if (corr_dt_s_ + 1e-9 < kCorrectionPeriod_s) {
    r_a_ = r_m_ = Eigen::Quaterniond::Identity();
    q_ = q_corr_ * q_ins_;
    return;
  }
  double dt_c = corr_dt_s_;
  corr_dt_s_ = 0;

  // Smooth stillness in [0, 1]: 1 / (1 + x^2) per test, no threshold.
  double anorm = std::sqrt(a2);
  double xg2 = w_b.squaredNorm() / (p.stillness_gyro_scale_rad_s * p.stillness_gyro_scale_rad_s);
  double xa = (anorm - p.gravity_m_s2) / p.stillness_accel_scale_m_s2;
  double st = 1.0 / ((1.0 + xg2) * (1.0 + xa * xa));
  alpha_ = st;
  // Start-up: the time constants grow from 1 s to their values over the first seconds, so
  // an initial orientation taken in motion converges quickly.
  double ramp = 1.0 + improved_time_s_;

  r_a_ = improved_tilt(accel, dt_c, st, shock, std::min<double>(p.tilt_tau_s, ramp));
  Eigen::Quaterniond corr_tilted = r_a_ * q_corr_;  // q after the tilt: corr_tilted (x) q_ins
  r_m_ = improved_heading(mag, dt_c, std::min<double>(p.heading_tau_s, ramp), corr_tilted);
  q_corr_ = filter_detail::renormalised(r_m_ * corr_tilted);
  q_ = q_corr_ * q_ins_;  // both unit: no renormalisation needed for a product read out

  // Bias during motion: a correction that persists is a bias error (integral action). The
  // correction this step, as a rotation vector (small: twice the vector part), in the
  // sensor frame.
  if (p.motion_bias_tau_s > 0 && !fault(FilterFault::NoCorrections) &&
      !fault(FilterFault::InvertedCorrection) && !fault(FilterFault::AlphaZero) &&
      !fault(FilterFault::AlphaOne)) {
    Eigen::Vector3d rv_e = 2.0 * (r_a_.vec() + r_m_.vec());
    double boost = 1.0 + p.still_gain_boost * st;
    bias_.adjust(-(q_.conjugate() * rv_e) / (p.motion_bias_tau_s * boost));
  }
}

template <bool F>
Eigen::Quaterniond BasicOrientationFilter<F>::improved_tilt(const Eigen::Vector3d& accel,
                                                            double dt_s, double stillness,
                                                            bool shock, double tilt_tau) {
  const auto& p = params_;
  const Eigen::Quaterniond none = Eigen::Quaterniond::Identity();
  if (fault(FilterFault::NoCorrections)) return none;
  if (shock && shock_s_ <= p.shock_hold_max_s) return none;
  Eigen::Vector3d v = q_corr_ * acc_lp2_;  // the low-pass seen in ENU
  // The broken "alpha stuck at 1": the paper's full gravity correction, each sample snapped
  // to the raw accelerometer.
  if (fault(FilterFault::AlphaOne)) v = q_corr_ * (q_ins_ * accel);
  double h = std::sqrt(v.x() * v.x() + v.y() * v.y());
  if (h < filter_detail::kTiny) return none;
  Eigen::Vector3d axis(v.y() / h, -v.x() / h, 0.0);  // v x up: the rotation taking v to up
  double error = filter_detail::angle_of(h, v.z());  // angle from up, [0, pi]
  double boost = 1.0 + p.still_gain_boost * stillness;
  double gain = filter_detail::lowpass_gain(dt_s * boost, tilt_tau);
  if (fault(FilterFault::AlphaZero)) gain = 0;
  if (fault(FilterFault::AlphaOne)) gain = 1;
  if (fault(FilterFault::InvertedCorrection)) axis = -axis;
  return filter_detail::rotation_about(axis, gain * error);
}

template <bool F>
Eigen::Quaterniond BasicOrientationFilter<F>::improved_heading(
    const Eigen::Vector3d* mag, double dt_s, double heading_tau,
    const Eigen::Quaterniond& corr_tilted) {
  const auto& p = params_;
  const Eigen::Quaterniond none = Eigen::Quaterniond::Identity();
  mag_trusted_ = false;
  if (!mag || !has_mag_ref_ || fault(FilterFault::NoCorrections)) return none;
  Eigen::Vector3d m_e = corr_tilted * (q_ins_ * *mag);  // the field in ENU after the tilt
  double mn = m_e.norm();
  if (mn < filter_detail::kTiny || mag_ref_norm_ < filter_detail::kTiny) return none;
  double sin_dip = -m_e.z() / mn;
  double k_c = std::min(1.0, dt_s);  // the candidate reference: ~1 s low-pass
  mag_cand_norm_ += k_c * (mn - mag_cand_norm_);
  mag_cand_sin_dip_ += k_c * (sin_dip - mag_cand_sin_dip_);
  // Dip difference from the sines: d(sin dip) = cos(dip) d(dip), so no asin per sample.
  auto cos_dip_of = [](double sdip) {
    return std::max(std::sqrt(std::max(0.0, 1.0 - sdip * sdip)), 0.05);
  };
  auto agrees_with_cos = [&](double norm, double sdip, double cos_dip) {
    return std::abs(mn - norm) < p.mag_norm_tolerance * norm &&
           std::abs(sin_dip - sdip) < p.mag_dip_tolerance_rad * cos_dip;
  };
  auto agrees = [&](double norm, double sdip) {
    return agrees_with_cos(norm, sdip, cos_dip_of(sdip));
  };
  // The trusted field's cos(dip) is kept (it changes only with the reference).
  if (mag_ref_cos_dip_ < 0) mag_ref_cos_dip_ = cos_dip_of(mag_ref_sin_dip_);
  bool ok = agrees_with_cos(mag_ref_norm_, mag_ref_sin_dip_, mag_ref_cos_dip_);
  bool home = mag_ref_norm_ == mag_home_norm_ && mag_ref_sin_dip_ == mag_home_sin_dip_;
  if (!ok && !home && agrees(mag_home_norm_, mag_home_sin_dip_)) {
    // Back in the field of the start (the disturbance went away): trusted at once.
    mag_ref_norm_ = mag_home_norm_;
    mag_ref_sin_dip_ = mag_home_sin_dip_;
    mag_ref_cos_dip_ = -1;
    ok = home = true;
  }
  if (ok) {
    mag_rejected_s_ = 0;
  } else {
    mag_rejected_s_ += dt_s;
    // Bounded: a field that has been steady long enough becomes the reference.
    if (mag_rejected_s_ > p.mag_adopt_after_s && agrees(mag_cand_norm_, mag_cand_sin_dip_)) {
      mag_ref_norm_ = mag_cand_norm_;
      mag_ref_sin_dip_ = mag_cand_sin_dip_;
      mag_ref_cos_dip_ = -1;
      mag_rejected_s_ = 0;
      ok = true;
      home = false;
    }
  }
  double h2 = m_e.x() * m_e.x() + m_e.y() * m_e.y();
  if (!ok || h2 < 1e-12) return none;
  mag_trusted_ = true;
  // Heading error: angle from the measured horizontal field to the reference's.
  double err = filter_detail::angle_of(m_e.x() * m_int_.y() - m_e.y() * m_int_.x(),
                                       m_e.x() * m_int_.x() + m_e.y() * m_int_.y());
  if (fault(FilterFault::InvertedCorrection)) err = -err;
  // A field other than the start's (adopted after a long steady disturbance) may be a local
  // offset, an iron desk: it corrects heading at a quarter of the rate.
  double gain = filter_detail::lowpass_gain(dt_s, home ? heading_tau : 4.0 * heading_tau);
  if (fault(FilterFault::AlphaZero)) gain = 0;
  return filter_detail::rotation_about(Eigen::Vector3d::UnitZ(), gain * err);
}

template <bool F>
void BasicOrientationFilter<F>::get_state(sh_filter_state* out) const {
  sh_filter_state s{};
  s.struct_size = sizeof(sh_filter_state);
  s.flags = (initialised_ ? uint32_t{SH_FILTER_INITIALISED} : 0u) |
            (still() ? uint32_t{SH_FILTER_STILL} : 0u) |
            (bias_valid() ? uint32_t{SH_FILTER_BIAS_VALID} : 0u);
  s.samples = samples_;
  s.orientation = to_sh(orientation());
  s.orientation_gyro = to_sh(orientation_from_enu(gyro_orientation_enu(), params_.earth_frame));
  s.correction_gravity = to_sh(correction_gravity());
  s.correction_mag = to_sh(correction_mag());
  s.gyro_bias_rad_s = to_sh(bias());
  s.stillness_alpha = static_cast<float>(alpha_);
  s.correction_gravity_rad = static_cast<float>(correction_gravity_rad());
  s.correction_mag_rad = static_cast<float>(correction_mag_rad());
  s.gravity_ref_m_s2 = to_sh(a_int_);
  s.mag_ref_uT = to_sh(m_int_);
  *out = s;
}

}  // namespace steadyhand
