// The tracker's side of recording: the metadata records (session, sources, channels,
// calibration) as JSON, the raw-sample hooks called from SourceHost, and the recorded
// calibration that replay applies. Format: docs/recording.md.
#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "filter/filter_params_map.hpp"
#include "base/clock.hpp"
#include "base/error.hpp"
#include "base/names.hpp"
#include "base/unit_quaternion.hpp"
#include "core/source_host.hpp"
#include "core/tracker.hpp"
#include "record/meta.hpp"

namespace steadyhand {

using nlohmann::json;

namespace {
json hand_json(sh_hand h) {
  if (h == SH_HAND_LEFT) return "left";
  if (h == SH_HAND_RIGHT) return "right";
  return nullptr;
}
json segment_json(sh_segment s) {
  const char* n = segment_name(s);
  return n ? json(n) : json(nullptr);
}
}  // namespace

std::string Tracker::session_json() const {
  json j;
  j["format"] = "steadyhand-recording";
  j["library_version"] = SH_VERSION_STRING;
  j["started_host_ns"] = monotonic_ns();
  const char* conv[] = {"yup", "unity", "enu"};
  j["convention"] = conv[convention_];
  j["filter"] = record::filter_params_to_json(filter_params_);
  GlobalConfig g;
  global_.load(g);
  j["stale_s"] = ns_to_seconds(g.stale_ns);
  j["lost_s"] = ns_to_seconds(g.lost_ns);
  j["flex_begin_rad"] = flex_begin_rad_.load();
  j["flex_end_rad"] = flex_end_rad_.load();
  json hands = json::object();
  for (int h = 0; h < SH_HAND_COUNT; ++h) {
    HandConfig c;
    hand_config_[h].load(c);
    json bones = json::object();
    for (int s = 0; s < SH_SEGMENT_COUNT; ++s) {
      if (c.bone_length_m[s] > 0) bones[segment_name(s)] = c.bone_length_m[s];
    }
    hands[h == SH_HAND_LEFT ? "left" : "right"] = {
        {"bone_length_m", bones}, {"anchor_yup_m", {c.anchor_yup[0], c.anchor_yup[1], c.anchor_yup[2]}}};
  }
  j["hands"] = hands;
  return j.dump();
}

std::string Tracker::source_json_locked(const SourceHost& host) const {
  std::string device, firmware;
  host.identity(device, firmware);
  json j;
  j["id"] = host.id();
  j["uri"] = host.uri();
  j["clock"] = host.has_own_clock() ? "source" : "host";
  j["device"] = device;
  j["firmware"] = firmware;
  return j.dump();
}

std::string Tracker::channel_json_locked(int slot) const {
  const ChannelSlot& s = slots_[slot];
  json j;
  j["id"] = s.id;
  int si = s.source_index.load();
  j["source"] = nullptr;
  for (const auto& src : sources_) {
    if (src->index() == si) j["source"] = src->id();
  }
  j["kind"] = record::channel_kind_name(s.desc.kind);
  j["name"] = s.desc.name;
  j["serial"] = s.desc.serial;
  j["hand"] = hand_json(s.hand);
  j["segment"] = segment_json(s.segment);
  ChannelConfig cfg;
  s.config.load(cfg);
  j["mounting_xyzw"] = {cfg.mount[0], cfg.mount[1], cfg.mount[2], cfg.mount[3]};
  j["marker_to_wrist_m"] = {cfg.marker_to_wrist[0], cfg.marker_to_wrist[1], cfg.marker_to_wrist[2]};
  if (s.filter) j["filter"] = record::filter_params_to_json(s.filter_abi);
  return j.dump();
}

std::string Tracker::calibration_json_locked() const {
  json j;
  GlobalConfig g;
  global_.load(g);
  j["heading_alignment_rad"] = g.heading_rad;
  json mounts = json::object();
  for (int i = 0; i < SH_MAX_CHANNELS; ++i) {
    const ChannelSlot& s = slots_[i];
    if (!s.in_use.load() || s.desc.kind != SH_CHANNEL_IMU) continue;
    ChannelConfig cfg;
    s.config.load(cfg);
    mounts[std::to_string(s.id)] = {cfg.mount[0], cfg.mount[1], cfg.mount[2], cfg.mount[3]};
  }
  j["mounting_xyzw"] = mounts;
  return j.dump();
}

void Tracker::record_channel_locked(int slot) {
  std::string text = channel_json_locked(slot);
  recorder_.submit(record::kChannel, text.data(), text.size());
}

void Tracker::record_calibration_locked() {
  std::string text = calibration_json_locked();
  recorder_.submit(record::kCalibration, text.data(), text.size());
}

void Tracker::record_calibration() {
  if (!recorder_.active()) return;
  std::lock_guard<std::mutex> lock(registry_mu_);
  record_calibration_locked();
}

void Tracker::record_source(const SourceHost& host) {
  if (!recorder_.active()) return;
  std::string text = source_json_locked(host);
  recorder_.submit(record::kSource, text.data(), text.size());
}

void Tracker::start_recording(const std::string& path, const std::string& metadata_json) {
  json meta = json::object();
  if (!metadata_json.empty()) {
    meta = json::parse(metadata_json, nullptr, false);
    if (meta.is_discarded() || !meta.is_object()) {
      throw Error(SH_ERROR_INVALID_ARGUMENT, "metadata_json is not a JSON object: '" + metadata_json + "'");
    }
  }
  if (recorder_.open_or_active()) {
    throw Error(SH_ERROR_INVALID_STATE, "a recording is already running; stop it first");
  }
  recorder_.open(path, [this](sh_result code, const std::string& message) {
    sh_event e{};
    e.type = SH_EVENT_RECORDING_ERROR;
    e.hand = SH_HAND_COUNT;
    e.source = SH_INVALID_ID;
    e.channel = SH_INVALID_ID;
    e.timestamp_ns = monotonic_ns();
    e.result = code;
    emit(e);
    logger_.log(SH_LOG_ERROR, message);
  });
  // The leading records and the activation happen under the registry lock, which orders
  // them with channel registration: every channel's record precedes its first sample.
  std::vector<uint8_t> leading;
  json session = json::parse(session_json());
  session["metadata"] = meta;
  std::string text = session.dump();
  record::append_record(leading, record::kSession, text.data(), text.size());
  std::lock_guard<std::mutex> lock(registry_mu_);
  for (const auto& src : sources_) {
    text = source_json_locked(*src);
    record::append_record(leading, record::kSource, text.data(), text.size());
  }
  for (int i = 0; i < SH_MAX_CHANNELS; ++i) {
    if (!slots_[i].in_use.load()) continue;
    text = channel_json_locked(i);
    record::append_record(leading, record::kChannel, text.data(), text.size());
  }
  text = calibration_json_locked();
  record::append_record(leading, record::kCalibration, text.data(), text.size());
  recorder_.activate(leading);
  logger_.log(SH_LOG_INFO, "recording to '" + path + "'");
}

void Tracker::stop_recording() {
  sh_recording_status st{};
  recorder_.status(st);
  json end;
  end["stopped_host_ns"] = monotonic_ns();
  end["samples"] = st.samples;
  end["dropped_samples"] = st.dropped_samples;
  std::string text = end.dump();
  recorder_.stop(std::vector<uint8_t>(text.begin(), text.end()));
}

uint64_t Tracker::recorded_samples(sh_source_id source) const {
  std::lock_guard<std::mutex> lock(registry_mu_);
  SourceHost* h = find_source(source);
  if (!h) throw Error(SH_ERROR_NOT_FOUND, "no source with id " + std::to_string(source));
  return recorder_.source_samples(h->index());
}

void Tracker::record_imu(int source_index, int slot, const ImuSample& sample) {
  if (!recorder_.active()) return;
  record::ImuRecord r;
  r.channel = slots_[slot].id;
  r.arrival_ns = source_now_ns(source_index);
  r.sample = sample;
  uint8_t payload[record::kMaxSamplePayload];
  size_t n = record::encode_imu(r, payload);
  recorder_.submit(record::kImu, payload, n, source_index);
}

void Tracker::record_position(int source_index, int slot, const PositionSample& sample) {
  if (!recorder_.active()) return;
  record::PositionRecord r;
  r.channel = slots_[slot].id;
  r.arrival_ns = source_now_ns(source_index);
  r.sample = sample;
  uint8_t payload[record::kMaxSamplePayload];
  size_t n = record::encode_position(r, payload);
  recorder_.submit(record::kPosition, payload, n, source_index);
}

void Tracker::apply_recorded_mounting(int slot, const double q[4]) {
  Eigen::Quaterniond m(q[3], q[0], q[1], q[2]);
  if (!is_unit_quaternion(m)) return;  // validated by replay
  {
    std::lock_guard<std::mutex> lock(registry_mu_);
    ChannelConfig cfg;
    slots_[slot].config.load(cfg);
    std::copy(q, q + 4, cfg.mount);
    slots_[slot].config.store(cfg);
    if (recorder_.active()) record_calibration_locked();
  }
}

void Tracker::apply_recorded_heading(double yaw_rad) {
  if (std::isfinite(yaw_rad)) set_heading(yaw_rad);
}

void Tracker::set_filter_params(const sh_filter_params& params) {
  const FilterParams mapped = filter_params_from_abi(params);  // validates
  if (running()) {
    throw Error(SH_ERROR_INVALID_STATE, "filter parameters can only be changed while the tracker is stopped");
  }
  std::lock_guard<std::mutex> lock(registry_mu_);
  filter_params_ = params;
  for (ChannelSlot& s : slots_) {
    if (s.in_use.load() && s.filter && !s.desc.has_filter_params) {
      s.filter->set_params(mapped);
      s.filter_abi = params;
    }
  }
}

sh_filter_params Tracker::filter_params() const {
  std::lock_guard<std::mutex> lock(registry_mu_);
  return filter_params_;
}

}  // namespace steadyhand
