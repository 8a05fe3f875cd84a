// Eigen values to and from the plain arrays of the seqlock payloads (x y z w quaternions), and
// the heading alignment as a rotation: the small conversions every part of the core shares.
#pragma once

#include <Eigen/Geometry>

namespace steadyhand {

inline Eigen::Quaterniond q_from(const double q[4]) {
  return Eigen::Quaterniond(q[3], q[0], q[1], q[2]);
}
inline void q_to(const Eigen::Quaterniond& q, double out[4]) {
  out[0] = q.x();
  out[1] = q.y();
  out[2] = q.z();
  out[3] = q.w();
}
inline Eigen::Vector3d v_from(const double v[3]) { return Eigen::Vector3d(v[0], v[1], v[2]); }
template <typename Vec, typename T>
void v_to(const Vec& v, T out[3]) {
  out[0] = static_cast<T>(v.x());
  out[1] = static_cast<T>(v.y());
  out[2] = static_cast<T>(v.z());
}
/// The rotation by the heading alignment about ENU up.
inline Eigen::Quaterniond heading_rotation(double yaw_rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
}

}  // namespace steadyhand
