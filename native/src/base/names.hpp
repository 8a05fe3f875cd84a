// Names of enum values used in URIs, files and messages.
#pragma once

#include "steadyhand/steadyhand.h"

namespace steadyhand {

/// Lowercase OpenXR suffix ("index_proximal"), or nullptr when out of range.
const char* segment_name(int segment);
/// -1 if unknown.
int segment_from_name(const char* name);
/// Lowercase source state ("connected"), or nullptr when out of range.
const char* source_state_name(int state);
/// Uppercase correction mode as the docs write it ("IMPROVED"), or "?" when out of range.
const char* filter_mode_name(int mode);

/// Throw Error(SH_ERROR_INVALID_ARGUMENT) unless the value is a hand / a segment. By reference
/// and read as integers (base/raw_enum.hpp): an out-of-range value from a C caller is never
/// loaded as the enum. The one check for the C shims and the tracker.
void check_hand(const sh_hand& hand);
void check_segment(const sh_segment& segment);

}  // namespace steadyhand
