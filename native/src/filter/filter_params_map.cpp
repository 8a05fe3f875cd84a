#include "filter/filter_params_map.hpp"

#include <cmath>
#include <string>

#include "base/error.hpp"
#include "base/raw_enum.hpp"
#include "filter/conventions.hpp"

namespace steadyhand {
namespace {

void check(bool ok, const char* name, const std::string& rule) {
  if (!ok) {
    throw Error(SH_ERROR_INVALID_ARGUMENT,
                std::string("filter parameter '") + name + "' must be " + rule);
  }
}

bool finite_pos(float v) { return std::isfinite(v) && v > 0.0f; }

}  // namespace

sh_filter_params default_abi_filter_params() {
  sh_filter_params p{};
  p.struct_size = sizeof(sh_filter_params);
  p.mode = SH_FILTER_MODE_IMPROVED;
  p.earth_frame = SH_CONVENTION_ENU;
  p.bias_average = SH_BIAS_AVERAGE_RUN;
  p.bias_window_s = 0.25f;
  p.still_gyro_threshold_rad_s = 0.1f;
  p.still_accel_threshold_m_s2 = 0.5f;
  p.alpha_still = 0.98f;
  p.alpha_moving = 0.0f;
  p.alpha_gyro_scale_rad_s = 1.0f;
  p.alpha_accel_scale_m_s2 = 2.0f;
  p.gravity_m_s2 = 9.81f;
  p.init_timeout_s = 1.0f;
  p.improved_tilt_tau_s = 1.5f;
  p.improved_heading_tau_s = 30.0f;
  p.improved_bias_tau_s = 1.0f;
  p.improved_acc_lowpass_tau_s = 1.5f;
  p.improved_motion_bias_tau_s = 600.0f;
  p.improved_acc_reject_m_s2 = 50.0f;
  p.improved_acc_reject_max_s = 1.0f;
  p.improved_mag_norm_tolerance = 0.1f;
  p.improved_mag_dip_tolerance_rad = 0.1f;
  p.improved_mag_reject_max_s = 20.0f;
  p.improved_still_gain_boost = 1.0f;
  return p;
}

void validate_filter_params(const sh_filter_params& p) {
  // The enums may hold any 32-bit value a caller put there: compared as integers.
  const int32_t mode = raw_enum(p.mode), bias_average = raw_enum(p.bias_average);
  check(
      mode == SH_FILTER_MODE_OFF || mode == SH_FILTER_MODE_PAPER || mode == SH_FILTER_MODE_IMPROVED,
      "mode", "SH_FILTER_MODE_OFF, _PAPER or _IMPROVED");
  check(convention_is_valid(raw_enum(p.earth_frame)), "earth_frame", "a valid sh_convention");
  check(bias_average == SH_BIAS_AVERAGE_RUN || bias_average == SH_BIAS_AVERAGE_WINDOW,
        "bias_average", "SH_BIAS_AVERAGE_RUN or _WINDOW");
  check(finite_pos(p.bias_window_s) && p.bias_window_s <= 10.0f, "bias_window_s", "in (0, 10] s");
  check(finite_pos(p.still_gyro_threshold_rad_s), "still_gyro_threshold_rad_s", "> 0");
  check(finite_pos(p.still_accel_threshold_m_s2), "still_accel_threshold_m_s2", "> 0");
  check(std::isfinite(p.alpha_still) && p.alpha_still >= 0.0f && p.alpha_still <= 1.0f,
        "alpha_still", "in [0, 1]");
  check(std::isfinite(p.alpha_moving) && p.alpha_moving >= 0.0f && p.alpha_moving <= 1.0f,
        "alpha_moving", "in [0, 1]");
  check(finite_pos(p.alpha_gyro_scale_rad_s), "alpha_gyro_scale_rad_s", "> 0");
  check(finite_pos(p.alpha_accel_scale_m_s2), "alpha_accel_scale_m_s2", "> 0");
  check(finite_pos(p.gravity_m_s2), "gravity_m_s2", "> 0");
  check(std::isfinite(p.init_timeout_s) && p.init_timeout_s >= 0.0f, "init_timeout_s", ">= 0");
  check(finite_pos(p.improved_tilt_tau_s), "improved_tilt_tau_s", "> 0");
  check(finite_pos(p.improved_heading_tau_s), "improved_heading_tau_s", "> 0");
  check(finite_pos(p.improved_bias_tau_s), "improved_bias_tau_s", "> 0");
  check(finite_pos(p.improved_acc_lowpass_tau_s), "improved_acc_lowpass_tau_s", "> 0");
  check(std::isfinite(p.improved_motion_bias_tau_s) && p.improved_motion_bias_tau_s >= 0.0f,
        "improved_motion_bias_tau_s", ">= 0 (0 = off)");
  check(finite_pos(p.improved_acc_reject_m_s2), "improved_acc_reject_m_s2", "> 0");
  check(std::isfinite(p.improved_acc_reject_max_s) && p.improved_acc_reject_max_s >= 0.0f,
        "improved_acc_reject_max_s", ">= 0");
  check(finite_pos(p.improved_mag_norm_tolerance) && p.improved_mag_norm_tolerance < 1.0f,
        "improved_mag_norm_tolerance", "in (0, 1)");
  check(finite_pos(p.improved_mag_dip_tolerance_rad) && p.improved_mag_dip_tolerance_rad <= 3.2f,
        "improved_mag_dip_tolerance_rad", "in (0, pi]");
  check(std::isfinite(p.improved_mag_reject_max_s) && p.improved_mag_reject_max_s >= 0.0f,
        "improved_mag_reject_max_s", ">= 0");
  check(std::isfinite(p.improved_still_gain_boost) && p.improved_still_gain_boost >= 0.0f &&
            p.improved_still_gain_boost <= 100.0f,
        "improved_still_gain_boost", "in [0, 100]");
}

FilterParams filter_params_from_abi(const sh_filter_params& p) {
  validate_filter_params(p);
  FilterParams f;
  const int32_t mode = raw_enum(p.mode);
  f.mode = mode == SH_FILTER_MODE_OFF     ? FilterMode::Off
           : mode == SH_FILTER_MODE_PAPER ? FilterMode::Paper
                                          : FilterMode::Improved;
  f.earth_frame = static_cast<sh_convention>(raw_enum(p.earth_frame));
  f.gravity_m_s2 = p.gravity_m_s2;
  f.init_timeout_s = p.init_timeout_s;
  f.bias.window_average = raw_enum(p.bias_average) == SH_BIAS_AVERAGE_WINDOW;
  f.bias.window_s = p.bias_window_s;
  f.bias.still_gyro_rad_s = p.still_gyro_threshold_rad_s;
  f.bias.still_accel_m_s2 = p.still_accel_threshold_m_s2;
  f.bias.gravity_m_s2 = p.gravity_m_s2;
  f.bias.refine = f.mode == FilterMode::Improved;
  f.bias.refine_tau_s = p.improved_bias_tau_s;
  f.alpha_still = p.alpha_still;
  f.alpha_moving = p.alpha_moving;
  f.stillness_gyro_scale_rad_s = p.alpha_gyro_scale_rad_s;
  f.stillness_accel_scale_m_s2 = p.alpha_accel_scale_m_s2;
  f.tilt_tau_s = p.improved_tilt_tau_s;
  f.heading_tau_s = p.improved_heading_tau_s;
  f.acc_lowpass_tau_s = p.improved_acc_lowpass_tau_s;
  f.motion_bias_tau_s = p.improved_motion_bias_tau_s;
  f.shock_m_s2 = p.improved_acc_reject_m_s2;
  f.shock_hold_max_s = p.improved_acc_reject_max_s;
  f.mag_norm_tolerance = p.improved_mag_norm_tolerance;
  f.mag_dip_tolerance_rad = p.improved_mag_dip_tolerance_rad;
  f.mag_adopt_after_s = p.improved_mag_reject_max_s;
  f.still_gain_boost = p.improved_still_gain_boost;
  return f;
}

}  // namespace steadyhand
