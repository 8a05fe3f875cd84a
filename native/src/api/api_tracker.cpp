// C shims: tracker lifecycle, sources, reads, calibration.
#include <algorithm>
#include <memory>

#include "api/api_common.hpp"
#include "base/clock.hpp"
#include "filter/conventions.hpp"

using steadyhand::Error;
using namespace steadyhand::api;

// The public macros pass the caller's sizeof; here the 0.1 symbols themselves are defined.
#undef sh_tracker_desc_init
#undef sh_filter_params_init

namespace {

sh_tracker_desc default_tracker_desc() {
  sh_tracker_desc d{};
  d.struct_size = sizeof(sh_tracker_desc);
  d.api_version = SH_API_VERSION;
  d.convention = SH_CONVENTION_RIGHT_HANDED_Y_UP;
  d.filter_mode = SH_FILTER_MODE_IMPROVED;
  d.log_level = SH_LOG_WARNING;
  return d;
}

}  // namespace

extern "C" {

SH_API sh_result SH_CALL sh_tracker_desc_init_sized(sh_tracker_desc* desc, uint32_t struct_size) {
  return guard([&] {
    init_versioned(desc, struct_size, default_tracker_desc(), "desc");
    return SH_OK;
  });
}

// The symbol of 0.1-style callers and bindings without the macro: the first released layout.
SH_API sh_result SH_CALL sh_tracker_desc_init(sh_tracker_desc* desc) {
  return sh_tracker_desc_init_sized(desc, min_struct_size<sh_tracker_desc>());
}

SH_API sh_result SH_CALL sh_tracker_create(const sh_tracker_desc* desc, sh_tracker** out) {
  if (out) *out = nullptr;
  return guard([&] {
    require(out, "out_tracker");
    sh_tracker_desc d = read_versioned(desc, "desc", default_tracker_desc());
    uint32_t major = SH_API_VERSION_MAJOR(d.api_version);
    uint32_t minor = SH_API_VERSION_MINOR(d.api_version);
    if (major != SH_VERSION_MAJOR || minor > SH_VERSION_MINOR) {
      throw Error(SH_ERROR_VERSION_MISMATCH,
                  "caller's api_version " + std::to_string(major) + "." + std::to_string(minor) +
                      " does not match the library's " + std::to_string(SH_VERSION_MAJOR) + "." +
                      std::to_string(SH_VERSION_MINOR));
    }
    auto invalid = [](const char* field, int32_t value, const char* type) {
      return Error(SH_ERROR_INVALID_ARGUMENT, std::string("desc->") + field + " is " +
                                                  std::to_string(value) + ", not a valid " + type);
    };
    // The caller's enums, read as integers until they are known to be valid.
    const int32_t convention = steadyhand::raw_enum(d.convention);
    const int32_t mode = steadyhand::raw_enum(d.filter_mode);
    const int32_t level = steadyhand::raw_enum(d.log_level);
    if (!steadyhand::convention_is_valid(convention)) {
      throw invalid("convention", convention, "sh_convention");
    }
    if (mode != SH_FILTER_MODE_OFF && mode != SH_FILTER_MODE_PAPER &&
        mode != SH_FILTER_MODE_IMPROVED) {
      throw invalid("filter_mode", mode, "sh_filter_mode");
    }
    if (level < SH_LOG_DEBUG || level > SH_LOG_NONE) {
      throw invalid("log_level", level, "sh_log_level");
    }
    constexpr uint32_t kKnownFlags = SH_TRACKER_COMPARE_MODES;
    if ((d.flags & ~kKnownFlags) != 0) {
      throw Error(SH_ERROR_INVALID_ARGUMENT, "desc->flags has unknown bits (" +
                                                 std::to_string(d.flags & ~kKnownFlags) +
                                                 "; known: SH_TRACKER_COMPARE_MODES)");
    }
    auto t = std::make_unique<sh_tracker>(d);
    if (!HandleRegistry::insert(t.get(), HandleKind::kTracker)) {
      throw Error(SH_ERROR_LIMIT, "too many live trackers and filters (at most " +
                                      std::to_string(SH_MAX_HANDLES) + ")");
    }
    *out = t.release();
    return SH_OK;
  });
}

SH_API void SH_CALL sh_tracker_destroy(sh_tracker* tracker) {
  // Only the caller that takes the handle out of the registry frees it: a handle that is not
  // live (never created, already destroyed) is left alone without being read.
  if (!tracker || !HandleRegistry::remove(tracker, HandleKind::kTracker)) return;
  try {
    if (tracker->magic != sh_tracker::kMagic) return;  // corrupt: leak rather than crash
    tracker->magic = 0;
    delete tracker;
  } catch (...) {}
}

SH_API sh_result SH_CALL sh_tracker_add_source(sh_tracker* tracker, const char* uri,
                                               sh_source_id* out_source) {
  if (out_source) *out_source = SH_INVALID_ID;
  return guard([&] {
    auto& t = tracker_of(tracker);
    require(uri, "uri");
    sh_source_id id = t.add_source(uri);
    if (out_source) *out_source = id;
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_tracker_remove_source(sh_tracker* tracker, sh_source_id source) {
  return guard([&] {
    tracker_of(tracker).remove_source(source);
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_tracker_start(sh_tracker* tracker) {
  return guard([&] {
    tracker_of(tracker).start();
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_tracker_stop(sh_tracker* tracker) {
  return guard([&] {
    tracker_of(tracker).stop();
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_tracker_step_source(sh_tracker* tracker, sh_source_id source,
                                                uint32_t max_samples, uint32_t* out_samples) {
  if (out_samples) *out_samples = 0;
  return guard([&] {
    uint32_t n = tracker_of(tracker).step_source(source, max_samples);
    if (out_samples) *out_samples = n;
    return SH_OK;
  });
}

SH_API int SH_CALL sh_tracker_is_running(const sh_tracker* tracker) {
  if (!is_live(tracker)) return 0;
  return tracker->impl.running() ? 1 : 0;
}

SH_API int64_t SH_CALL sh_get_time_ns(void) { return steadyhand::monotonic_ns(); }

SH_API sh_result SH_CALL sh_tracker_get_segment_pose(const sh_tracker* tracker, sh_hand hand,
                                                     sh_segment segment, sh_pose* out_pose) {
  return guard([&] {
    const auto& t = tracker_of(tracker);
    check_hand(hand);
    check_segment(segment);
    require(out_pose, "out_pose");
    t.segment_pose(hand, segment, *out_pose);
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_tracker_get_hand_pose(const sh_tracker* tracker, sh_hand hand,
                                                  sh_hand_pose* out_hand) {
  return guard([&] {
    const auto& t = tracker_of(tracker);
    check_hand(hand);
    require(out_hand, "out_hand");
    t.hand_pose(hand, *out_hand);
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_tracker_get_hand_pose_in_mode(const sh_tracker* tracker, sh_hand hand,
                                                          sh_filter_mode mode,
                                                          sh_hand_pose* out_hand) {
  return guard([&] {
    const auto& t = tracker_of(tracker);
    check_hand(hand);
    const int32_t m = steadyhand::raw_enum(mode);
    if (m != SH_FILTER_MODE_OFF && m != SH_FILTER_MODE_PAPER && m != SH_FILTER_MODE_IMPROVED) {
      throw Error(SH_ERROR_INVALID_ARGUMENT,
                  "mode is " + std::to_string(m) + ", not a valid sh_filter_mode");
    }
    require(out_hand, "out_hand");
    t.hand_pose_in_mode(hand, static_cast<sh_filter_mode>(m), *out_hand);
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_tracker_get_segment_truth(const sh_tracker* tracker, sh_hand hand,
                                                      sh_segment segment, sh_pose* out_pose) {
  return guard([&] {
    const auto& t = tracker_of(tracker);
    check_hand(hand);
    check_segment(segment);
    require(out_pose, "out_pose");
    t.segment_pose(hand, segment, *out_pose, true);
    if (out_pose->flags == 0)
      throw Error(SH_ERROR_NOT_READY, "no ground truth is known for this hand");
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_tracker_get_hand_truth(const sh_tracker* tracker, sh_hand hand,
                                                   sh_hand_pose* out_hand) {
  return guard([&] {
    const auto& t = tracker_of(tracker);
    check_hand(hand);
    require(out_hand, "out_hand");
    t.hand_pose(hand, *out_hand, true);
    for (const sh_pose& p : out_hand->segments) {
      if (p.flags != 0) return SH_OK;
    }
    throw Error(SH_ERROR_NOT_READY, "no ground truth is known for this hand");
  });
}

SH_API sh_result SH_CALL sh_tracker_enumerate_channels(const sh_tracker* tracker, uint32_t capacity,
                                                       uint32_t* out_count, sh_channel_info* out) {
  return guard([&] {
    const auto& t = tracker_of(tracker);
    require(out_count, "out_count");
    if (capacity > 0) require(out, "out_channels");
    write_channel_infos(t.channels(), capacity, out_count, out);
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_tracker_bind_channel(sh_tracker* tracker, sh_channel_id channel,
                                                 sh_hand hand, sh_segment segment) {
  return guard([&] {
    auto& t = tracker_of(tracker);
    if (segment == SH_SEGMENT_NONE) {
      t.bind_channel(channel, SH_HAND_COUNT, segment);  // unbind: the hand is ignored
      return SH_OK;
    }
    check_hand(hand);
    check_segment(segment);
    t.bind_channel(channel, hand, segment);
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_tracker_get_channel_state(const sh_tracker* tracker,
                                                      sh_channel_id channel,
                                                      sh_channel_state* out) {
  return guard([&] {
    const auto& t = tracker_of(tracker);
    require(out, "out_state");
    check_struct_size(*out, "out_state");
    sh_channel_state st;
    t.channel_state(channel, st);
    write_versioned(out, st, "out_state");
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_tracker_get_channel_statistics(const sh_tracker* tracker,
                                                           sh_channel_id channel,
                                                           sh_channel_statistics* out) {
  return guard([&] {
    const auto& t = tracker_of(tracker);
    require(out, "out_stats");
    check_struct_size(*out, "out_stats");
    sh_channel_statistics st;
    t.channel_statistics(channel, st);
    write_versioned(out, st, "out_stats");
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_tracker_reset_channel_statistics(sh_tracker* tracker,
                                                             sh_channel_id channel) {
  return guard([&] {
    tracker_of(tracker).reset_channel_statistics(channel);
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_tracker_add_output(sh_tracker* tracker, const char* uri,
                                               sh_output_id* out) {
  if (out) *out = SH_INVALID_ID;
  return guard([&] {
    tracker_of(tracker);
    require(uri, "uri");
    require(out, "out_output");
    *out = tracker->outputs.add(uri);
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_tracker_remove_output(sh_tracker* tracker, sh_output_id output) {
  return guard([&] {
    tracker_of(tracker);
    tracker->outputs.remove(output);
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_tracker_get_output_status(const sh_tracker* tracker,
                                                      sh_output_id output, sh_output_status* out) {
  return guard([&] {
    tracker_of(tracker);
    require(out, "out_status");
    check_struct_size(*out, "out_status");
    sh_output_status st{};
    tracker->outputs.status(output, st);
    write_versioned(out, st, "out_status");
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_tracker_get_source_status(const sh_tracker* tracker,
                                                      sh_source_id source, sh_source_status* out) {
  return guard([&] {
    const auto& t = tracker_of(tracker);
    require(out, "out_status");
    check_struct_size(*out, "out_status");
    sh_source_status st{};
    st.struct_size = sizeof(st);
    t.source_status(source, st);
    write_versioned(out, st, "out_status");
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_tracker_poll_event(sh_tracker* tracker, sh_event* out) {
  return guard([&] {
    auto& t = tracker_of(tracker);
    require(out, "out_event");
    if (t.poll_event(*out)) return SH_OK;
    *out = sh_event{};
    return SH_EVENT_UNAVAILABLE;
  });
}

SH_API sh_result SH_CALL sh_tracker_calibrate_flat_hand(sh_tracker* tracker, sh_hand hand,
                                                        int set_heading) {
  return guard([&] {
    auto& t = tracker_of(tracker);
    check_hand(hand);
    t.calibrate_flat_hand(hand, set_heading != 0);
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_tracker_align_heading_to_rigid_body(sh_tracker* tracker, sh_hand hand) {
  return guard([&] {
    auto& t = tracker_of(tracker);
    check_hand(hand);
    t.align_heading_to_rigid_body(hand);
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_tracker_reset_calibration(sh_tracker* tracker, sh_hand hand) {
  return guard([&] {
    auto& t = tracker_of(tracker);
    check_hand(hand);
    t.reset_calibration(hand);
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_tracker_set_mounting(sh_tracker* tracker, sh_channel_id channel,
                                                 const sh_quat* q) {
  return guard([&] {
    auto& t = tracker_of(tracker);
    require(q, "segment_to_sensor");
    t.set_mounting(channel, steadyhand::from_sh(*q));
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_tracker_get_mounting(const sh_tracker* tracker, sh_channel_id channel,
                                                 sh_quat* out) {
  return guard([&] {
    const auto& t = tracker_of(tracker);
    require(out, "out");
    *out = steadyhand::to_sh(t.mounting(channel));
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_tracker_set_heading_alignment(sh_tracker* tracker, float yaw_rad) {
  return guard([&] {
    tracker_of(tracker).set_heading(yaw_rad);
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_tracker_get_heading_alignment(const sh_tracker* tracker, float* out) {
  return guard([&] {
    const auto& t = tracker_of(tracker);
    require(out, "out_yaw_rad");
    *out = static_cast<float>(t.heading());
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_tracker_save_calibration(const sh_tracker* tracker, const char* path) {
  return guard([&] {
    const auto& t = tracker_of(tracker);
    require(path, "path");
    t.save_calibration(path);
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_tracker_load_calibration(sh_tracker* tracker, const char* path) {
  return guard([&] {
    auto& t = tracker_of(tracker);
    require(path, "path");
    t.load_calibration(path);
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_tracker_set_bone_length(sh_tracker* tracker, sh_hand hand,
                                                    sh_segment segment, float length_m) {
  return guard([&] {
    auto& t = tracker_of(tracker);
    check_hand(hand);
    check_segment(segment);
    t.set_bone_length(hand, segment, length_m);
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_tracker_get_bone_length(const sh_tracker* tracker, sh_hand hand,
                                                    sh_segment segment, float* out) {
  return guard([&] {
    const auto& t = tracker_of(tracker);
    check_hand(hand);
    check_segment(segment);
    require(out, "out_length_m");
    *out = static_cast<float>(t.bone_length(hand, segment));
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_tracker_set_hand_anchor(sh_tracker* tracker, sh_hand hand,
                                                    const sh_vec3* p) {
  return guard([&] {
    auto& t = tracker_of(tracker);
    check_hand(hand);
    require(p, "position_m");
    t.set_anchor(hand, steadyhand::from_sh(*p));
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_tracker_set_flex_thresholds(sh_tracker* tracker, float begin_rad,
                                                        float end_rad) {
  return guard([&] {
    tracker_of(tracker).set_flex_thresholds(begin_rad, end_rad);
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_tracker_set_timeouts(sh_tracker* tracker, double stale_s,
                                                 double lost_s) {
  return guard([&] {
    tracker_of(tracker).set_timeouts(stale_s, lost_s);
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_tracker_start_recording(sh_tracker* tracker, const char* path,
                                                    const char* metadata_json) {
  return guard([&] {
    auto& t = tracker_of(tracker);
    require(path, "path");
    if (!*path) throw Error(SH_ERROR_INVALID_ARGUMENT, "path is empty");
    tracker->recording.open(path, metadata_json ? metadata_json : "");
    t.describe([&](const steadyhand::TapState& state) { tracker->recording.begin(state); });
    t.logger().log(SH_LOG_INFO, std::string("recording to '") + path + "'");
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_tracker_stop_recording(sh_tracker* tracker) {
  return guard([&] {
    tracker_of(tracker);
    tracker->recording.stop();
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_tracker_get_recording_status(const sh_tracker* tracker,
                                                         sh_recording_status* out) {
  return guard([&] {
    tracker_of(tracker);
    require(out, "out_status");
    check_struct_size(*out, "out_status");
    sh_recording_status st{};
    st.struct_size = sizeof(st);
    tracker->recording.status(st);
    write_versioned(out, st, "out_status");
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_tracker_get_recorded_samples(const sh_tracker* tracker,
                                                         sh_source_id source, uint64_t* out) {
  return guard([&] {
    const auto& t = tracker_of(tracker);
    require(out, "out_samples");
    *out = tracker->recording.source_samples(t.source_index(source));
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_tracker_set_filter_params(sh_tracker* tracker,
                                                      const sh_filter_params* params) {
  return guard([&] {
    auto& t = tracker_of(tracker);
    sh_filter_params p = read_versioned(params, "params", steadyhand::default_abi_filter_params());
    t.set_filter_params(p);
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_tracker_get_filter_params(const sh_tracker* tracker,
                                                      sh_filter_params* out) {
  return guard([&] {
    const auto& t = tracker_of(tracker);
    require(out, "out_params");
    write_versioned(out, t.filter_params(), "out_params");
    return SH_OK;
  });
}

}  // extern "C"
