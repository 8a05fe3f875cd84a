// Runs the simulated glove's three IMUs through orientation filters sample by sample (the same
// model and filter the sim: source uses), so accuracy can be checked at every sample.
#pragma once

#include <array>
#include <functional>

#include "common/orientation_metrics.hpp"
#include "drivers/sim/glove_model.hpp"
#include "filter/filter_params_map.hpp"
#include "filter/orientation_filter.hpp"

namespace steadyhand::testing {

struct ScenarioResult {
  std::array<ErrorStats, sim::kImuCount> error;  ///< after the warm-up
  std::array<Eigen::Vector3d, sim::kImuCount> bias_estimate;
  std::array<double, sim::kImuCount> drift_deg{};  ///< error angle accumulated second by second
  double init_time_s = -1;
};

/// Simulates `duration_s` at `rate_hz`; errors are collected from `warmup_s` on. `setup` may
/// prepare each filter (the fault-injection build sets its fault there).
template <typename Filter = OrientationFilter>
ScenarioResult run_scenario(const sim::GloveConfig& glove, const sh_filter_params& params,
                            double duration_s, double rate_hz, double warmup_s,
                            const std::function<void(Filter&)>& setup = {}) {
  sim::GloveModel model(glove);
  const FilterParams fp = filter_params_from_abi(params);
  std::array<Filter, sim::kImuCount> filters = {Filter(fp), Filter(fp), Filter(fp)};
  if (setup) {
    for (auto& f : filters) setup(f);
  }
  ScenarioResult r;
  std::array<Eigen::Quaterniond, sim::kImuCount> last_err;
  std::array<bool, sim::kImuCount> have_last{};
  const double dt = 1.0 / rate_hz;
  const long steps = static_cast<long>(duration_s * rate_hz);
  for (long k = 1; k <= steps; ++k) {
    double t = static_cast<double>(k) * dt;
    sim::GloveTruth truth = model.truth_at(t);
    auto readings = model.measure_all(truth);
    for (int i = 0; i < sim::kImuCount; ++i) {
      Eigen::Vector3d m = readings[i].mag_uT;
      filters[i].update(readings[i].gyro_rad_s, readings[i].accel_m_s2, &m, dt);
      if (!filters[i].initialised()) continue;
      if (r.init_time_s < 0) r.init_time_s = t;
      Eigen::Quaterniond est = filters[i].orientation_enu();
      Eigen::Quaterniond err = (est * truth.sensor_to_enu[i].conjugate()).normalized();
      bool checkpoint = k % static_cast<long>(rate_hz) == 0;  // once a second
      if (have_last[i] && checkpoint) {
        Eigen::Quaterniond step = err * last_err[i].conjugate();
        if (step.w() < 0) step.coeffs() = -step.coeffs();
        r.drift_deg[i] += 2.0 * std::acos(std::min(1.0, step.w())) * 180.0 / M_PI;
      }
      if (checkpoint || !have_last[i]) {
        last_err[i] = err;
        have_last[i] = true;
      }
      if (t >= warmup_s) r.error[i].add(orientation_error(est, truth.sensor_to_enu[i]));
    }
  }
  for (int i = 0; i < sim::kImuCount; ++i) r.bias_estimate[i] = filters[i].bias();
  return r;
}

inline sh_filter_params params_for(sh_filter_mode mode) {
  sh_filter_params p = default_abi_filter_params();
  p.mode = mode;
  return p;
}

}  // namespace steadyhand::testing
