#include "base/names.hpp"

#include <cstring>
#include <string>

#include "base/error.hpp"
#include "base/raw_enum.hpp"

namespace steadyhand {
namespace {
const char* const kSegmentNames[SH_SEGMENT_COUNT] = {"palm",
                                                     "wrist",
                                                     "thumb_metacarpal",
                                                     "thumb_proximal",
                                                     "thumb_distal",
                                                     "thumb_tip",
                                                     "index_metacarpal",
                                                     "index_proximal",
                                                     "index_intermediate",
                                                     "index_distal",
                                                     "index_tip",
                                                     "middle_metacarpal",
                                                     "middle_proximal",
                                                     "middle_intermediate",
                                                     "middle_distal",
                                                     "middle_tip",
                                                     "ring_metacarpal",
                                                     "ring_proximal",
                                                     "ring_intermediate",
                                                     "ring_distal",
                                                     "ring_tip",
                                                     "little_metacarpal",
                                                     "little_proximal",
                                                     "little_intermediate",
                                                     "little_distal",
                                                     "little_tip"};
}  // namespace

const char* segment_name(int segment) {
  if (segment < 0 || segment >= SH_SEGMENT_COUNT) return nullptr;
  return kSegmentNames[segment];
}

int segment_from_name(const char* name) {
  if (!name) return -1;
  for (int i = 0; i < SH_SEGMENT_COUNT; ++i) {
    if (std::strcmp(name, kSegmentNames[i]) == 0) return i;
  }
  return -1;
}

const char* source_state_name(int state) {
  static const char* const kNames[] = {"stopped",      "connecting", "connected",
                                       "disconnected", "failed",     "finished"};
  return state >= 0 && state < static_cast<int>(sizeof kNames / sizeof kNames[0]) ? kNames[state]
                                                                                  : nullptr;
}

const char* filter_mode_name(int mode) {
  static const char* const kNames[] = {"OFF", "PAPER", "IMPROVED"};
  return mode >= 0 && mode < 3 ? kNames[mode] : "?";
}

void check_hand(const sh_hand& hand) {
  int32_t v = raw_enum(hand);
  if (v != SH_HAND_LEFT && v != SH_HAND_RIGHT) {
    throw Error(SH_ERROR_INVALID_ARGUMENT,
                "hand " + std::to_string(v) + " is not SH_HAND_LEFT or SH_HAND_RIGHT");
  }
}

void check_segment(const sh_segment& segment) {
  int32_t v = raw_enum(segment);
  if (v < 0 || v >= SH_SEGMENT_COUNT) {
    throw Error(SH_ERROR_INVALID_ARGUMENT,
                "segment " + std::to_string(v) + " is out of range [0, 25]");
  }
}

}  // namespace steadyhand
