#include "accuracy_eval.hpp"

#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include <Eigen/Geometry>

#include "common/orientation_metrics.hpp"

namespace steadyhand::bench {

Rmse score(const BroadTrial& trial, const std::vector<std::array<double, 4>>& q) {
  testing::ErrorStats st;
  for (size_t k = 0; k < trial.size() && k < q.size(); ++k) {
    if (!trial.counts(k)) continue;
    const auto& r = trial.opt_quat[k];
    Eigen::Quaterniond est(q[k][0], q[k][1], q[k][2], q[k][3]);
    Eigen::Quaterniond ref(r[0], r[1], r[2], r[3]);
    st.add(testing::orientation_error(est.normalized(), ref.normalized()));
  }
  Rmse out;
  out.total_deg = st.rms_total();
  out.heading_deg = st.rms_heading();
  out.inclination_deg = st.rms_incl();
  out.samples = static_cast<size_t>(st.n);
  return out;
}

TrialRun run_trial(const BroadTrial& trial, const sh_filter_params& params) {
  sh_filter* f = nullptr;
  if (sh_filter_create(&params, &f) != SH_OK) {
    throw std::runtime_error(std::string("sh_filter_create: ") + sh_get_last_error_message());
  }
  TrialRun run;
  run.quat_wxyz.resize(trial.size());
  const double dt = 1.0 / trial.rate_hz;
  for (size_t k = 0; k < trial.size(); ++k) {
    float g[3], a[3], m[3];
    for (int i = 0; i < 3; ++i) {
      g[i] = static_cast<float>(trial.gyr[k][static_cast<size_t>(i)]);
      a[i] = static_cast<float>(trial.acc[k][static_cast<size_t>(i)]);
      m[i] = static_cast<float>(trial.mag[k][static_cast<size_t>(i)]);
    }
    if (sh_filter_update(f, g, a, m, dt) != SH_OK) ++run.rejected_samples;
    sh_quat q;
    sh_filter_get_orientation(f, &q);  // identity before initialisation
    run.quat_wxyz[k] = {q.w, q.x, q.y, q.z};
  }
  sh_filter_destroy(f);
  run.rmse = score(trial, run.quat_wxyz);
  return run;
}

sh_filter_params bench_params(sh_filter_mode mode) {
  sh_filter_params p;
  sh_filter_params_init(&p);
  p.mode = mode;
  p.earth_frame = SH_CONVENTION_ENU;
  return p;
}

bool set_param(sh_filter_params& p, const std::string& assignment) {
  auto eq = assignment.find('=');
  if (eq == std::string::npos) return false;
  std::string name = assignment.substr(0, eq);
  const char* text = assignment.c_str() + eq + 1;
  char* end = nullptr;
  double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(v)) return false;
  float fv = static_cast<float>(v);
#define SH_FLOAT_PARAM(field) \
  if (name == #field) {       \
    p.field = fv;             \
    return true;              \
  }
  SH_FLOAT_PARAM(bias_window_s)
  SH_FLOAT_PARAM(still_gyro_threshold_rad_s)
  SH_FLOAT_PARAM(still_accel_threshold_m_s2)
  SH_FLOAT_PARAM(alpha_still)
  SH_FLOAT_PARAM(alpha_moving)
  SH_FLOAT_PARAM(alpha_gyro_scale_rad_s)
  SH_FLOAT_PARAM(alpha_accel_scale_m_s2)
  SH_FLOAT_PARAM(gravity_m_s2)
  SH_FLOAT_PARAM(init_timeout_s)
  SH_FLOAT_PARAM(improved_tilt_tau_s)
  SH_FLOAT_PARAM(improved_heading_tau_s)
  SH_FLOAT_PARAM(improved_bias_tau_s)
  SH_FLOAT_PARAM(improved_acc_lowpass_tau_s)
  SH_FLOAT_PARAM(improved_motion_bias_tau_s)
  SH_FLOAT_PARAM(improved_acc_reject_m_s2)
  SH_FLOAT_PARAM(improved_mag_norm_tolerance)
  SH_FLOAT_PARAM(improved_mag_dip_tolerance_rad)
  SH_FLOAT_PARAM(improved_acc_reject_max_s)
  SH_FLOAT_PARAM(improved_mag_reject_max_s)
  SH_FLOAT_PARAM(improved_still_gain_boost)
#undef SH_FLOAT_PARAM
  if (name == "mode") {
    p.mode = static_cast<sh_filter_mode>(static_cast<int>(v));
    return true;
  }
  return false;
}

}  // namespace steadyhand::bench
