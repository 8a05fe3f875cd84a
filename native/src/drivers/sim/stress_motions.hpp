// The stress motions of the simulated glove (docs/simulator.md "Stress motions"): what a hand
// does to an orientation filter at its worst. Each is a closed-form function of time (smooth,
// so the glove model's finite differences give its true rate and specific force), drawn from a
// seed so every seed is a different, reproducible run. Each starts after the glove model's 2 s
// of rest and ends in rest.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

namespace steadyhand::sim {

enum class StressMotion {
  Shake,            ///< violent shaking: 5 g at 2 Hz to 10 g at 8 Hz, wrist rotation, 30 s
  Impacts,          ///< the hand slapping a table: 20-40 g spikes, one every ~1.4 s, 30 s
  Spin,             ///< spins about changing axes up to 10-15 rad/s, 3 s bouts, 1 s breaks, 30 s
  FastTranslation,  ///< jerky point-to-point moves (2.5-6 g), 5 s bouts with 2 s breaks, 63 s
};

class StressScript {
 public:
  StressScript(StressMotion motion, uint64_t seed);

  /// When the disturbing part ends (s since the start); rest afterwards.
  double end_s() const { return end_s_; }

  /// The hand's rotation (applied on the left of its rest orientation, ENU) and displacement
  /// (ENU, m) at time t >= 0.
  void at(double t_s, Eigen::Quaterniond* rotation, Eigen::Vector3d* displacement_m) const;

 private:
  struct Move {  ///< FastTranslation: one point-to-point move, or a hold (from == to)
    double t0_s, t1_s;
    Eigen::Vector3d from_m, to_m;
    Eigen::Quaterniond from_q, to_q;
  };
  struct Bout {  ///< Spin: one bout about a fixed axis
    double t0_s, peak_rad_s;
    Eigen::Vector3d axis;
  };
  struct Slap {  ///< Impacts: one lift-and-slap cycle
    double t0_s, height_m, fall_m_s2, delta_m;
  };
  void shake_at(double t, Eigen::Quaterniond* q, Eigen::Vector3d* d) const;
  void impacts_at(double t, Eigen::Quaterniond* q, Eigen::Vector3d* d) const;
  void spin_at(double t, Eigen::Quaterniond* q) const;
  void translation_at(double t, Eigen::Quaterniond* q, Eigen::Vector3d* d) const;

  StressMotion motion_;
  double end_s_ = 0;
  double phase_[4] = {0, 0, 0, 0};  ///< Shake: direction and rotation phases from the seed
  std::vector<Move> moves_;
  std::vector<Bout> bouts_;
  std::vector<Eigen::Quaterniond> bout_start_;  ///< orientation at the start of each bout
  std::vector<Slap> slaps_;
};

}  // namespace steadyhand::sim
