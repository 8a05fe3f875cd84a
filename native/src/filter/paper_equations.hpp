// The seed paper's equations as small pure functions (DESIGN.md §1, paper Eqs. 3-16), shared
// by PAPER, IMPROVED and the per-equation unit tests. Double precision, unit quaternions.
#pragma once

#include <Eigen/Geometry>

namespace steadyhand::paper {

/// Eq. 3-4: q_G = exp(dt * q_dot (x) q0*) (x) q0 with q_dot = 1/2 q0 (x) w (body rate, rad/s).
Eigen::Quaterniond integrate(const Eigen::Quaterniond& q0, const Eigen::Vector3d& w_body,
                             double dt_s);
/// Eq. 5 / 10: the earth-frame reference seen in the sensor frame, q* (x) ref (x) q.
Eigen::Vector3d predict(const Eigen::Quaterniond& q, const Eigen::Vector3d& ref_earth);
/// Eq. 6-8 / 11-13: normalize([measured x predicted, |m||p| + m.p]); identity when degenerate.
Eigen::Quaterniond correction(const Eigen::Vector3d& measured, const Eigen::Vector3d& predicted);
/// Eq. 15-16 SLERP(q_GM, q_GA; alpha) (alpha = 1 gives q_GA), along the shorter arc.
Eigen::Quaterniond slerp(const Eigen::Quaterniond& q_gm, const Eigen::Quaterniond& q_ga,
                         double alpha);
/// Sensor -> ENU from one accelerometer and magnetometer reading (TRIAD; heading from
/// magnetic north). Without mag (nullptr) the sensor's x axis is taken as east.
Eigen::Quaterniond orientation_from_vectors(const Eigen::Vector3d& accel,
                                            const Eigen::Vector3d* mag);
/// exp of the pure quaternion (0, v): (cos|v|, sin|v| v/|v|).
Eigen::Quaterniond exp_pure(const Eigen::Vector3d& v);

}  // namespace steadyhand::paper
