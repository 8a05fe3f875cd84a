#include "drivers/sim/glove_model.hpp"

#include <algorithm>
#include <cmath>

namespace steadyhand::sim {
namespace {

using Eigen::AngleAxisd;
using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kDeg = M_PI / 180.0;
constexpr double kLeadIn_s = 2.0;  // every script starts still (filter initialisation)

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

/// Activity envelope: 0 during the lead-in, then bouts of `active_s` motion separated by
/// `pause_s` of stillness, with 0.5 s smooth ramps.
double envelope(double t, double active_s, double pause_s) {
  if (t < kLeadIn_s) return 0.0;
  double period = active_s + pause_s;
  double u = std::fmod(t - kLeadIn_s, period);
  double ramp = 0.5;
  if (u < ramp) return smoothstep(u / ramp);
  if (u < active_s - ramp) return 1.0;
  if (u < active_s) return smoothstep((active_s - u) / ramp);
  return 0.0;
}

Quaterniond euler_xyz(double roll, double pitch, double yaw) {
  return Quaterniond(AngleAxisd(yaw, Vector3d::UnitZ()) * AngleAxisd(pitch, Vector3d::UnitY()) *
                     AngleAxisd(roll, Vector3d::UnitX()));
}

/// Rest: palm frame (x right, y back of hand, z toward the wrist) with the hand flat and the
/// fingers pointing north: x -> east, y -> up, z -> south.
Quaterniond rest_palm_to_enu() {
  Eigen::Matrix3d r;
  r.col(0) = Vector3d(1, 0, 0);
  r.col(1) = Vector3d(0, 0, 1);
  r.col(2) = Vector3d(0, -1, 0);
  return Quaterniond(r);
}

/// Flexion rotates a finger segment about its -x axis (the tip curls toward the palm).
Quaterniond flex(double angle_rad) {
  return Quaterniond(AngleAxisd(-angle_rad, Vector3d::UnitX()));
}

/// Min-jerk blend 0 -> 1 over [0, 1].
double minjerk(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * (10.0 - 15.0 * x + 6.0 * x * x);
}

/// A finger flex pulse of `len` seconds starting at `t0`, 0..1.
double flex_pulse(double t, double t0, double len) {
  double x = (t - t0) / len;
  if (x <= 0.0 || x >= 1.0) return 0.0;
  return 0.5 * (1.0 - std::cos(2.0 * M_PI * x));
}

}  // namespace

Vector3d tracking_from_enu(const Vector3d& enu) { return Vector3d(enu.x(), enu.z(), -enu.y()); }
Vector3d enu_from_tracking(const Vector3d& t) { return Vector3d(t.x(), -t.z(), t.y()); }

GloveModel::GloveModel(GloveModel&&) noexcept = default;
GloveModel& GloveModel::operator=(GloveModel&&) noexcept = default;
GloveModel::~GloveModel() = default;

double GloveModel::stress_end_s() const { return stress_ ? stress_->end_s() : 0.0; }

GloveModel::GloveModel(const GloveConfig& config) : config_(config), rng_(config.seed) {
  if (static_cast<int>(config_.motion) >= static_cast<int>(Motion::Shake)) {
    stress_ =
        std::make_unique<StressScript>(static_cast<StressMotion>(static_cast<int>(config_.motion) -
                                                                 static_cast<int>(Motion::Shake)),
                                       config_.seed);
  }
  if (config_.motion != Motion::CubeTask) return;
  // The simulated participant of docs/cube-task.md: at home (the task's origin) until 3 s,
  // then trial after trial: flex at home (the blue start cube), then reach each red cube in
  // turn (front, left, right, up, down, 0.25 m from home in the output frame), hold still in
  // it and flex; after the last one, back home. Reaction, movement and settle times vary with
  // the seed like a person's; movement time grows with the distance (Fitts-like).
  std::mt19937_64 rng(config_.seed * 0x9E3779B97F4A7C15ull + 7);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto between = [&](double lo, double hi) { return lo + (hi - lo) * u01(rng); };
  const Vector3d targets[5] = {Vector3d(0, 0, -0.25), Vector3d(-0.25, 0, 0), Vector3d(0.25, 0, 0),
                               Vector3d(0, 0.25, 0), Vector3d(0, -0.25, 0)};
  double t = 3.0;
  Vector3d at = Vector3d::Zero();
  auto hold = [&](double len) {
    participant_.push_back({t, t + len, at, at, false});
    t += len;
  };
  auto flex_here = [&]() {
    double len = between(0.6, 0.9);
    participant_.push_back({t, t + len, at, at, true});
    t += len;
  };
  auto move_to = [&](const Vector3d& to) {
    double len = (0.7 + 2.4 * (to - at).norm()) * between(0.85, 1.3);
    participant_.push_back({t, t + len, at, to, false});
    t += len;
    at = to;
  };
  for (int trial = 0; trial < 100; ++trial) {
    hold(between(0.3, 0.8));  // reaction: sees the blue cube
    flex_here();              // acquires it
    for (const Vector3d& target : targets) {
      hold(between(0.25, 0.7));  // reaction: sees the red cube
      move_to(target);
      hold(between(0.15, 0.45));  // settles inside the cube
      flex_here();
    }
    hold(between(0.2, 0.5));
    move_to(Vector3d::Zero());  // back to the start cube
  }
  participant_period_s_ = t - 3.0;
}

void GloveModel::participant_at(double t, Vector3d* disp, double* flex_amount) const {
  *disp = Vector3d::Zero();
  *flex_amount = 0.0;
  if (participant_.empty() || t < participant_.front().t0_s) return;
  double tt =
      participant_.front().t0_s + std::fmod(t - participant_.front().t0_s, participant_period_s_);
  // Phases are sorted and contiguous: binary search for the one containing tt.
  auto it = std::upper_bound(participant_.begin(), participant_.end(), tt,
                             [](double v, const ParticipantPhase& p) { return v < p.t0_s; });
  const ParticipantPhase& p = *(it == participant_.begin() ? it : it - 1);
  double x = (tt - p.t0_s) / (p.t1_s - p.t0_s);
  *disp = p.from_m + minjerk(x) * (p.to_m - p.from_m);
  if (p.flex) *flex_amount = flex_pulse(tt, p.t0_s, p.t1_s - p.t0_s);
}

Vector3d GloveModel::earth_field_enu() const {
  double dip = config_.dip_deg * kDeg;
  return Vector3d(0.0, config_.field_uT * std::cos(dip), -config_.field_uT * std::sin(dip));
}

GloveModel::Kinematics GloveModel::kinematics_at(double t) const {
  Kinematics k;
  Quaterniond base =
      Quaterniond(AngleAxisd(config_.heading_deg * kDeg, Vector3d::UnitZ())) * rest_palm_to_enu();
  Vector3d rest = enu_from_tracking(config_.wrist_rest_m);
  Quaterniond motion = Quaterniond::Identity();
  Vector3d disp = Vector3d::Zero();
  double tm = std::max(0.0, t - kLeadIn_s);
  const double w = 2.0 * M_PI;
  switch (config_.motion) {
    case Motion::Static: break;
    case Motion::SlowRotation: {
      double e = envelope(t, 20.0, 3.0);
      motion = euler_xyz(e * 40 * kDeg * std::sin(w * 0.08 * tm),
                         e * 30 * kDeg * std::sin(w * 0.11 * tm + 1.0),
                         e * 60 * kDeg * std::sin(w * 0.05 * tm + 2.0));
      break;
    }
    case Motion::FastRotation: {
      double e = envelope(t, 8.0, 2.0);
      motion = euler_xyz(e * 60 * kDeg * std::sin(w * 0.5 * tm),
                         e * 45 * kDeg * std::sin(w * 0.37 * tm + 1.0),
                         e * 90 * kDeg * std::sin(w * 0.3 * tm + 2.0));
      break;
    }
    case Motion::FastMotion: {
      double e = envelope(t, 8.0, 2.0);
      motion = euler_xyz(e * 45 * kDeg * std::sin(w * 0.3 * tm),
                         e * 35 * kDeg * std::sin(w * 0.23 * tm + 1.0),
                         e * 50 * kDeg * std::sin(w * 0.17 * tm + 2.0));
      disp = e * Vector3d(0.20 * std::sin(w * 1.0 * tm), 0.15 * std::sin(w * 0.8 * tm + 0.5),
                          0.12 * std::sin(w * 1.3 * tm + 1.0));
      break;
    }
    case Motion::Flex: {
      double e = envelope(t, 1e9, 0.0);
      double f = e * 0.5 * (1.0 - std::cos(w * 0.25 * tm));
      k.mcp_rad = 1.0 * f;
      k.pip_rad = 1.3 * f;
      break;
    }
    case Motion::Reach: {
      // Home, then each cube (front, left, right, up, down at 0.25 m) in turn: 1.2 s out,
      // a 0.9 s flex at the cube, 1.2 s back, 0.7 s at home.
      static const Vector3d cubes_enu[5] = {Vector3d(0, 0.25, 0), Vector3d(-0.25, 0, 0),
                                            Vector3d(0.25, 0, 0), Vector3d(0, 0, 0.25),
                                            Vector3d(0, 0, -0.25)};
      const double cycle = 4.0;
      int i = static_cast<int>(tm / cycle) % 5;
      double u = std::fmod(tm, cycle);
      Vector3d target = cubes_enu[i];
      double reach = 0.0;
      if (t >= kLeadIn_s) {
        if (u < 1.2)
          reach = minjerk(u / 1.2);
        else if (u < 2.1)
          reach = 1.0;
        else if (u < 3.3)
          reach = 1.0 - minjerk((u - 2.1) / 1.2);
      }
      disp = reach * target;
      double f = t >= kLeadIn_s ? flex_pulse(u, 1.2, 0.9) : 0.0;
      k.mcp_rad = 1.1 * f;
      k.pip_rad = 1.4 * f;
      // Point the hand a little toward the target.
      motion = euler_xyz(reach *
                             (target.z() > 0   ? 20
                              : target.z() < 0 ? -20
                                               : 0) *
                             kDeg,
                         0.0,
                         reach *
                             (target.x() < 0   ? 25
                              : target.x() > 0 ? -25
                                               : 0) *
                             kDeg);
      break;
    }
    case Motion::Demo: {
      double e = envelope(t, 1e9, 0.0);
      motion = euler_xyz(e * 25 * kDeg * std::sin(w * 0.15 * tm),
                         e * 15 * kDeg * std::sin(w * 0.11 * tm + 1.0),
                         e * 35 * kDeg * std::sin(w * 0.07 * tm + 2.0));
      disp = e * Vector3d(0.08 * std::sin(w * 0.13 * tm), 0.05 * std::sin(w * 0.09 * tm),
                          0.04 * std::sin(w * 0.17 * tm));
      double f = 0;
      for (int n = 0; n < 3; ++n) f = std::max(f, flex_pulse(std::fmod(tm, 6.0), 2.0, 1.5));
      k.mcp_rad = e * 0.9 * f;
      k.pip_rad = e * 1.3 * f;
      break;
    }
    case Motion::CubeTask: {
      Vector3d disp_tracking;
      double f = 0;
      participant_at(t, &disp_tracking, &f);
      disp = enu_from_tracking(disp_tracking);
      k.mcp_rad = 1.1 * f;
      k.pip_rad = 1.4 * f;
      break;
    }
    case Motion::Shake:
    case Motion::Impacts:
    case Motion::Spin:
    case Motion::FastTranslation: stress_->at(t, &motion, &disp); break;
  }
  if (!config_.index_flexes) {
    k.mcp_rad = 0.0;
    k.pip_rad = 0.0;
  }
  k.hand_enu = (motion * base).normalized();
  k.wrist_enu_m = rest + disp;
  return k;
}

std::array<Quaterniond, kImuCount> GloveModel::orientations(const Kinematics& k) const {
  Quaterniond prox = k.hand_enu * flex(k.mcp_rad);
  Quaterniond inter = prox * flex(k.pip_rad);
  return {k.hand_enu, prox.normalized(), inter.normalized()};
}

std::array<Vector3d, kImuCount> GloveModel::sensor_positions(const Kinematics& k) const {
  auto q = orientations(k);
  double side = config_.hand == SH_HAND_RIGHT ? -1.0 : 1.0;  // index is toward the thumb
  Vector3d knuckle = k.wrist_enu_m + k.hand_enu * Vector3d(side * 0.025, 0.0, -0.09);
  Vector3d pip = knuckle + q[1] * Vector3d(0, 0, -0.04);
  return {k.wrist_enu_m + k.hand_enu * Vector3d(0.0, 0.015, -0.05),
          knuckle + q[1] * Vector3d(0, 0.008, -0.02), pip + q[2] * Vector3d(0, 0.007, -0.012)};
}

Vector3d GloveModel::field_enu_at(double t, const Vector3d& where_enu) const {
  Vector3d b = earth_field_enu();
  if (config_.mag_disturbance) {
    double x = (t - config_.disturbance_t0_s) / config_.disturbance_duration_s;
    if (x > 0.0 && x < 1.0) {
      double env = std::sin(M_PI * x);
      env *= env;
      Vector3d dir = Vector3d(0.6, -0.3, 0.74).normalized();
      b += env * config_.disturbance_uT * dir;
    }
  }
  if (config_.desk_offset_uT.squaredNorm() > 0) {
    double u = t - config_.desk_t0_s;
    double env = std::min(smoothstep(u / 1.0), smoothstep((config_.desk_duration_s - u) / 1.0));
    b += env * config_.desk_offset_uT;
  }
  if (config_.magnet_distance_m > 0) {
    // The magnet comes along a fixed line towards the palm IMU's rest position: from 0.5 m to
    // magnet_distance_m in 3 s, held 5 s, away in 3 s. A dipole along its path's direction.
    double u = t - config_.magnet_t0_s;
    double x = u < 3.0 ? smoothstep(u / 3.0) : u < 8.0 ? 1.0 : smoothstep((11.0 - u) / 3.0);
    if (u > 0.0 && u < 11.0) {
      const Vector3d dir = Vector3d(0.3, -0.5, 0.81).normalized();
      Vector3d palm_rest = enu_from_tracking(config_.wrist_rest_m) +
                           rest_palm_to_enu() * Vector3d(0.0, 0.015, -0.05);
      double dist = 0.5 + x * (config_.magnet_distance_m - 0.5);
      Vector3d r = where_enu - (palm_rest + dist * dir);
      double rn = std::max(r.norm(), 0.005);
      Vector3d rh = r / rn;
      const double k_uT_m3 = 2.4e-3;  // 600 uT at 2 cm on the axis: 2 k / r^3
      Vector3d m_hat = -dir;          // the magnet's moment points at the hand
      b += k_uT_m3 * (3.0 * m_hat.dot(rh) * rh - m_hat) / (rn * rn * rn);
    }
  }
  return b;
}

Quaterniond GloveModel::mounting(int imu) const {
  static const Vector3d axes[kImuCount] = {Vector3d(1, 2, 0.5).normalized(),
                                           Vector3d(-0.5, 1, 2).normalized(),
                                           Vector3d(2, -1, 1).normalized()};
  return Quaterniond(Eigen::AngleAxisd(config_.mount_error_deg * kDeg, axes[imu]));
}

GloveTruth GloveModel::truth_at(double t) const {
  GloveTruth out;
  out.t_s = t;
  Kinematics k = kinematics_at(t);
  auto q = orientations(k);
  auto p = sensor_positions(k);
  // Angular velocity in the body frame by a central difference of the orientation.
  const double h = 1e-4;
  Kinematics k_minus = kinematics_at(std::max(0.0, t - h));
  Kinematics k_plus = kinematics_at(t + h);
  auto q_minus = orientations(k_minus);
  auto q_plus = orientations(k_plus);
  double span = (t + h) - std::max(0.0, t - h);
  // Specific force by a second difference of each sensor's position.
  const double h2 = 1e-3;
  double t0 = std::max(t, h2);
  auto p_minus = sensor_positions(kinematics_at(t0 - h2));
  auto p_mid = sensor_positions(kinematics_at(t0));
  auto p_plus = sensor_positions(kinematics_at(t0 + h2));
  const Vector3d g_up(0, 0, config_.gravity_m_s2);
  for (int i = 0; i < kImuCount; ++i) {
    // v_sensor = m v_segment m*, so sensor -> ENU is segment -> ENU times m*.
    Quaterniond m = mounting(i);
    q[i] = q[i] * m.conjugate();
    q_minus[i] = q_minus[i] * m.conjugate();
    q_plus[i] = q_plus[i] * m.conjugate();
    out.segment_to_enu[i] = q[i] * m;
    out.sensor_to_enu[i] = q[i];
    Quaterniond d = q_minus[i].conjugate() * q_plus[i];
    if (d.w() < 0) d.coeffs() = -d.coeffs();
    Eigen::AngleAxisd aa(d);
    out.rate_body_rad_s[i] = aa.axis() * aa.angle() / span;
    Vector3d acc = (p_plus[i] - 2.0 * p_mid[i] + p_minus[i]) / (h2 * h2);
    out.specific_force_body_m_s2[i] = q[i].conjugate() * (acc + g_up);
    out.field_body_uT[i] = q[i].conjugate() * field_enu_at(t, p[i]);
  }
  out.wrist_tracking_m = tracking_from_enu(k.wrist_enu_m);
  out.index_flexion_rad = k.mcp_rad + k.pip_rad;
  return out;
}

std::array<GloveReading, kImuCount> GloveModel::measure_all(const GloveTruth& truth) {
  std::array<GloveReading, kImuCount> out;
  auto noise = [this](double sigma) {
    return Vector3d(sigma * normal_(rng_), sigma * normal_(rng_), sigma * normal_(rng_));
  };
  for (int i = 0; i < kImuCount; ++i) {
    out[i].gyro_rad_s = (1.0 + config_.gyro_scale_error) * truth.rate_body_rad_s[i] +
                        gyro_bias_at(i, truth.t_s) + noise(config_.gyro_noise_rad_s);
    out[i].accel_m_s2 = truth.specific_force_body_m_s2[i] + noise(config_.accel_noise_m_s2);
    if (config_.accel_clip_m_s2 > 0) {
      out[i].accel_m_s2 =
          out[i].accel_m_s2.cwiseMax(-config_.accel_clip_m_s2).cwiseMin(config_.accel_clip_m_s2);
    }
    out[i].mag_uT = truth.field_body_uT[i] + noise(config_.mag_noise_uT);
  }
  return out;
}

Vector3d GloveModel::gyro_bias_at(int imu, double t) const {
  Vector3d b = config_.gyro_bias_rad_s[static_cast<size_t>(imu)];
  if (config_.gyro_bias_drift_rad_s > 0) {
    static const Vector3d axes[kImuCount] = {Vector3d(0.3, 0.9, -0.3).normalized(),
                                             Vector3d(-0.7, 0.2, 0.7).normalized(),
                                             Vector3d(0.5, -0.5, 0.7).normalized()};
    double w = 2.0 * M_PI / config_.gyro_bias_drift_period_s;
    b += config_.gyro_bias_drift_rad_s * std::sin(w * t + 0.9 * imu) * axes[imu];
  }
  return b;
}

GloveReading GloveModel::measure(int imu, double t_s) {
  GloveTruth truth = truth_at(t_s);
  auto all = measure_all(truth);
  return all[static_cast<size_t>(std::clamp(imu, 0, kImuCount - 1))];
}

}  // namespace steadyhand::sim
