#include "record/recording_index.hpp"

#include "base/error.hpp"
#include "base/names.hpp"
#include "record/meta.hpp"

namespace steadyhand::record {

using nlohmann::json;

ChannelIdentity channel_identity_from_json(const json& j) {
  auto bad = [](const std::string& why) { throw Error(SH_ERROR_FORMAT, "channel record: " + why); };
  if (!j.is_object() || !j.contains("id") || !j["id"].is_number_unsigned()) bad("missing \"id\"");
  ChannelIdentity c;
  c.id = j["id"].get<uint32_t>();
  if (j.contains("source") && j["source"].is_number_unsigned()) {
    c.source = j["source"].get<uint32_t>();
  }
  const int kind =
      j.contains("kind") && j["kind"].is_string() ? channel_kind_from_name(j["kind"]) : -1;
  if (kind < 0) bad("missing or unknown \"kind\"");
  c.kind = static_cast<sh_channel_kind>(kind);
  if (j.contains("name") && j["name"].is_string()) c.name = j["name"].get<std::string>();
  if (j.contains("serial") && j["serial"].is_string()) c.serial = j["serial"].get<std::string>();
  if (j.contains("hand") && j["hand"].is_string()) {
    const std::string h = j["hand"];
    if (h == "left") {
      c.hand = SH_HAND_LEFT;
    } else if (h == "right") {
      c.hand = SH_HAND_RIGHT;
    } else {
      bad("unknown \"hand\" '" + h + "'");
    }
  }
  if (j.contains("segment") && j["segment"].is_string()) {
    const int s = segment_from_name(j["segment"].get<std::string>().c_str());
    if (s < 0) bad("unknown \"segment\"");
    c.segment = static_cast<sh_segment>(s);
  }
  if (c.hand == SH_HAND_COUNT || c.segment == SH_SEGMENT_NONE) {
    c.hand = SH_HAND_COUNT;
    c.segment = SH_SEGMENT_NONE;
  }
  return c;
}

RecordingIndex index_recording(const std::string& path) {
  Reader reader(path);
  RecordingIndex ix;
  ix.version = reader.version();
  std::map<uint32_t, size_t> where;
  Record rec;
  while (reader.next(rec)) {
    ++ix.records;
    ix.complete = false;
    switch (rec.type) {
      case kSession:
        if (ix.session_json.empty()) ix.session_json = rec.text();
        break;
      case kChannel: {
        json j = json::parse(rec.payload.begin(), rec.payload.end(), nullptr, false);
        ChannelIdentity c;
        try {
          c = channel_identity_from_json(j);
        } catch (const Error& e) {
          throw Error(SH_ERROR_FORMAT, "recording '" + path + "', byte " +
                                           std::to_string(rec.offset) + ": " + e.what());
        }
        auto it = where.find(c.id);
        if (it == where.end()) {
          where[c.id] = ix.channels.size();
          ix.channels.push_back(c);
        } else {
          ix.channels[it->second] = c;
        }
        break;
      }
      case kImu: {
        ImuRecord r;
        if (decode_imu(rec.payload.data(), rec.payload.size(), r)) {
          ix.imu[r.channel].push_back(r);
        } else {
          ++ix.malformed_samples;
        }
        break;
      }
      case kPosition: {
        PositionRecord r;
        if (decode_position(rec.payload.data(), rec.payload.size(), r)) {
          ix.position[r.channel].push_back(r);
        } else {
          ++ix.malformed_samples;
        }
        break;
      }
      case kEnd: ix.complete = true; break;
      default: break;
    }
  }
  ix.issues = reader.issues();
  return ix;
}

}  // namespace steadyhand::record
