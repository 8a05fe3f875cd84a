#include "filter/gap_bridge.hpp"

#include <algorithm>

#include "filter/paper_equations.hpp"

namespace steadyhand {

Eigen::Quaterniond hermite_gap_rotation(const Eigen::Vector3d& w0, const Eigen::Vector3d& m0,
                                        const Eigen::Vector3d& w1, const Eigen::Vector3d& m1,
                                        double gap_s) {
  // The cubic's departure from the straight line between the ends (the trapezoid's rate) is
  // at most T (|m0 - d| + |m1 - d|) 4/27, with d the secant. A slope read through an impact or
  // a vibration could swing it anywhere: the departure is kept within the larger of the end
  // rates (inside a gap the rate swings no further than the rates that bound it).
  Eigen::Vector3d d = (w1 - w0) / gap_s;
  Eigen::Vector3d e0 = m0 - d, e1 = m1 - d;
  double swing = gap_s * (e0.norm() + e1.norm()) * (4.0 / 27.0);
  double limit = std::max(w0.norm(), w1.norm());
  if (swing > limit) {
    double k = limit / swing;
    e0 *= k;
    e1 *= k;
  }
  Eigen::Vector3d m0c = d + e0, m1c = d + e1;
  constexpr int kSteps = 16;
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  double h = gap_s / kSteps;
  for (int i = 0; i < kSteps; ++i) {
    double s = (i + 0.5) / kSteps, s2 = s * s, s3 = s2 * s;
    Eigen::Vector3d w = (2 * s3 - 3 * s2 + 1) * w0 + (s3 - 2 * s2 + s) * gap_s * m0c +
                        (-2 * s3 + 3 * s2) * w1 + (s3 - s2) * gap_s * m1c;
    q = q * paper::exp_pure(0.5 * h * w);
  }
  return q.normalized();
}

}  // namespace steadyhand
