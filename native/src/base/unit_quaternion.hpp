// The one test of "a unit quaternion" for every rotation a caller or a file hands in
// (mountings through the API, calibration files, recordings).
#pragma once

#include <cmath>

#include <Eigen/Geometry>

namespace steadyhand {

/// How far from 1 the norm of a rotation handed in may be (float rounding of a normalised
/// quaternion written as text is ~1e-7; 1e-3 also accepts four printed decimals).
constexpr double kUnitQuaternionTolerance = 1e-3;

/// Finite and of norm 1 within kUnitQuaternionTolerance.
inline bool is_unit_quaternion(const Eigen::Quaterniond& q) {
  return q.coeffs().allFinite() && std::abs(q.norm() - 1.0) <= kUnitQuaternionTolerance;
}

}  // namespace steadyhand
