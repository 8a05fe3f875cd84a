// Frame and handedness conversions (DESIGN.md §4). The core hands out poses in one of the
// sh_convention frames; every conversion lives here so bindings never do pose math.
#pragma once

#include <Eigen/Geometry>

#include "steadyhand/steadyhand.h"

namespace steadyhand {

/// Rotation taking ENU coordinates (x east, y north, z up) to right-handed Y-up coordinates
/// (x east, y up, z south): -90 degrees about x.
const Eigen::Quaterniond& yup_from_enu();

/// An orientation whose reference frame is right-handed Y-up, expressed in `convention`.
Eigen::Quaterniond orientation_from_yup(const Eigen::Quaterniond& q_yup, sh_convention convention);
/// A position in right-handed Y-up coordinates, expressed in `convention`.
Eigen::Vector3d position_from_yup(const Eigen::Vector3d& p_yup, sh_convention convention);
/// Inverses of the above.
Eigen::Quaterniond orientation_to_yup(const Eigen::Quaterniond& q, sh_convention convention);
Eigen::Vector3d position_to_yup(const Eigen::Vector3d& p, sh_convention convention);

/// An orientation with ENU reference frame expressed in `convention` (body frame unchanged,
/// except for Unity, whose mirroring applies to both frames).
Eigen::Quaterniond orientation_from_enu(const Eigen::Quaterniond& q_enu, sh_convention convention);

bool convention_is_valid(int convention);

inline sh_quat to_sh(const Eigen::Quaterniond& q) {
  return sh_quat{static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z()),
                 static_cast<float>(q.w())};
}
inline sh_vec3 to_sh(const Eigen::Vector3d& v) {
  return sh_vec3{static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}
inline Eigen::Quaterniond from_sh(const sh_quat& q) {
  return Eigen::Quaterniond(q.w, q.x, q.y, q.z);
}
inline Eigen::Vector3d from_sh(const sh_vec3& v) { return Eigen::Vector3d(v.x, v.y, v.z); }

/// Rotation angle of a unit quaternion, radians in [0, pi].
double rotation_angle(const Eigen::Quaterniond& q);

}  // namespace steadyhand
