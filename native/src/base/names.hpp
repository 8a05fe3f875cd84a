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

}  // namespace steadyhand
