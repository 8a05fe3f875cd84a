#include "api/api_common.hpp"

#include <algorithm>
#include <vector>

#include "base/clock.hpp"
#include "core/events.hpp"

sh_tracker::sh_tracker(const sh_tracker_desc& d)
    : impl(d),
      recording([this](sh_result code, const std::string& message) {
        sh_event e = steadyhand::make_event(SH_EVENT_RECORDING_ERROR, steadyhand::monotonic_ns());
        e.result = code;
        impl.post_event(e);
        impl.logger().log(SH_LOG_ERROR, message);
      }),
      outputs(
          impl.convention(), [this](sh_hand hand, sh_hand_pose& out) { impl.hand_pose(hand, out); },
          impl.logger()) {
  impl.attach_tap(recording);
}

sh_tracker::~sh_tracker() {
  impl.stop_sources();  // every sample pushed is queued ...
  recording.stop();     // ... before the recording is closed
  impl.detach_tap(recording);
}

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

steadyhand::Tracker& tracker_of(sh_tracker* t) {
  if (!t) throw Error(SH_ERROR_INVALID_HANDLE, "tracker is NULL");
  if (!HandleRegistry::contains(t, HandleKind::kTracker)) {
    throw Error(SH_ERROR_INVALID_HANDLE,
                "not a live tracker handle (destroyed, or not made by sh_tracker_create)");
  }
  if (t->magic != sh_tracker::kMagic) {
    throw Error(SH_ERROR_INVALID_HANDLE, "corrupt tracker handle (its magic word is overwritten)");
  }
  return t->impl;
}

const steadyhand::Tracker& tracker_of(const sh_tracker* t) {
  return tracker_of(const_cast<sh_tracker*>(t));
}

steadyhand::OrientationFilter& filter_of(sh_filter* f) {
  if (!f) throw Error(SH_ERROR_INVALID_HANDLE, "filter is NULL");
  if (!HandleRegistry::contains(f, HandleKind::kFilter)) {
    throw Error(SH_ERROR_INVALID_HANDLE,
                "not a live filter handle (destroyed, or not made by sh_filter_create)");
  }
  if (f->magic != sh_filter::kMagic) {
    throw Error(SH_ERROR_INVALID_HANDLE, "corrupt filter handle (its magic word is overwritten)");
  }
  return f->impl;
}

const steadyhand::OrientationFilter& filter_of(const sh_filter* f) {
  return filter_of(const_cast<sh_filter*>(f));
}

bool is_live(const sh_tracker* t) noexcept {
  return HandleRegistry::contains(t, HandleKind::kTracker) && t->magic == sh_tracker::kMagic;
}

bool is_live(const sh_filter* f) noexcept {
  return HandleRegistry::contains(f, HandleKind::kFilter) && f->magic == sh_filter::kMagic;
}

void write_channel_infos(const std::vector<sh_channel_info>& list, uint32_t capacity,
                         uint32_t* out_count, sh_channel_info* out) {
  write_array(list, capacity, out_count, out, "out_channels", "channels");
}

}  // namespace steadyhand::api

extern "C" {

SH_API const char* SH_CALL sh_get_last_error_message(void) {
  return steadyhand::api::last_error_message();
}
}
