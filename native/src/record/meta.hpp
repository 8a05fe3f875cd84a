// JSON pieces of the recording's metadata records (docs/recording.md): filter parameters,
// channel kinds, hands and segments by name.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "steadyhand/steadyhand.h"

namespace steadyhand::record {

const char* filter_mode_name(sh_filter_mode mode);
/// -1 if unknown.
int filter_mode_from_name(const std::string& name);
const char* channel_kind_name(sh_channel_kind kind);
int channel_kind_from_name(const std::string& name);

nlohmann::json filter_params_to_json(const sh_filter_params& p);
/// Starts from the defaults, overrides what the object has, validates. Throws
/// Error(SH_ERROR_FORMAT) naming the bad key.
sh_filter_params filter_params_from_json(const nlohmann::json& j);

}  // namespace steadyhand::record
