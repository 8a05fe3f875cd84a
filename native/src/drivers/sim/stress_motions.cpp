#include "drivers/sim/stress_motions.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace steadyhand::sim {
namespace {

using Eigen::AngleAxisd;
using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kStart_s = 2.0;  // the glove model's lead-in of rest
constexpr double kG = 9.81;

double minjerk(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * (10.0 - 15.0 * x + 6.0 * x * x);
}

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

/// log(1 + e^z) without overflow.
double softplus(double z) { return z > 30.0 ? z : std::log1p(std::exp(z)); }

Vector3d random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Vector3d v(n(rng), n(rng), n(rng));
  return v.norm() > 1e-9 ? v.normalized() : Vector3d::UnitX();
}

}  // namespace

StressScript::StressScript(StressMotion motion, uint64_t seed) : motion_(motion) {
  std::mt19937_64 rng(seed * 0xD1B54A32D192ED03ull + 11);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto between = [&](double lo, double hi) { return lo + (hi - lo) * u01(rng); };
  switch (motion) {
    case StressMotion::Shake:
      end_s_ = kStart_s + 30.0;
      for (double& p : phase_) p = between(0.0, 2.0 * M_PI);
      break;
    case StressMotion::Impacts: {
      double t = kStart_s;
      while (t < kStart_s + 30.0) {
        Slap s;
        s.t0_s = t;
        s.height_m = between(0.12, 0.25);
        s.fall_m_s2 = between(12.0, 20.0);
        double v0 = std::sqrt(2.0 * s.fall_m_s2 * s.height_m);  // speed at contact
        double peak = between(20.0, 40.0) * kG;
        s.delta_m = v0 * v0 / (4.0 * peak);  // softplus contact: peak deceleration v0^2/(4 delta)
        slaps_.push_back(s);
        t += between(1.2, 1.6);
      }
      end_s_ = t;
      break;
    }
    case StressMotion::Spin: {
      Quaterniond q = Quaterniond::Identity();
      for (double t = kStart_s; t + 3.0 <= kStart_s + 30.0 + 1e-9; t += 4.0) {
        Bout b{t, between(10.0, 15.0), random_unit(rng)};
        bouts_.push_back(b);
        bout_start_.push_back(q);
        q = (Quaterniond(AngleAxisd(1.5 * b.peak_rad_s, b.axis)) * q).normalized();
      }
      end_s_ = bouts_.back().t0_s + 3.0;
      break;
    }
    case StressMotion::FastTranslation: {
      double t = kStart_s;
      Vector3d at = Vector3d::Zero();
      Quaterniond qa = Quaterniond::Identity();
      const double bout_s = 5.0, break_s = 2.0;
      for (int bout = 0; bout < 9; ++bout) {
        double bout_end = t + bout_s;
        while (t < bout_end) {
          Vector3d to;
          do {
            to = Vector3d(between(-0.3, 0.3), between(-0.3, 0.3), between(-0.2, 0.2));
          } while ((to - at).norm() < 0.15);
          double peak = between(2.5, 6.0) * kG;  // min-jerk peak acceleration 5.77 D / T^2
          double len = std::sqrt(5.7735 * (to - at).norm() / peak);
          Quaterniond qt(AngleAxisd(between(0.0, 50.0) * M_PI / 180.0, random_unit(rng)));
          moves_.push_back({t, t + len, at, to, qa, qt});
          t += len;
          at = to;
          qa = qt;
          double hold = between(0.0, 0.15);
          moves_.push_back({t, t + hold, at, at, qa, qa});
          t += hold;
        }
        moves_.push_back({t, t + break_s, at, at, qa, qa});
        t += break_s;
      }
      // Back home, gently, then rest.
      moves_.push_back({t, t + 1.5, at, Vector3d::Zero(), qa, Quaterniond::Identity()});
      end_s_ = t + 1.5;
      break;
    }
  }
}

void StressScript::at(double t, Quaterniond* q, Vector3d* d) const {
  *q = Quaterniond::Identity();
  *d = Vector3d::Zero();
  switch (motion_) {
    case StressMotion::Shake: shake_at(t, q, d); break;
    case StressMotion::Impacts: impacts_at(t, q, d); break;
    case StressMotion::Spin: spin_at(t, q); break;
    case StressMotion::FastTranslation: translation_at(t, q, d); break;
  }
}

void StressScript::shake_at(double t, Quaterniond* q, Vector3d* d) const {
  if (t <= kStart_s) return;
  double u = std::min(t, end_s_) - kStart_s;
  // The frequency sweeps 2 -> 8 -> 2 Hz every 10 s: f(u) = 5 - 3 cos(2 pi u / 10). Its phase
  // is the closed-form integral of 2 pi f.
  const double w_sweep = 2.0 * M_PI / 10.0;
  double f = 5.0 - 3.0 * std::cos(w_sweep * u);
  double phase = 2.0 * M_PI * (5.0 * u - 3.0 * std::sin(w_sweep * u) / w_sweep);
  double env = smoothstep(u / 0.5) * smoothstep((end_s_ - kStart_s - u) / 0.5);
  double w = 2.0 * M_PI * f;
  double accel = kG * (5.0 + 5.0 * (f - 2.0) / 6.0);  // 5 g at 2 Hz .. 10 g at 8 Hz
  Vector3d dir(std::cos(0.31 * u + phase_[0]), 0.8 * std::sin(0.23 * u + phase_[1]),
               0.5 * std::sin(0.17 * u + phase_[2]));
  dir.normalize();
  *d = env * (accel / (w * w)) * std::sin(phase) * dir;
  // The wrist turns with the shake: about 7.5 rad/s peaks at every frequency.
  double angle = env * 0.6 * (2.0 / f) * std::sin(phase + phase_[3]);
  *q = Quaterniond(AngleAxisd(angle, Vector3d(0.2, 1.0, 0.1).normalized()));
}

void StressScript::impacts_at(double t, Quaterniond* q, Vector3d* d) const {
  if (t <= kStart_s || slaps_.empty()) return;
  auto it = std::upper_bound(slaps_.begin(), slaps_.end(), t,
                             [](double v, const Slap& s) { return v < s.t0_s; });
  const Slap& s = *(it - 1);
  double u = t - s.t0_s;
  const double lift_s = 0.45, hold_s = 0.25;
  double z;
  if (u < lift_s) {
    z = s.height_m * minjerk(u / lift_s);
  } else if (u < lift_s + hold_s) {
    z = s.height_m;
  } else {
    double v = u - lift_s - hold_s;
    double free = s.height_m - 0.5 * s.fall_m_s2 * v * v;  // falling through the table ...
    z = s.delta_m * softplus(free / s.delta_m);            // ... stopped by it within ms
  }
  *d = Vector3d(0, 0, z);
  // The wrist extends a little while lifting.
  *q = Quaterniond(AngleAxisd(0.8 * z, Vector3d::UnitX()));
}

void StressScript::spin_at(double t, Quaterniond* q) const {
  if (bouts_.empty() || t <= bouts_.front().t0_s) return;
  auto it = std::upper_bound(bouts_.begin(), bouts_.end(), t,
                             [](double v, const Bout& b) { return v < b.t0_s; });
  size_t k = static_cast<size_t>(it - bouts_.begin()) - 1;
  const Bout& b = bouts_[k];
  double u = std::min(t - b.t0_s, 3.0);
  // Rate peak * sin^2(pi u / 3): its integral in closed form.
  double angle = b.peak_rad_s * (0.5 * u - 3.0 / (4.0 * M_PI) * std::sin(2.0 * M_PI * u / 3.0));
  *q = (Quaterniond(AngleAxisd(angle, b.axis)) * bout_start_[k]).normalized();
}

void StressScript::translation_at(double t, Quaterniond* q, Vector3d* d) const {
  if (moves_.empty() || t <= moves_.front().t0_s) return;
  auto it = std::upper_bound(moves_.begin(), moves_.end(), t,
                             [](double v, const Move& m) { return v < m.t0_s; });
  const Move& m = *(it - 1);
  double x = m.t1_s > m.t0_s ? minjerk((t - m.t0_s) / (m.t1_s - m.t0_s)) : 1.0;
  *d = m.from_m + x * (m.to_m - m.from_m);
  *q = m.from_q.slerp(x, m.to_q).normalized();
}

}  // namespace steadyhand::sim
