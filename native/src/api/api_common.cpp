#include "api/api_common.hpp"

#include "core/clock.hpp"

namespace steadyhand::api {
namespace {
thread_local std::string t_last_error;
}  // namespace

const char* last_error_message() { return t_last_error.c_str(); }

sh_result fail(sh_result code, const std::string& message) {
  try {
    t_last_error = message;
  } catch (...) {
    // Keep the code even if the message cannot be stored.
  }
  return code;
}

void clear_error() {}

steadyhand::Tracker& tracker_of(sh_tracker* t) {
  if (!t) throw Error(SH_ERROR_INVALID_HANDLE, "tracker is NULL");
  if (t->magic != sh_tracker::kMagic) {
    throw Error(SH_ERROR_INVALID_HANDLE, "not a live tracker handle (destroyed or corrupt)");
  }
  return t->impl;
}

const steadyhand::Tracker& tracker_of(const sh_tracker* t) {
  return tracker_of(const_cast<sh_tracker*>(t));
}

steadyhand::OrientationFilter& filter_of(sh_filter* f) {
  if (!f) throw Error(SH_ERROR_INVALID_HANDLE, "filter is NULL");
  if (f->magic != sh_filter::kMagic) {
    throw Error(SH_ERROR_INVALID_HANDLE, "not a live filter handle (destroyed or corrupt)");
  }
  return f->impl;
}

const steadyhand::OrientationFilter& filter_of(const sh_filter* f) {
  return filter_of(const_cast<sh_filter*>(f));
}

void check_hand(sh_hand hand) {
  if (hand != SH_HAND_LEFT && hand != SH_HAND_RIGHT) {
    throw Error(SH_ERROR_INVALID_ARGUMENT,
                "hand " + std::to_string(static_cast<int>(hand)) + " is not SH_HAND_LEFT or SH_HAND_RIGHT");
  }
}

void check_segment(sh_segment segment) {
  if (segment < 0 || segment >= SH_SEGMENT_COUNT) {
    throw Error(SH_ERROR_INVALID_ARGUMENT,
                "segment " + std::to_string(static_cast<int>(segment)) + " is out of range [0, 25]");
  }
}

}  // namespace steadyhand::api

extern "C" {

SH_API const char* SH_CALL sh_get_last_error_message(void) {
  return steadyhand::api::last_error_message();
}

}
