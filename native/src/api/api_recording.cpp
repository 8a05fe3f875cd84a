// C shims: reading recordings (sh_recording_*): the record layer's index behind a handle.
#include <algorithm>
#include <memory>

#include "api/api_common.hpp"
#include "record/recording_index.hpp"

using steadyhand::Error;
using namespace steadyhand::api;

/// A recording in memory. Never changes after sh_recording_open: any thread may read it.
struct sh_recording {
  static constexpr uint64_t kMagic = 0x534852454144494Eull;  // "SHREADIN"
  uint64_t magic = kMagic;
  steadyhand::record::RecordingIndex index;
  std::vector<sh_channel_info> channels;
};

static_assert(alignof(sh_recording) >= 8, "handles must be 8-aligned");

namespace {

const sh_recording& recording_of(const sh_recording* r) {
  if (!r) throw Error(SH_ERROR_INVALID_HANDLE, "recording is NULL");
  if (!HandleRegistry::contains(r, HandleKind::kRecording)) {
    throw Error(SH_ERROR_INVALID_HANDLE,
                "not a live recording handle (closed, or not made by sh_recording_open)");
  }
  if (r->magic != sh_recording::kMagic) {
    throw Error(SH_ERROR_INVALID_HANDLE,
                "corrupt recording handle (its magic word is overwritten)");
  }
  return *r;
}

sh_channel_info info_of(const steadyhand::record::ChannelIdentity& c) {
  sh_channel_info i{};
  i.struct_size = sizeof i;
  i.id = c.id;
  i.source = c.source;
  i.kind = c.kind;
  i.hand = c.hand;
  i.segment = c.segment;
  std::snprintf(i.name, sizeof i.name, "%s", c.name.c_str());
  std::snprintf(i.serial, sizeof i.serial, "%s", c.serial.c_str());
  return i;
}

sh_vec3 v3(const Eigen::Vector3f& v) { return sh_vec3{v.x(), v.y(), v.z()}; }
sh_quat q4(const Eigen::Quaternionf& q) { return sh_quat{q.x(), q.y(), q.z(), q.w()}; }

sh_recorded_imu_sample to_abi(const steadyhand::record::ImuRecord& r) {
  sh_recorded_imu_sample o{};
  const auto& s = r.sample;
  o.time_ns = s.time_ns;
  o.device_time_ns = s.device_time_ns;
  o.arrival_ns = r.arrival_ns;
  o.device_sequence = s.device_sequence;
  o.gyro_rad_s = v3(s.gyro_rad_s);
  o.accel_m_s2 = v3(s.accel_m_s2);
  o.mag_uT = s.has_mag ? v3(s.mag_uT) : sh_vec3{0, 0, 0};
  o.flags = (s.has_mag ? uint32_t{SH_RECORDED_HAS_MAG} : 0u) |
            (s.has_truth ? uint32_t{SH_RECORDED_HAS_TRUTH} : 0u);
  o.truth = s.has_truth ? q4(s.truth) : sh_quat{0, 0, 0, 1};
  o.bias_truth_rad_s = s.has_truth ? v3(s.bias_truth_rad_s) : sh_vec3{0, 0, 0};
  return o;
}

sh_recorded_position_sample to_abi(const steadyhand::record::PositionRecord& r) {
  sh_recorded_position_sample o{};
  const auto& s = r.sample;
  o.time_ns = s.time_ns;
  o.device_time_ns = s.device_time_ns;
  o.arrival_ns = r.arrival_ns;
  o.device_sequence = s.device_sequence;
  o.position_m = v3(s.position_m);
  o.flags = (s.tracked ? uint32_t{SH_RECORDED_TRACKED} : 0u) |
            (s.has_orientation ? uint32_t{SH_RECORDED_HAS_ORIENTATION} : 0u) |
            (s.has_truth ? uint32_t{SH_RECORDED_HAS_TRUTH} : 0u);
  o.orientation = s.has_orientation ? q4(s.orientation) : sh_quat{0, 0, 0, 1};
  o.position_truth_m = s.has_truth ? v3(s.position_truth_m) : sh_vec3{0, 0, 0};
  return o;
}

const steadyhand::record::ChannelIdentity& channel_of(const sh_recording& r, sh_channel_id id,
                                                      bool imu) {
  for (const auto& c : r.index.channels) {
    if (c.id != id) continue;
    if ((c.kind == SH_CHANNEL_IMU) != imu) {
      throw Error(SH_ERROR_NOT_FOUND, "channel " + std::to_string(id) + " is " +
                                          (imu ? "not an IMU channel" : "an IMU channel") +
                                          (imu ? " (use sh_recording_get_position_samples)"
                                               : " (use sh_recording_get_imu_samples)"));
    }
    return c;
  }
  throw Error(SH_ERROR_NOT_FOUND, "the recording has no channel " + std::to_string(id));
}

template <typename Rec, typename Out>
void copy_samples(const std::map<uint32_t, std::vector<Rec>>& by_channel, sh_channel_id channel,
                  uint64_t first, uint32_t capacity, uint32_t* out_count, uint64_t* out_total,
                  Out* out) {
  require(out_count, "out_count");
  if (capacity > 0) require(out, "out_samples");
  *out_count = 0;
  auto it = by_channel.find(channel);
  const size_t total = it == by_channel.end() ? 0 : it->second.size();
  if (out_total) *out_total = total;
  if (first >= total) return;
  const size_t n = std::min<size_t>(capacity, total - static_cast<size_t>(first));
  for (size_t i = 0; i < n; ++i) out[i] = to_abi(it->second[static_cast<size_t>(first) + i]);
  *out_count = static_cast<uint32_t>(n);
}

}  // namespace

extern "C" {

SH_API sh_result SH_CALL sh_recording_open(const char* path, sh_recording** out) {
  if (out) *out = nullptr;
  return guard([&] {
    require(path, "path");
    require(out, "out_recording");
    auto r = std::make_unique<sh_recording>();
    r->index = steadyhand::record::index_recording(path);
    for (const auto& c : r->index.channels) r->channels.push_back(info_of(c));
    if (!HandleRegistry::insert(r.get(), HandleKind::kRecording)) {
      throw Error(SH_ERROR_LIMIT,
                  "too many live handles (at most " + std::to_string(SH_MAX_HANDLES) + ")");
    }
    *out = r.release();
    return SH_OK;
  });
}

SH_API void SH_CALL sh_recording_close(sh_recording* recording) {
  if (!recording || !HandleRegistry::remove(recording, HandleKind::kRecording)) return;
  recording->magic = 0;
  delete recording;
}

SH_API sh_result SH_CALL sh_recording_get_info(const sh_recording* recording,
                                               sh_recording_info* out) {
  return guard([&] {
    const sh_recording& r = recording_of(recording);
    require(out, "out_info");
    check_struct_size(*out, "out_info");
    sh_recording_info info{};
    info.struct_size = sizeof info;
    info.format_version = r.index.version;
    info.channel_count = static_cast<uint32_t>(r.index.channels.size());
    info.damage_count = static_cast<uint32_t>(r.index.issues.size());
    info.records = r.index.records;
    for (const auto& [id, v] : r.index.imu) info.imu_samples += v.size();
    for (const auto& [id, v] : r.index.position) info.position_samples += v.size();
    for (const auto& issue : r.index.issues) info.damaged_bytes += issue.length;
    info.malformed_samples = r.index.malformed_samples;
    info.complete = r.index.complete ? 1 : 0;
    write_versioned(out, info, "out_info");
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_recording_get_metadata(const sh_recording* recording, char* buffer,
                                                   uint32_t capacity, uint32_t* out_size) {
  return guard([&] {
    const sh_recording& r = recording_of(recording);
    require(out_size, "out_size");
    if (capacity > 0) require(buffer, "buffer");
    const std::string& text = r.index.session_json;
    *out_size = static_cast<uint32_t>(text.size() + 1);
    if (capacity < text.size() + 1) {
      throw Error(SH_ERROR_SIZE_INSUFFICIENT, "capacity " + std::to_string(capacity) + " < " +
                                                  std::to_string(text.size() + 1) + " bytes");
    }
    std::memcpy(buffer, text.c_str(), text.size() + 1);
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_recording_enumerate_channels(const sh_recording* recording,
                                                         uint32_t capacity, uint32_t* out_count,
                                                         sh_channel_info* out) {
  return guard([&] {
    write_channel_infos(recording_of(recording).channels, capacity, out_count, out);
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_recording_get_imu_samples(const sh_recording* recording,
                                                      sh_channel_id channel, uint64_t first,
                                                      uint32_t capacity, uint32_t* out_count,
                                                      uint64_t* out_total,
                                                      sh_recorded_imu_sample* out) {
  if (out_count) *out_count = 0;
  return guard([&] {
    const sh_recording& r = recording_of(recording);
    channel_of(r, channel, true);
    copy_samples(r.index.imu, channel, first, capacity, out_count, out_total, out);
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_recording_get_position_samples(const sh_recording* recording,
                                                           sh_channel_id channel, uint64_t first,
                                                           uint32_t capacity, uint32_t* out_count,
                                                           uint64_t* out_total,
                                                           sh_recorded_position_sample* out) {
  if (out_count) *out_count = 0;
  return guard([&] {
    const sh_recording& r = recording_of(recording);
    channel_of(r, channel, false);
    copy_samples(r.index.position, channel, first, capacity, out_count, out_total, out);
    return SH_OK;
  });
}

SH_API sh_result SH_CALL sh_recording_get_damage(const sh_recording* recording, uint32_t index,
                                                 sh_recording_damage* out) {
  return guard([&] {
    const sh_recording& r = recording_of(recording);
    require(out, "out_damage");
    if (index >= r.index.issues.size()) {
      throw Error(SH_ERROR_NOT_FOUND, "damage " + std::to_string(index) + " of " +
                                          std::to_string(r.index.issues.size()));
    }
    const auto& issue = r.index.issues[index];
    *out = sh_recording_damage{issue.offset, issue.length, issue.at_end ? 1u : 0u, 0u};
    return SH_OK;
  });
}

}  // extern "C"
