// Orientation error metrics (the BROAD dataset's definitions): q_err = q_est (x) q_ref*, in
// an earth frame with z up; heading = its rotation about z, inclination = the remaining tilt.
#pragma once

#include <cmath>

#include <Eigen/Geometry>

namespace steadyhand::testing {

struct AngleError {
  double total_deg, heading_deg, inclination_deg;
};

inline AngleError orientation_error(const Eigen::Quaterniond& est, const Eigen::Quaterniond& ref) {
  Eigen::Quaterniond e = (est * ref.conjugate()).normalized();
  if (e.w() < 0) e.coeffs() = -e.coeffs();
  double w = std::min(1.0, e.w());
  double total = 2.0 * std::acos(w);
  double heading = 2.0 * std::atan2(e.z(), e.w());
  if (heading > M_PI) heading -= 2 * M_PI;
  if (heading < -M_PI) heading += 2 * M_PI;
  double incl = 2.0 * std::acos(std::min(1.0, std::sqrt(e.w() * e.w() + e.z() * e.z())));
  const double k = 180.0 / M_PI;
  return {total * k, std::abs(heading) * k, incl * k};
}

struct ErrorStats {
  double sum_sq_total = 0, sum_sq_heading = 0, sum_sq_incl = 0;
  double max_total = 0, max_heading = 0, max_incl = 0;
  int n = 0;
  void add(const AngleError& e) {
    sum_sq_total += e.total_deg * e.total_deg;
    sum_sq_heading += e.heading_deg * e.heading_deg;
    sum_sq_incl += e.inclination_deg * e.inclination_deg;
    max_total = std::max(max_total, e.total_deg);
    max_heading = std::max(max_heading, e.heading_deg);
    max_incl = std::max(max_incl, e.inclination_deg);
    ++n;
  }
  double rms_total() const { return n ? std::sqrt(sum_sq_total / n) : 0; }
  double rms_heading() const { return n ? std::sqrt(sum_sq_heading / n) : 0; }
  double rms_incl() const { return n ? std::sqrt(sum_sq_incl / n) : 0; }
};

}  // namespace steadyhand::testing
