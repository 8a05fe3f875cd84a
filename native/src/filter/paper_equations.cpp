#include "filter/paper_equations.hpp"

#include <algorithm>
#include <cmath>

namespace steadyhand::paper {
namespace {
constexpr double kTiny = 1e-12;
Eigen::Quaterniond pure(const Eigen::Vector3d& v) {
  return Eigen::Quaterniond(0, v.x(), v.y(), v.z());
}
}  // namespace

Eigen::Quaterniond exp_pure(const Eigen::Vector3d& v) {
  double n = v.norm();
  if (n < kTiny) return Eigen::Quaterniond(1, v.x(), v.y(), v.z()).normalized();
  double s = std::sin(n) / n;
  return Eigen::Quaterniond(std::cos(n), s * v.x(), s * v.y(), s * v.z());
}

Eigen::Quaterniond integrate(const Eigen::Quaterniond& q0, const Eigen::Vector3d& w_body,
                             double dt_s) {
  // Eq. 3: q_dot = 1/2 q0 (x) w_B.
  Eigen::Quaterniond q_dot = q0 * pure(w_body);
  q_dot.coeffs() *= 0.5;
  // Eq. 4: q_G = exp(dt * q_dot (x) q0*) (x) q0. q_dot (x) q0* is pure (1/2 w in earth frame).
  Eigen::Quaterniond r = q_dot * q0.conjugate();
  Eigen::Vector3d v = dt_s * r.vec();
  return (exp_pure(v) * q0).normalized();
}

Eigen::Vector3d predict(const Eigen::Quaterniond& q, const Eigen::Vector3d& ref_earth) {
  return (q.conjugate() * pure(ref_earth) * q).vec();  // Eq. 5 / 10
}

Eigen::Quaterniond correction(const Eigen::Vector3d& measured, const Eigen::Vector3d& predicted) {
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

Eigen::Quaterniond slerp(const Eigen::Quaterniond& q_gm, const Eigen::Quaterniond& q_ga,
                         double alpha) {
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
    out.coeffs() =
        (std::sin((1.0 - alpha) * omega) * q_gm.coeffs() + std::sin(alpha * omega) * ga.coeffs()) /
        s;
  }
  return out.normalized();
}

Eigen::Quaterniond orientation_from_vectors(const Eigen::Vector3d& accel,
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

}  // namespace steadyhand::paper
