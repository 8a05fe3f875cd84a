#include "drivers/sim/glove_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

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

constexpr double kReachCycle_s = 4.0;  // motion=reach: one cube every 4 s

// The simulated hand's anatomy (docs/simulator.md "The simulated hand"), metres in the palm
// frame (x right, y out of the back of the hand, z toward the wrist).
struct Bone {
  double length_m;         // joint to joint
  double sensor_along_m;   // its IMU's distance from the bone's base
  double sensor_height_m;  // ... and above the bone (on the back of the finger)
};
struct FingerBones {
  double base_x_m, base_y_m, base_z_m;  // the first joint from the wrist (x toward the thumb)
  Bone bones[3];                        // proximal, intermediate, distal (thumb: metacarpal,
                                        // proximal, distal)
};
// Index, middle, ring, little: MCP joints across the knuckles, the skeleton's default phalanx
// lengths (docs/skeleton.md); the thumb from its CMC joint near the wrist.
constexpr FingerBones kFingerBones[4] = {
    {0.025, 0.0, -0.090, {{0.040, 0.020, 0.008}, {0.024, 0.012, 0.007}, {0.020, 0.010, 0.006}}},
    {0.006, 0.0, -0.092, {{0.044, 0.022, 0.008}, {0.028, 0.014, 0.007}, {0.021, 0.010, 0.006}}},
    {-0.012, 0.0, -0.087, {{0.041, 0.020, 0.008}, {0.027, 0.013, 0.007}, {0.021, 0.010, 0.006}}},
    {-0.028, 0.0, -0.079, {{0.032, 0.016, 0.007}, {0.019, 0.010, 0.006}, {0.019, 0.009, 0.005}}},
};
constexpr FingerBones kThumbBones = {
    0.024, -0.010, -0.020, {{0.046, 0.023, 0.008}, {0.032, 0.016, 0.007}, {0.027, 0.012, 0.006}}};
constexpr int kThumbFirstImu = 13;  // kImuSegments: thumb metacarpal, proximal, distal

// How each finger follows the motion's index flexion: a lag, gains on MCP and PIP, and the
// phase of its DIP's own wobble. The index is the motion's own (no lag, gains 1).
struct FingerStyle {
  double lag_s, mcp_gain, pip_gain, dip_phase_rad;
};
constexpr FingerStyle kFingerStyles[4] = {
    {0.0, 1.0, 1.0, 0.0}, {0.08, 1.05, 1.1, 1.3}, {0.16, 0.95, 1.05, 2.6}, {0.24, 0.85, 0.95, 3.9}};
constexpr double kThumbLag_s = 0.12;

/// The DIP flexion of a finger whose PIP is flexed by `pip_rad`: 0.55 of it, give or take
/// 0.06 of it in a slow wobble of its own (so it is never the skeleton's 2/3 coupling, and a
/// measured distal phalanx is told from an inferred one).
double distal_flexion(double pip_rad, double t_s, double phase_rad) {
  return pip_rad * (0.55 + 0.06 * std::sin(2.0 * M_PI * 0.37 * t_s + phase_rad));
}

/// How many of a chain's three bones starting at IMU first_imu have an IMU.
size_t bones_with_imus(int first_imu, int imu_count) {
  return static_cast<size_t>(std::clamp(imu_count - first_imu, 0, 3));
}

/// The orientations of one finger's bones: bone j's is its parent's times joints[j]
/// (normalised on the way out, not along the chain). Writes IMUs first_imu.. below imu_count.
void chain_orientations(const Quaterniond& palm, const std::array<Quaterniond, 3>& joints,
                        int first_imu, int imu_count, ImuQuaternions* out) {
  Quaterniond q = palm;
  for (size_t j = 0; j < bones_with_imus(first_imu, imu_count); ++j) {
    q = q * joints[j];
    (*out)[static_cast<size_t>(first_imu) + j] = q.normalized();
  }
}

/// The positions of one finger's sensors, from its first joint `base` (ENU) along its bones
/// (orientations q): each sensor sits on the back of its bone, part way along it.
void chain_positions(const Vector3d& base, const FingerBones& bones, int first_imu, int imu_count,
                     const ImuQuaternions& q, ImuVectors* out) {
  Vector3d joint = base;
  for (size_t j = 0; j < bones_with_imus(first_imu, imu_count); ++j) {
    const Bone& bone = bones.bones[j];
    const Quaterniond& qj = q[static_cast<size_t>(first_imu) + j];
    (*out)[static_cast<size_t>(first_imu) + j] =
        joint + qj * Vector3d(0.0, bone.sensor_height_m, -bone.sensor_along_m);
    joint = joint + qj * Vector3d(0.0, 0.0, -bone.length_m);
  }
}

/// The noise generator's seed: the config's seed itself for stream 0 (as it always was).
uint64_t noise_seed(const GloveConfig& c) {
  if (c.noise_stream == 0) return c.seed;
  return c.seed ^ (0xD1B54A32D192ED03ull * c.noise_stream + 0x8CB92BA72F3D8DD7ull);
}

}  // namespace

Quaterniond thumb_rest_relative_to_palm(sh_hand hand) {
  double s = hand == SH_HAND_LEFT ? -1.0 : 1.0;
  return Quaterniond(AngleAxisd(s * M_PI / 4.0, Vector3d::UnitY()) *
                     AngleAxisd(s * -M_PI / 3.0, Vector3d::UnitZ()));
}

Vector3d tracking_from_enu(const Vector3d& enu) { return Vector3d(enu.x(), enu.z(), -enu.y()); }
Vector3d enu_from_tracking(const Vector3d& t) { return Vector3d(t.x(), -t.z(), t.y()); }

GloveModel::GloveModel(GloveModel&&) noexcept = default;
GloveModel& GloveModel::operator=(GloveModel&&) noexcept = default;
GloveModel::~GloveModel() = default;

double GloveModel::stress_end_s() const { return stress_ ? stress_->end_s() : 0.0; }

GloveModel::GloveModel(const GloveConfig& config)
    : config_(config),
      thumb_rest_(thumb_rest_relative_to_palm(config.hand)),
      rng_(noise_seed(config)),
      extra_rng_(noise_seed(config) * 0x9E3779B97F4A7C15ull + 11) {
  if (config_.imu_count < 1 || config_.imu_count > kMaxImus) {
    throw std::invalid_argument("GloveConfig::imu_count must be 1 to " + std::to_string(kMaxImus));
  }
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
  hand_motion_at(t, &motion, &disp);
  // Only the joints some IMU (or the index flexion truth) needs: the paper's three IMUs cost
  // what they always did.
  for (int f = 0; f < kFingers; ++f) {
    if (f == 0 || has_imu(1 + 3 * f)) k.fingers[static_cast<size_t>(f)] = finger_flexion_at(f, t);
  }
  if (has_imu(kThumbFirstImu)) k.thumb = thumb_flexion_at(t);
  k.hand_enu = (motion * base).normalized();
  k.wrist_enu_m = rest + disp;
  return k;
}

void GloveModel::hand_motion_at(double t, Quaterniond* motion, Vector3d* disp) const {
  double tm = std::max(0.0, t - kLeadIn_s);
  const double w = 2.0 * M_PI;
  switch (config_.motion) {
    case Motion::Static:
    case Motion::Flex: break;  // the hand still (Flex: only the fingers move)
    case Motion::SlowRotation: {
      double e = envelope(t, 20.0, 3.0);
      *motion = euler_xyz(e * 40 * kDeg * std::sin(w * 0.08 * tm),
                          e * 30 * kDeg * std::sin(w * 0.11 * tm + 1.0),
                          e * 60 * kDeg * std::sin(w * 0.05 * tm + 2.0));
      break;
    }
    case Motion::FastRotation: {
      double e = envelope(t, 8.0, 2.0);
      *motion = euler_xyz(e * 60 * kDeg * std::sin(w * 0.5 * tm),
                          e * 45 * kDeg * std::sin(w * 0.37 * tm + 1.0),
                          e * 90 * kDeg * std::sin(w * 0.3 * tm + 2.0));
      break;
    }
    case Motion::FastMotion: {
      double e = envelope(t, 8.0, 2.0);
      *motion = euler_xyz(e * 45 * kDeg * std::sin(w * 0.3 * tm),
                          e * 35 * kDeg * std::sin(w * 0.23 * tm + 1.0),
                          e * 50 * kDeg * std::sin(w * 0.17 * tm + 2.0));
      *disp = e * Vector3d(0.20 * std::sin(w * 1.0 * tm), 0.15 * std::sin(w * 0.8 * tm + 0.5),
                           0.12 * std::sin(w * 1.3 * tm + 1.0));
      break;
    }
    case Motion::Reach: {
      // Home, then each cube (front, left, right, up, down at 0.25 m) in turn: 1.2 s out,
      // a 0.9 s flex at the cube (index_drive_at), 1.2 s back, 0.7 s at home.
      static const Vector3d cubes_enu[5] = {Vector3d(0, 0.25, 0), Vector3d(-0.25, 0, 0),
                                            Vector3d(0.25, 0, 0), Vector3d(0, 0, 0.25),
                                            Vector3d(0, 0, -0.25)};
      int i = static_cast<int>(tm / kReachCycle_s) % 5;
      double u = std::fmod(tm, kReachCycle_s);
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
      *disp = reach * target;
      // Point the hand a little toward the target.
      *motion = euler_xyz(reach *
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
      *motion = euler_xyz(e * 25 * kDeg * std::sin(w * 0.15 * tm),
                          e * 15 * kDeg * std::sin(w * 0.11 * tm + 1.0),
                          e * 35 * kDeg * std::sin(w * 0.07 * tm + 2.0));
      *disp = e * Vector3d(0.08 * std::sin(w * 0.13 * tm), 0.05 * std::sin(w * 0.09 * tm),
                           0.04 * std::sin(w * 0.17 * tm));
      break;
    }
    case Motion::CubeTask: {
      Vector3d disp_tracking;
      double flex_amount = 0;
      participant_at(t, &disp_tracking, &flex_amount);
      *disp = enu_from_tracking(disp_tracking);
      break;
    }
    case Motion::Shake:
    case Motion::Impacts:
    case Motion::Spin:
    case Motion::FastTranslation: stress_->at(t, motion, disp); break;
  }
}

GloveModel::IndexDrive GloveModel::index_drive_at(double t) const {
  IndexDrive d;
  if (!config_.index_flexes) return d;
  double tm = std::max(0.0, t - kLeadIn_s);
  const double w = 2.0 * M_PI;
  switch (config_.motion) {
    case Motion::Flex: {  // every 4 s
      double e = envelope(t, 1e9, 0.0);
      double f = e * 0.5 * (1.0 - std::cos(w * 0.25 * tm));
      d.mcp_rad = 1.0 * f;
      d.pip_rad = 1.3 * f;
      break;
    }
    case Motion::Reach: {  // at each cube
      double f = t >= kLeadIn_s ? flex_pulse(std::fmod(tm, kReachCycle_s), 1.2, 0.9) : 0.0;
      d.mcp_rad = 1.1 * f;
      d.pip_rad = 1.4 * f;
      break;
    }
    case Motion::Demo: {  // every 6 s
      double e = envelope(t, 1e9, 0.0);
      double f = flex_pulse(std::fmod(tm, 6.0), 2.0, 1.5);
      d.mcp_rad = e * 0.9 * f;
      d.pip_rad = e * 1.3 * f;
      break;
    }
    case Motion::CubeTask: {  // the participant's flex pulses
      Vector3d disp;
      double f = 0;
      participant_at(t, &disp, &f);
      d.mcp_rad = 1.1 * f;
      d.pip_rad = 1.4 * f;
      break;
    }
    default: break;  // the other motions keep the fingers straight
  }
  return d;
}

GloveModel::FingerFlexion GloveModel::finger_flexion_at(int finger, double t) const {
  const FingerStyle& s = kFingerStyles[finger];
  IndexDrive d = index_drive_at(t - s.lag_s);
  FingerFlexion f;
  f.base_rad = s.mcp_gain * d.mcp_rad;
  f.middle_rad = s.pip_gain * d.pip_rad;
  if (has_imu(3 + 3 * finger)) f.end_rad = distal_flexion(f.middle_rad, t, s.dip_phase_rad);
  return f;
}

GloveModel::FingerFlexion GloveModel::thumb_flexion_at(double t) const {
  IndexDrive d = index_drive_at(t - kThumbLag_s);
  FingerFlexion f;
  f.base_rad = 0.35 * d.mcp_rad;    // CMC
  f.middle_rad = 0.45 * d.pip_rad;  // MCP
  f.end_rad = 0.6 * d.pip_rad;      // IP
  return f;
}

ImuQuaternions GloveModel::orientations(const Kinematics& k) const {
  ImuQuaternions q;
  q[0] = k.hand_enu;
  for (int f = 0; f < kFingers && has_imu(1 + 3 * f); ++f) {
    const FingerFlexion& a = k.fingers[static_cast<size_t>(f)];
    Quaterniond dip = has_imu(3 + 3 * f) ? flex(a.end_rad) : Quaterniond::Identity();
    chain_orientations(k.hand_enu, {flex(a.base_rad), flex(a.middle_rad), dip}, 1 + 3 * f,
                       config_.imu_count, &q);
  }
  if (has_imu(kThumbFirstImu)) {
    // CMC: flexion of the metacarpal with a third as much roll toward the palm.
    const FingerFlexion& a = k.thumb;
    Quaterniond cmc = thumb_rest_ * flex(a.base_rad) *
                      Quaterniond(AngleAxisd(thumb_side() * a.base_rad / 3.0, Vector3d::UnitZ()));
    chain_orientations(k.hand_enu, {cmc, flex(a.middle_rad), flex(a.end_rad)}, kThumbFirstImu,
                       config_.imu_count, &q);
  }
  return q;
}

ImuVectors GloveModel::sensor_positions(const Kinematics& k, const ImuQuaternions& q) const {
  ImuVectors p;
  const double side = thumb_side();
  p[0] = k.wrist_enu_m + k.hand_enu * Vector3d(0.0, 0.015, -0.05);
  for (int f = 0; f < kFingers && has_imu(1 + 3 * f); ++f) {
    const FingerBones& b = kFingerBones[f];
    Vector3d knuckle = k.wrist_enu_m + k.hand_enu * Vector3d(side * b.base_x_m, 0.0, b.base_z_m);
    chain_positions(knuckle, b, 1 + 3 * f, config_.imu_count, q, &p);
  }
  if (has_imu(kThumbFirstImu)) {
    const FingerBones& b = kThumbBones;
    Vector3d cmc = k.wrist_enu_m + k.hand_enu * Vector3d(side * b.base_x_m, b.base_y_m, b.base_z_m);
    chain_positions(cmc, b, kThumbFirstImu, config_.imu_count, q, &p);
  }
  return p;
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
  // A different axis per IMU (the first three as they always were).
  static const Vector3d axes[kMaxImus] = {
      Vector3d(1, 2, 0.5).normalized(),   Vector3d(-0.5, 1, 2).normalized(),
      Vector3d(2, -1, 1).normalized(),    Vector3d(1, -2, -1).normalized(),
      Vector3d(-2, 0.5, 1).normalized(),  Vector3d(0.5, 2, -1).normalized(),
      Vector3d(-1, -1, 2).normalized(),   Vector3d(2, 1, -0.5).normalized(),
      Vector3d(-0.5, -2, 1).normalized(), Vector3d(1, 0.5, 2).normalized(),
      Vector3d(-2, 1, -1).normalized(),   Vector3d(1, -1, -2).normalized(),
      Vector3d(0.5, 1, -2).normalized(),  Vector3d(-1, 2, 0.5).normalized(),
      Vector3d(2, 0.5, -1).normalized(),  Vector3d(-1, -0.5, -2).normalized()};
  return Quaterniond(Eigen::AngleAxisd(config_.mount_error_deg * kDeg, axes[imu]));
}

ImuVectors GloveModel::positions_at(double t) const {
  Kinematics k = kinematics_at(t);
  return sensor_positions(k, orientations(k));
}

GloveTruth GloveModel::truth_at(double t) const {
  GloveTruth out;
  out.t_s = t;
  Kinematics k = kinematics_at(t);
  ImuQuaternions q = orientations(k);
  ImuVectors p = sensor_positions(k, q);
  // Angular velocity in the body frame by a central difference of the orientation.
  const double h = 1e-4;
  ImuQuaternions q_minus = orientations(kinematics_at(std::max(0.0, t - h)));
  ImuQuaternions q_plus = orientations(kinematics_at(t + h));
  double span = (t + h) - std::max(0.0, t - h);
  // Specific force by a second difference of each sensor's position.
  const double h2 = 1e-3;
  double t0 = std::max(t, h2);
  ImuVectors p_minus = positions_at(t0 - h2);
  ImuVectors p_mid = positions_at(t0);
  ImuVectors p_plus = positions_at(t0 + h2);
  const Vector3d g_up(0, 0, config_.gravity_m_s2);
  for (size_t i = 0; i < static_cast<size_t>(config_.imu_count); ++i) {
    // v_sensor = m v_segment m*, so sensor -> ENU is segment -> ENU times m*.
    Quaterniond m = mounting(static_cast<int>(i));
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
  out.index_flexion_rad = k.fingers[0].base_rad + k.fingers[0].middle_rad;
  return out;
}

GloveReadings GloveModel::measure_all(const GloveTruth& truth) {
  GloveReadings out;
  // The paper's three IMUs draw from the generator they always did; the others from one of
  // their own, so that adding IMUs changes nothing of the first three.
  std::mt19937_64* rng = &rng_;
  std::normal_distribution<double>* normal = &normal_;  // it keeps a draw of its generator
  auto noise = [&rng, &normal](double sigma) {
    // (The order of these draws is the compiler's; it has been so since the first data.)
    return Vector3d(sigma * (*normal)(*rng), sigma * (*normal)(*rng), sigma * (*normal)(*rng));
  };
  for (size_t i = 0; i < static_cast<size_t>(config_.imu_count); ++i) {
    if (i == kImuCount) {
      rng = &extra_rng_;
      normal = &extra_normal_;
    }
    out[i].gyro_rad_s = (1.0 + config_.gyro_scale_error) * truth.rate_body_rad_s[i] +
                        gyro_bias_at(static_cast<int>(i), truth.t_s) +
                        noise(config_.gyro_noise_rad_s);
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
    // A different axis per IMU (the first three as they always were).
    static const Vector3d axes[kMaxImus] = {
        Vector3d(0.3, 0.9, -0.3).normalized(),  Vector3d(-0.7, 0.2, 0.7).normalized(),
        Vector3d(0.5, -0.5, 0.7).normalized(),  Vector3d(0.8, 0.1, 0.6).normalized(),
        Vector3d(-0.2, -0.9, 0.4).normalized(), Vector3d(0.6, 0.6, -0.5).normalized(),
        Vector3d(-0.9, 0.3, -0.3).normalized(), Vector3d(0.1, -0.4, -0.9).normalized(),
        Vector3d(0.7, -0.7, -0.1).normalized(), Vector3d(-0.4, 0.5, 0.8).normalized(),
        Vector3d(0.2, 0.8, 0.6).normalized(),   Vector3d(-0.6, -0.3, -0.7).normalized(),
        Vector3d(0.9, -0.2, 0.4).normalized(),  Vector3d(-0.3, 0.7, -0.6).normalized(),
        Vector3d(0.4, 0.4, 0.8).normalized(),   Vector3d(-0.8, -0.5, 0.3).normalized()};
    double w = 2.0 * M_PI / config_.gyro_bias_drift_period_s;
    b += config_.gyro_bias_drift_rad_s * std::sin(w * t + 0.9 * imu) * axes[imu];
  }
  return b;
}

GloveReading GloveModel::measure(int imu, double t_s) {
  GloveTruth truth = truth_at(t_s);
  auto all = measure_all(truth);
  return all[static_cast<size_t>(std::clamp(imu, 0, config_.imu_count - 1))];
}

}  // namespace steadyhand::sim
