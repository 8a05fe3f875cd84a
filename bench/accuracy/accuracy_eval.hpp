// Runs BROAD trials through the public standalone filter (sh_filter_*) and scores them with
// BROAD's metric (tests/common/orientation_metrics.hpp): q_err = q_est (x) q_ref*, total angle,
// heading (about the vertical) and inclination, RMSE in degrees over the movement samples
// with valid truth.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "broad_trial.hpp"
#include "steadyhand/steadyhand.h"

namespace steadyhand::bench {

struct Rmse {
  double total_deg = 0, heading_deg = 0, inclination_deg = 0;
  size_t samples = 0;  ///< samples that counted
};

struct TrialRun {
  std::vector<std::array<double, 4>> quat_wxyz;  ///< estimate per sample, sensor -> ENU
  Rmse rmse;
  size_t rejected_samples = 0;  ///< samples sh_filter_update refused (should be 0)
};

/// Runs one trial through a fresh filter created with `params` (earth_frame must be ENU).
/// Throws std::runtime_error with the library's message if the filter cannot be created.
TrialRun run_trial(const BroadTrial& trial, const sh_filter_params& params);

/// BROAD's metric over the samples trial.counts(k).
Rmse score(const BroadTrial& trial, const std::vector<std::array<double, 4>>& quat_wxyz);

/// The parameter set the benchmark uses for `mode`: the library defaults with that mode and
/// earth_frame = SH_CONVENTION_ENU (one set for every trial).
sh_filter_params bench_params(sh_filter_mode mode);

/// Applies "name=value" to a parameter by its field name (for exploring; the published run
/// uses none). Returns false for an unknown name or a bad number.
bool set_param(sh_filter_params& p, const std::string& assignment);

}  // namespace steadyhand::bench
