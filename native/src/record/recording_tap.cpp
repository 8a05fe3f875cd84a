#include "record/recording_tap.hpp"

#include "base/clock.hpp"
#include "base/error.hpp"
#include "base/names.hpp"
#include "record/format.hpp"
#include "record/meta.hpp"

namespace steadyhand::record {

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

template <size_t N>
json array_json(const double (&v)[N]) {
  json a = json::array();
  for (double x : v) a.push_back(x);
  return a;
}

/// One raw sample, encoded, queued toward its source's count.
template <typename Record, typename Sample, typename Encode>
void submit_sample(Recorder& recorder, uint16_t type, Encode encode, int source_index,
                   sh_channel_id channel, int64_t arrival_ns, const Sample& sample) {
  if (!recorder.active()) return;
  Record r;
  r.channel = channel;
  r.arrival_ns = arrival_ns;
  r.sample = sample;
  uint8_t payload[kMaxSamplePayload];
  size_t n = encode(r, payload);
  recorder.submit(type, payload, n, source_index);
}

}  // namespace

json session_json(const TapSession& s, const json& metadata) {
  json j;
  j["format"] = "steadyhand-recording";
  j["library_version"] = SH_VERSION_STRING;
  j["started_host_ns"] = monotonic_ns();
  const char* conv[] = {"yup", "unity", "enu"};
  j["convention"] = conv[s.convention];
  j["filter"] = filter_params_to_json(s.filter);
  j["stale_s"] = s.stale_s;
  j["lost_s"] = s.lost_s;
  j["flex_begin_rad"] = s.flex_begin_rad;
  j["flex_end_rad"] = s.flex_end_rad;
  json hands = json::object();
  for (int h = 0; h < SH_HAND_COUNT; ++h) {
    const TapSession::Hand& c = s.hands[h];
    json bones = json::object();
    for (int k = 0; k < SH_SEGMENT_COUNT; ++k) {
      if (c.bone_length_m[k] > 0) bones[segment_name(k)] = c.bone_length_m[k];
    }
    hands[h == SH_HAND_LEFT ? "left" : "right"] = {{"bone_length_m", bones},
                                                   {"anchor_yup_m", array_json(c.anchor_yup_m)}};
  }
  j["hands"] = hands;
  j["metadata"] = metadata;
  return j;
}

json source_json(const TapSource& s) {
  json j;
  j["id"] = s.id;
  j["uri"] = s.uri;
  j["clock"] = s.own_clock ? "source" : "host";
  j["device"] = s.device;
  j["firmware"] = s.firmware;
  return j;
}

json channel_json(const TapChannel& c) {
  json j;
  j["id"] = c.id;
  j["source"] = c.source == SH_INVALID_ID ? json(nullptr) : json(c.source);
  j["kind"] = channel_kind_name(c.kind);
  j["name"] = c.name;
  j["serial"] = c.serial;
  j["hand"] = hand_json(c.hand);
  j["segment"] = segment_json(c.segment);
  j["mounting_xyzw"] = array_json(c.mount_xyzw);
  j["marker_to_wrist_m"] = array_json(c.marker_to_wrist_m);
  if (c.has_filter) j["filter"] = filter_params_to_json(c.filter);
  return j;
}

json calibration_json(const TapCalibration& c) {
  json j;
  j["heading_alignment_rad"] = c.heading_rad;
  json mounts = json::object();
  for (const auto& [id, q] : c.mounts_xyzw) mounts[std::to_string(id)] = {q[0], q[1], q[2], q[3]};
  j["mounting_xyzw"] = mounts;
  return j;
}

void RecordingTap::open(const std::string& path, const std::string& metadata_json) {
  json meta = json::object();
  if (!metadata_json.empty()) {
    meta = json::parse(metadata_json, nullptr, false);
    if (meta.is_discarded() || !meta.is_object()) {
      throw Error(SH_ERROR_INVALID_ARGUMENT,
                  "metadata_json is not a JSON object: '" + metadata_json + "'");
    }
  }
  if (recorder_.open_or_active()) {
    throw Error(SH_ERROR_INVALID_STATE, "a recording is already running; stop it first");
  }
  recorder_.open(path, on_error_);
  metadata_ = std::move(meta);
}

void RecordingTap::begin(const TapState& state) {
  std::vector<uint8_t> leading;
  auto add = [&](uint16_t type, const json& j) {
    std::string text = j.dump();
    append_record(leading, type, text.data(), text.size());
  };
  add(kSession, session_json(state.session, metadata_));
  for (const TapSource& s : state.sources) add(kSource, source_json(s));
  for (const TapChannel& c : state.channels) add(kChannel, channel_json(c));
  add(kCalibration, calibration_json(state.calibration));
  recorder_.activate(leading);
}

void RecordingTap::stop() {
  sh_recording_status st{};
  recorder_.status(st);
  json end;
  end["stopped_host_ns"] = monotonic_ns();
  end["samples"] = st.samples;
  end["dropped_samples"] = st.dropped_samples;
  std::string text = end.dump();
  recorder_.stop(std::vector<uint8_t>(text.begin(), text.end()));
}

void RecordingTap::submit_json(uint16_t type, const json& j) {
  std::string text = j.dump();
  recorder_.submit(type, text.data(), text.size());
}

void RecordingTap::imu(int source_index, sh_channel_id channel, int64_t arrival_ns,
                       const ImuSample& sample) {
  submit_sample<ImuRecord>(recorder_, kImu, encode_imu, source_index, channel, arrival_ns, sample);
}

void RecordingTap::position(int source_index, sh_channel_id channel, int64_t arrival_ns,
                            const PositionSample& sample) {
  submit_sample<PositionRecord>(recorder_, kPosition, encode_position, source_index, channel,
                                arrival_ns, sample);
}

void RecordingTap::source_changed(const TapSource& source) {
  if (recorder_.active()) submit_json(kSource, source_json(source));
}

void RecordingTap::channel_changed(const TapChannel& channel) {
  if (recorder_.active()) submit_json(kChannel, channel_json(channel));
}

void RecordingTap::calibration_changed(const TapCalibration& calibration) {
  if (recorder_.active()) submit_json(kCalibration, calibration_json(calibration));
}

}  // namespace steadyhand::record
