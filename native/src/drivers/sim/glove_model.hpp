// The simulated glove's motion and sensor model: up to 16 IMUs on one hand (by default the
// paper's three: back of the hand, index proximal, index intermediate) and a wrist marker,
// physically consistent:
//   gyro  = true body rate + per-sensor bias + white noise
//   accel = R_earth->body (linear acceleration + (0, 0, g)) + white noise   (specific force)
//   mag   = R_earth->body (earth field with dip [+ disturbance]) + white noise
// The truth is a pure function of time (truth_at), so emulators running at any rate agree.
// Frames: DESIGN.md §4. Each sensor's body frame is its segment's frame (x right, y out of
// the back of the hand, z toward the wrist), unless a mounting error is configured.
// Noise figures (defaults, docs/simulator.md): gyro 0.0012 rad/s (0.07 deg/s) RMS per sample,
// accel 0.01 m/s^2 (1 mg), mag 0.3 uT, at any rate (white, per sample).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "drivers/sim/stress_motions.hpp"
#include "steadyhand/steadyhand.h"

namespace steadyhand::sim {

/// Scripted motions (URI option motion=...).
enum class Motion {
  Static = 0,        ///< the paper's static test: the glove lies still on a table
  SlowRotation = 1,  ///< whole hand turns slowly (about 20 deg/s) about changing axes
  FastRotation = 2,  ///< whole hand turns fast (about 200 deg/s peaks)
  FastMotion = 3,    ///< fast translation with strong linear acceleration plus rotation
  Flex = 4,          ///< the hand still, the index finger flexing and extending
  Reach = 5,         ///< reaching to the paper's five cube positions, flexing at each
  Demo = 6,          ///< a calm mix for the demo: gentle waving and flexing
  CubeTask = 7,      ///< a simulated participant doing the cube task of docs/cube-task.md
  // The stress motions (stress_motions.hpp): the filter's worst cases.
  Shake = 8,             ///< violent shaking, 5-10 g at 2-8 Hz
  Impacts = 9,           ///< slapping a table, 20-40 g spikes
  Spin = 10,             ///< spins to 15 rad/s about changing axes
  FastTranslation = 11,  ///< jerky fast translations with breaks
};
inline constexpr const char* kMotionNames[] = {
    "static", "slow_rotation", "fast_rotation", "fast_motion", "flex", "reach",
    "demo",   "cube_task",     "shake",         "impacts",     "spin", "fast_translation"};
inline constexpr int kMotionCount = 12;

/// One phase of the simulated cube-task participant: the hand's displacement from home
/// (tracking frame, metres) blends from `from_m` to `to_m` over [t0, t1] (min-jerk), and a
/// flex pulse runs over [t0, t1] when `flex` is set (the hand then holds still).
struct ParticipantPhase {
  double t0_s = 0, t1_s = 0;
  Eigen::Vector3d from_m = Eigen::Vector3d::Zero(), to_m = Eigen::Vector3d::Zero();
  bool flex = false;
};

/// The paper's IMU set, the default: 0 = palm, 1 = index proximal, 2 = index intermediate.
constexpr int kImuCount = 3;
/// The most IMUs one simulated hand carries (GloveConfig::imu_count selects the first N).
constexpr int kMaxImus = 16;
/// The segment of each IMU, in the fixed order imu_count takes them from: the paper's three,
/// then the index distal, the middle, ring and little phalanges (proximal, intermediate,
/// distal) and the thumb (metacarpal, proximal, distal).
inline constexpr sh_segment kImuSegments[kMaxImus] = {
    SH_SEGMENT_PALM,          SH_SEGMENT_INDEX_PROXIMAL,   SH_SEGMENT_INDEX_INTERMEDIATE,
    SH_SEGMENT_INDEX_DISTAL,  SH_SEGMENT_MIDDLE_PROXIMAL,  SH_SEGMENT_MIDDLE_INTERMEDIATE,
    SH_SEGMENT_MIDDLE_DISTAL, SH_SEGMENT_RING_PROXIMAL,    SH_SEGMENT_RING_INTERMEDIATE,
    SH_SEGMENT_RING_DISTAL,   SH_SEGMENT_LITTLE_PROXIMAL,  SH_SEGMENT_LITTLE_INTERMEDIATE,
    SH_SEGMENT_LITTLE_DISTAL, SH_SEGMENT_THUMB_METACARPAL, SH_SEGMENT_THUMB_PROXIMAL,
    SH_SEGMENT_THUMB_DISTAL};

/// The simulated hand's anatomy: the thumb's rest orientation relative to the palm (the same
/// as the skeleton's rest pose, docs/skeleton.md: turned 45 degrees outward, rolled 60 degrees
/// toward the palm; kept here because a driver does not use the skeleton layer).
Eigen::Quaterniond thumb_rest_relative_to_palm(sh_hand hand);

struct GloveConfig {
  sh_hand hand = SH_HAND_RIGHT;
  Motion motion = Motion::Demo;
  uint64_t seed = 1;
  double gyro_noise_rad_s = 0.0012;
  double accel_noise_m_s2 = 0.01;
  double mag_noise_uT = 0.3;
  /// How many IMUs (1..kMaxImus): the first imu_count of kImuSegments.
  int imu_count = kImuCount;
  /// 0: the noise generator is seeded from `seed` alone (as it always was); another value
  /// draws an independent stream from the same seed (the second hand of sim:?hands=both).
  uint64_t noise_stream = 0;
  /// Per-IMU constant gyro bias, sensor frame (defaults 0.5, 1.0, 2.0 deg/s on mixed axes for
  /// the first three, 0.7 to 1.8 deg/s for the others).
  std::array<Eigen::Vector3d, kMaxImus> gyro_bias_rad_s = {
      Eigen::Vector3d(0.0087, 0.0, 0.0),         Eigen::Vector3d(0.0, 0.0, 0.0175),
      Eigen::Vector3d(0.0200, -0.0200, 0.0200),  Eigen::Vector3d(0.0, -0.0122, 0.0087),
      Eigen::Vector3d(0.0157, 0.0087, 0.0),      Eigen::Vector3d(-0.0105, 0.0, -0.0209),
      Eigen::Vector3d(0.0070, 0.0175, -0.0122),  Eigen::Vector3d(0.0, 0.0262, 0.0),
      Eigen::Vector3d(-0.0192, -0.0105, 0.0140), Eigen::Vector3d(0.0122, 0.0, 0.0),
      Eigen::Vector3d(0.0, 0.0087, -0.0279),     Eigen::Vector3d(0.0227, -0.0140, 0.0070),
      Eigen::Vector3d(-0.0087, 0.0157, 0.0),     Eigen::Vector3d(0.0, 0.0, -0.0314),
      Eigen::Vector3d(0.0140, 0.0227, 0.0105),   Eigen::Vector3d(-0.0262, 0.0, 0.0175)};
  double gravity_m_s2 = 9.81;
  double field_uT = 48.0;  ///< earth field magnitude
  double dip_deg = 60.0;   ///< inclination, field points down in the northern hemisphere
  /// Initial heading of the hand: rotation about up, from pointing north (deg, CCW).
  double heading_deg = 0.0;
  /// A magnet that comes near the hand from t0 for duration (motion-independent option).
  bool mag_disturbance = false;
  double disturbance_t0_s = 20.0;
  double disturbance_duration_s = 10.0;
  double disturbance_uT = 30.0;
  /// Each sensor sits rotated by this angle from its segment (a different axis per IMU), as
  /// a real glove's sensors do; the flat-hand tare calibrates it away. 0 = aligned.
  double mount_error_deg = 0.0;
  /// Wrist position at rest in the tracking frame (right-handed, Y up, metres).
  Eigen::Vector3d wrist_rest_m = Eigen::Vector3d(0.0, 1.0, -0.3);
  /// false: no finger flexes (the hand stays open), whatever the motion (URI key flex=0).
  bool index_flexes = true;

  // Sensor and field disturbances (any motion; docs/simulator.md "Disturbances").
  /// Each gyro's bias wanders by up to this much (rad/s, sinusoid of the period below, on a
  /// per-IMU axis) on top of gyro_bias_rad_s. 0 = constant bias.
  double gyro_bias_drift_rad_s = 0.0;
  double gyro_bias_drift_period_s = 300.0;
  /// Gyro scale factor error (fraction): the gyro reads (1 + e) times the true rate.
  double gyro_scale_error = 0.0;
  /// Accelerometer range per axis (m/s^2); readings clip there. 0 = unlimited.
  double accel_clip_m_s2 = 0.0;
  /// A small magnet (a dipole, 600 uT at 2 cm on its axis) brought to `magnet_distance_m`
  /// from the palm IMU's rest position at magnet_t0_s (3 s in, 5 s held, 3 s out). 0 = none.
  double magnet_distance_m = 0.0;
  double magnet_t0_s = 10.0;
  /// An iron-rich desk: a steady field offset (ENU, uT) from desk_t0_s for desk_duration_s,
  /// with 1 s ramps. Zero = none.
  Eigen::Vector3d desk_offset_uT = Eigen::Vector3d::Zero();
  double desk_t0_s = 10.0;
  double desk_duration_s = 30.0;
};

using ImuQuaternions = std::array<Eigen::Quaterniond, kMaxImus>;
using ImuVectors = std::array<Eigen::Vector3d, kMaxImus>;

/// The true state of the glove at one instant. Entries from imu_count on are identity / zero.
struct GloveTruth {
  double t_s = 0;
  ImuQuaternions sensor_to_enu = identities();   ///< sensor orientations
  ImuQuaternions segment_to_enu = identities();  ///< their segments' orientations
  ImuVectors rate_body_rad_s = zeros();          ///< true angular velocity
  ImuVectors specific_force_body_m_s2 = zeros();
  ImuVectors field_body_uT = zeros();
  Eigen::Vector3d wrist_tracking_m = Eigen::Vector3d::Zero();  ///< wrist marker, tracking frame
  double index_flexion_rad = 0;                                ///< true index MCP + PIP flexion

  static ImuQuaternions identities() {
    ImuQuaternions q;
    q.fill(Eigen::Quaterniond::Identity());
    return q;
  }
  static ImuVectors zeros() {
    ImuVectors v;
    v.fill(Eigen::Vector3d::Zero());
    return v;
  }
};

/// One noisy reading of one IMU (sensor frame, ABI units).
struct GloveReading {
  Eigen::Vector3d gyro_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_m_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d mag_uT = Eigen::Vector3d::Zero();
};
using GloveReadings = std::array<GloveReading, kMaxImus>;

class GloveModel {
 public:
  /// Throws std::invalid_argument unless 1 <= config.imu_count <= kMaxImus.
  explicit GloveModel(const GloveConfig& config);
  GloveModel(GloveModel&&) noexcept;
  GloveModel& operator=(GloveModel&&) noexcept;
  ~GloveModel();

  /// The stress motions: when their disturbing part ends (s); 0 for the other motions.
  double stress_end_s() const;

  const GloveConfig& config() const { return config_; }

  /// The truth at time t (s since the start of the script). Pure; any t >= 0.
  GloveTruth truth_at(double t_s) const;

  /// A noisy reading of IMU `imu` at time t: truth + bias + noise. Uses the model's seeded
  /// generator, so a sequence of calls is reproducible for a given seed.
  GloveReading measure(int imu, double t_s);

  /// All imu_count IMUs at once (one truth evaluation), their noise drawn in IMU order; the
  /// entries from imu_count on are zero.
  GloveReadings measure_all(const GloveTruth& truth);

  /// IMU i's gyro bias at time t (constant, or wandering with gyro_bias_drift_rad_s).
  Eigen::Vector3d gyro_bias_at(int imu, double t_s) const;

  /// Earth magnetic field in ENU (without disturbance), uT.
  Eigen::Vector3d earth_field_enu() const;

  /// motion=cube_task: the participant's script (phases from the seed), for tests.
  const std::vector<ParticipantPhase>& participant_script() const { return participant_; }

 private:
  /// Flexion of one finger's three joints (rad, positive curls): MCP, PIP, DIP; for the
  /// thumb, CMC (the metacarpal), MCP, IP.
  struct FingerFlexion {
    double base_rad = 0, middle_rad = 0, end_rad = 0;
  };
  static constexpr int kFingers = 4;  ///< index, middle, ring, little
  /// The hand at one instant. Only the joints an IMU needs are computed (and the index's
  /// MCP and PIP, the flexion truth); the others stay 0.
  struct Kinematics {
    Eigen::Quaterniond hand_enu;                  ///< palm frame -> ENU
    Eigen::Vector3d wrist_enu_m;                  ///< wrist position, ENU (tracking origin)
    std::array<FingerFlexion, kFingers> fingers;  ///< index, middle, ring, little
    FingerFlexion thumb;
  };
  /// The index's MCP and PIP flexion as the motion drives them (the other fingers follow it).
  struct IndexDrive {
    double mcp_rad = 0, pip_rad = 0;
  };
  Kinematics kinematics_at(double t_s) const;
  /// The hand's motion: palm orientation relative to rest and wrist displacement (ENU).
  void hand_motion_at(double t_s, Eigen::Quaterniond* motion, Eigen::Vector3d* disp) const;
  IndexDrive index_drive_at(double t_s) const;
  /// Finger 0..3 (index .. little): the index drive, lagged and scaled per finger; the DIP
  /// 0.55 of the PIP with a wobble of its own (never the skeleton's 2/3).
  FingerFlexion finger_flexion_at(int finger, double t_s) const;
  /// The thumb: CMC, MCP and IP follow the index drive, lagged.
  FingerFlexion thumb_flexion_at(double t_s) const;
  /// Segment -> ENU of the first imu_count IMUs (the others are left unset).
  ImuQuaternions orientations(const Kinematics& k) const;
  /// Their sensors' positions (ENU), given those orientations (the others are left unset).
  ImuVectors sensor_positions(const Kinematics& k, const ImuQuaternions& q) const;
  /// The sensors' positions at t (ENU).
  ImuVectors positions_at(double t_s) const;
  bool has_imu(int imu) const { return imu < config_.imu_count; }
  /// The thumb's side of the palm frame's x axis: -1 for the right hand, +1 for the left.
  double thumb_side() const { return config_.hand == SH_HAND_RIGHT ? -1.0 : 1.0; }
  Eigen::Vector3d field_enu_at(double t_s, const Eigen::Vector3d& where_enu) const;
  /// Segment -> sensor rotation of IMU i (the mounting).
  Eigen::Quaterniond mounting(int imu) const;
  /// The cube-task participant's displacement from home and flex pulse (0..1) at t.
  void participant_at(double t_s, Eigen::Vector3d* disp_m, double* flex) const;

  GloveConfig config_;
  Eigen::Quaterniond thumb_rest_;              ///< thumb_rest_relative_to_palm(config_.hand)
  std::vector<ParticipantPhase> participant_;  ///< motion=cube_task only
  std::unique_ptr<StressScript> stress_;       ///< the stress motions only
  double participant_period_s_ = 0;
  std::mt19937_64 rng_;        ///< the noise of IMUs 0..2
  std::mt19937_64 extra_rng_;  ///< the noise of IMUs 3.. (drawn after theirs)
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::normal_distribution<double> extra_normal_{0.0, 1.0};
};

/// Conversions between the tracking frame (right-handed Y up: x east, y up, z south) and ENU.
Eigen::Vector3d tracking_from_enu(const Eigen::Vector3d& enu);
Eigen::Vector3d enu_from_tracking(const Eigen::Vector3d& tracking);

}  // namespace steadyhand::sim
