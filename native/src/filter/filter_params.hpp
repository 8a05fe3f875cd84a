// The filter's own parameters (docs/filter.md explains each): what OrientationFilter reads,
// in its own names and double precision. The C ABI's sh_filter_params is mapped onto this in
// filter/filter_params_map.cpp, where it is also validated; the filter itself never sees it.
#pragma once

#include "filter/bias_estimator.hpp"
#include "steadyhand/steadyhand.h"

namespace steadyhand {

enum class FilterMode { Off, Paper, Improved };

struct FilterParams {
  FilterMode mode = FilterMode::Improved;
  sh_convention earth_frame = SH_CONVENTION_ENU;  ///< the frame orientation() reports in
  double gravity_m_s2 = 9.81;                     ///< g, for the stillness tests
  double init_timeout_s = 1.0;  ///< initialise from the current sample if not still by then
  /// Still periods and the bias (Eq. 2); `refine` = IMPROVED's refinement.
  BiasEstimatorParams bias = {false, 0.25, 0.1, 0.5, 9.81, true, 1.0};

  // Stillness alpha (Eqs. 15-16; IMPROVED's smooth stillness uses the two scales).
  double alpha_still = 0.98;                ///< SLERP weight of q_GA when fully still
  double alpha_moving = 0.0;                ///< ... in rapid motion
  double stillness_gyro_scale_rad_s = 1.0;  ///< |w_B| at which stillness reaches 0 (PAPER)
  double stillness_accel_scale_m_s2 = 2.0;  ///< | |a| - g | at which stillness reaches 0

  // IMPROVED.
  double tilt_tau_s = 1.5;          ///< tilt correction time constant
  double heading_tau_s = 30.0;      ///< heading correction time constant
  double acc_lowpass_tau_s = 1.5;   ///< accelerometer low-pass in the gyro frame (2 x tau/2)
  double motion_bias_tau_s = 600;   ///< bias from the corrections in motion; 0 = off
  double shock_m_s2 = 50.0;         ///< | |a| - g | above which a shock holds the tilt correction
  double shock_hold_max_s = 1.0;    ///< longest hold
  double mag_norm_tolerance = 0.1;  ///< fraction of the trusted field's norm
  double mag_dip_tolerance_rad = 0.1;
  double mag_adopt_after_s = 20.0;  ///< a steady new field is trusted after this long disturbed
  double still_gain_boost = 1.0;    ///< tilt gain x (1 + boost * stillness)
};

}  // namespace steadyhand
