#include "record/meta.hpp"

#include <cstring>

#include "base/error.hpp"
#include "filter/conventions.hpp"
#include "filter/filter_params_map.hpp"
#include "filter/orientation_filter.hpp"

namespace steadyhand::record {
namespace {

struct FloatField {
  const char* name;
  float sh_filter_params::*field;
};
const FloatField kFloats[] = {
    {"bias_window_s", &sh_filter_params::bias_window_s},
    {"still_gyro_threshold_rad_s", &sh_filter_params::still_gyro_threshold_rad_s},
    {"still_accel_threshold_m_s2", &sh_filter_params::still_accel_threshold_m_s2},
    {"alpha_still", &sh_filter_params::alpha_still},
    {"alpha_moving", &sh_filter_params::alpha_moving},
    {"alpha_gyro_scale_rad_s", &sh_filter_params::alpha_gyro_scale_rad_s},
    {"alpha_accel_scale_m_s2", &sh_filter_params::alpha_accel_scale_m_s2},
    {"gravity_m_s2", &sh_filter_params::gravity_m_s2},
    {"init_timeout_s", &sh_filter_params::init_timeout_s},
    {"improved_tilt_tau_s", &sh_filter_params::improved_tilt_tau_s},
    {"improved_heading_tau_s", &sh_filter_params::improved_heading_tau_s},
    {"improved_bias_tau_s", &sh_filter_params::improved_bias_tau_s},
    {"improved_acc_lowpass_tau_s", &sh_filter_params::improved_acc_lowpass_tau_s},
    {"improved_motion_bias_tau_s", &sh_filter_params::improved_motion_bias_tau_s},
    {"improved_acc_reject_m_s2", &sh_filter_params::improved_acc_reject_m_s2},
    {"improved_acc_reject_max_s", &sh_filter_params::improved_acc_reject_max_s},
    {"improved_mag_norm_tolerance", &sh_filter_params::improved_mag_norm_tolerance},
    {"improved_mag_dip_tolerance_rad", &sh_filter_params::improved_mag_dip_tolerance_rad},
    {"improved_mag_reject_max_s", &sh_filter_params::improved_mag_reject_max_s},
    {"improved_still_gain_boost", &sh_filter_params::improved_still_gain_boost},
};
// Every float of sh_filter_params must be recorded (replay re-creates the filter from them):
// the struct is 4 leading 32-bit fields and then floats only. (Not in the ABI test's build
// from a "future" header, tests/abi, whose appended fields no release has.)
#ifndef SH_ABI_FUTURE
static_assert(sizeof(kFloats) / sizeof(kFloats[0]) ==
                  (sizeof(sh_filter_params) - 16) / sizeof(float),
              "a field of sh_filter_params is missing from the recording's filter parameters");
#endif
const char* kModes[] = {"off", "paper", "improved"};
const char* kKinds[] = {"imu", "position", "rigid_body"};
const char* kConventions[] = {"yup", "unity", "enu"};

}  // namespace

const char* filter_mode_name(sh_filter_mode mode) {
  return mode >= 0 && mode <= 2 ? kModes[mode] : "?";
}
int filter_mode_from_name(const std::string& name) {
  for (int i = 0; i < 3; ++i) {
    if (name == kModes[i]) return i;
  }
  return -1;
}
const char* channel_kind_name(sh_channel_kind kind) {
  return kind >= 0 && kind <= 2 ? kKinds[kind] : "?";
}
int channel_kind_from_name(const std::string& name) {
  for (int i = 0; i < 3; ++i) {
    if (name == kKinds[i]) return i;
  }
  return -1;
}

nlohmann::json filter_params_to_json(const sh_filter_params& p) {
  nlohmann::json j;
  j["mode"] = filter_mode_name(p.mode);
  j["earth_frame"] = p.earth_frame >= 0 && p.earth_frame <= 2 ? kConventions[p.earth_frame] : "?";
  j["bias_average"] = p.bias_average == SH_BIAS_AVERAGE_WINDOW ? "window" : "run";
  // Floats as doubles: exact, and nlohmann prints doubles so that they read back exactly.
  for (const FloatField& f : kFloats) j[f.name] = static_cast<double>(p.*(f.field));
  return j;
}

sh_filter_params filter_params_from_json(const nlohmann::json& j) {
  auto bad = [](const std::string& why) {
    throw Error(SH_ERROR_FORMAT, "filter parameters: " + why);
  };
  if (!j.is_object()) bad("not a JSON object");
  sh_filter_params p = default_abi_filter_params();
  if (j.contains("mode")) {
    int m = j["mode"].is_string() ? filter_mode_from_name(j["mode"].get<std::string>()) : -1;
    if (m < 0) bad("\"mode\" must be \"off\", \"paper\" or \"improved\"");
    p.mode = static_cast<sh_filter_mode>(m);
  }
  if (j.contains("earth_frame")) {
    int c = -1;
    for (int i = 0; i < 3 && j["earth_frame"].is_string(); ++i) {
      if (j["earth_frame"].get<std::string>() == kConventions[i]) c = i;
    }
    if (c < 0) bad("\"earth_frame\" must be \"yup\", \"unity\" or \"enu\"");
    p.earth_frame = static_cast<sh_convention>(c);
  }
  if (j.contains("bias_average")) {
    std::string b = j["bias_average"].is_string() ? j["bias_average"].get<std::string>() : "";
    if (b != "run" && b != "window") bad("\"bias_average\" must be \"run\" or \"window\"");
    p.bias_average = b == "window" ? SH_BIAS_AVERAGE_WINDOW : SH_BIAS_AVERAGE_RUN;
  }
  for (const FloatField& f : kFloats) {
    if (!j.contains(f.name)) continue;
    if (!j[f.name].is_number()) bad(std::string("\"") + f.name + "\" is not a number");
    p.*(f.field) = static_cast<float>(j[f.name].get<double>());
  }
  try {
    validate_filter_params(p);
  } catch (const Error& e) {
    bad(e.what());
  }
  return p;
}

}  // namespace steadyhand::record
