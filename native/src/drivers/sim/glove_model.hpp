// The simulated glove's motion and sensor model: the paper's three IMUs (back of the hand,
// index proximal, index intermediate) and a wrist marker, physically consistent:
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

constexpr int kImuCount = 3;  ///< 0 = palm, 1 = index proximal, 2 = index intermediate
inline constexpr sh_segment kImuSegments[kImuCount] = {SH_SEGMENT_PALM, SH_SEGMENT_INDEX_PROXIMAL,
                                                       SH_SEGMENT_INDEX_INTERMEDIATE};

struct GloveConfig {
  sh_hand hand = SH_HAND_RIGHT;
  Motion motion = Motion::Demo;
  uint64_t seed = 1;
  double gyro_noise_rad_s = 0.0012;
  double accel_noise_m_s2 = 0.01;
  double mag_noise_uT = 0.3;
  /// Per-IMU constant gyro bias, sensor frame (defaults 0.5, 1.0, 2.0 deg/s on mixed axes).
  std::array<Eigen::Vector3d, kImuCount> gyro_bias_rad_s = {
      Eigen::Vector3d(0.0087, 0.0, 0.0), Eigen::Vector3d(0.0, 0.0, 0.0175),
      Eigen::Vector3d(0.0200, -0.0200, 0.0200)};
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
  /// false: the index finger never flexes, whatever the motion (URI key flex=0).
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

/// The true state of the glove at one instant.
struct GloveTruth {
  double t_s = 0;
  std::array<Eigen::Quaterniond, kImuCount> sensor_to_enu;   ///< sensor orientations
  std::array<Eigen::Quaterniond, kImuCount> segment_to_enu;  ///< their segments' orientations
  std::array<Eigen::Vector3d, kImuCount> rate_body_rad_s;    ///< true angular velocity
  std::array<Eigen::Vector3d, kImuCount> specific_force_body_m_s2;
  std::array<Eigen::Vector3d, kImuCount> field_body_uT;
  Eigen::Vector3d wrist_tracking_m;  ///< wrist marker position, tracking frame
  double index_flexion_rad = 0;      ///< true MCP + PIP flexion
};

/// One noisy reading of one IMU (sensor frame, ABI units).
struct GloveReading {
  Eigen::Vector3d gyro_rad_s, accel_m_s2, mag_uT;
};

class GloveModel {
 public:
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

  /// Both at once (one truth evaluation for the three IMUs).
  std::array<GloveReading, kImuCount> measure_all(const GloveTruth& truth);

  /// IMU i's gyro bias at time t (constant, or wandering with gyro_bias_drift_rad_s).
  Eigen::Vector3d gyro_bias_at(int imu, double t_s) const;

  /// Earth magnetic field in ENU (without disturbance), uT.
  Eigen::Vector3d earth_field_enu() const;

  /// motion=cube_task: the participant's script (phases from the seed), for tests.
  const std::vector<ParticipantPhase>& participant_script() const { return participant_; }

 private:
  struct Kinematics {
    Eigen::Quaterniond hand_enu;  ///< palm frame -> ENU
    Eigen::Vector3d wrist_enu_m;  ///< wrist position, ENU (tracking origin)
    double mcp_rad = 0, pip_rad = 0;
  };
  Kinematics kinematics_at(double t_s) const;
  std::array<Eigen::Quaterniond, kImuCount> orientations(const Kinematics& k) const;
  std::array<Eigen::Vector3d, kImuCount> sensor_positions(const Kinematics& k) const;
  Eigen::Vector3d field_enu_at(double t_s, const Eigen::Vector3d& where_enu) const;
  /// Segment -> sensor rotation of IMU i (the mounting).
  Eigen::Quaterniond mounting(int imu) const;
  /// The cube-task participant's displacement from home and flex pulse (0..1) at t.
  void participant_at(double t_s, Eigen::Vector3d* disp_m, double* flex) const;

  GloveConfig config_;
  std::vector<ParticipantPhase> participant_;  ///< motion=cube_task only
  std::unique_ptr<StressScript> stress_;       ///< the stress motions only
  double participant_period_s_ = 0;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

/// Conversions between the tracking frame (right-handed Y up: x east, y up, z south) and ENU.
Eigen::Vector3d tracking_from_enu(const Eigen::Vector3d& enu);
Eigen::Vector3d enu_from_tracking(const Eigen::Vector3d& tracking);

}  // namespace steadyhand::sim
