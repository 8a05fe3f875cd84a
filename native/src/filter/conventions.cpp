#include "filter/conventions.hpp"

#include <algorithm>
#include <cmath>

namespace steadyhand {

const Eigen::Quaterniond& yup_from_enu() {
  static const Eigen::Quaterniond q(Eigen::AngleAxisd(-M_PI / 2.0, Eigen::Vector3d::UnitX()));
  return q;
}

bool convention_is_valid(int convention) {
  return convention == SH_CONVENTION_RIGHT_HANDED_Y_UP || convention == SH_CONVENTION_UNITY ||
         convention == SH_CONVENTION_ENU;
}

Eigen::Quaterniond orientation_from_yup(const Eigen::Quaterniond& q, sh_convention convention) {
  switch (convention) {
    case SH_CONVENTION_UNITY:
      // Mirror z: R -> M R M with M = diag(1, 1, -1).
      return Eigen::Quaterniond(q.w(), -q.x(), -q.y(), q.z());
    case SH_CONVENTION_ENU: return yup_from_enu().conjugate() * q;
    default: return q;
  }
}

Eigen::Vector3d position_from_yup(const Eigen::Vector3d& p, sh_convention convention) {
  switch (convention) {
    case SH_CONVENTION_UNITY: return Eigen::Vector3d(p.x(), p.y(), -p.z());
    case SH_CONVENTION_ENU: return yup_from_enu().conjugate() * p;
    default: return p;
  }
}

Eigen::Quaterniond orientation_to_yup(const Eigen::Quaterniond& q, sh_convention convention) {
  switch (convention) {
    case SH_CONVENTION_UNITY: return Eigen::Quaterniond(q.w(), -q.x(), -q.y(), q.z());
    case SH_CONVENTION_ENU: return yup_from_enu() * q;
    default: return q;
  }
}

Eigen::Vector3d position_to_yup(const Eigen::Vector3d& p, sh_convention convention) {
  switch (convention) {
    case SH_CONVENTION_UNITY: return Eigen::Vector3d(p.x(), p.y(), -p.z());
    case SH_CONVENTION_ENU: return yup_from_enu() * p;
    default: return p;
  }
}

Eigen::Quaterniond orientation_from_enu(const Eigen::Quaterniond& q_enu, sh_convention convention) {
  return orientation_from_yup(yup_from_enu() * q_enu, convention);
}

double rotation_angle(const Eigen::Quaterniond& q) {
  double w = std::min(1.0, std::abs(q.w()) / std::max(1e-300, q.norm()));
  return 2.0 * std::acos(w);
}

}  // namespace steadyhand
