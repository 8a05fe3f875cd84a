// The C ABI's filter parameters (sh_filter_params) and the filter's own (FilterParams): the
// defaults the ABI documents, their validation, and the mapping. Used by the C shims and by
// the tracker, which keeps the ABI struct for its callers and recordings.
#pragma once

#include "filter/filter_params.hpp"
#include "steadyhand/steadyhand.h"

namespace steadyhand {

/// The documented defaults (docs/filter.md; mode IMPROVED, earth frame ENU).
sh_filter_params default_abi_filter_params();
/// Throws Error(SH_ERROR_INVALID_ARGUMENT) naming the first bad parameter.
void validate_filter_params(const sh_filter_params& params);
/// Validates, then maps every field onto the filter's own parameters.
FilterParams filter_params_from_abi(const sh_filter_params& params);

}  // namespace steadyhand
