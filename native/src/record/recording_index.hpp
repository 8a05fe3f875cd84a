// A whole recording read into memory for analysis (the C API's sh_recording): the session
// metadata, every channel's identity, every intact sample by channel in file order, and the
// damaged regions the reader skipped (docs/recording.md "Reading a recording").
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "record/format.hpp"
#include "record/reader.hpp"
#include "steadyhand/steadyhand.h"

namespace steadyhand::record {

/// Who a channel is, from its channel record.
struct ChannelIdentity {
  uint32_t id = 0;
  uint32_t source = SH_INVALID_ID;  ///< the recording tracker's source id, or none
  sh_channel_kind kind = SH_CHANNEL_IMU;
  std::string name;
  std::string serial;
  sh_hand hand = SH_HAND_COUNT;          ///< bound hand, SH_HAND_COUNT if unbound
  sh_segment segment = SH_SEGMENT_NONE;  ///< bound segment
};

/// The identity fields of a channel record's JSON (the replay driver reads the same).
/// Throws Error(SH_ERROR_FORMAT, "channel record: ...") naming the bad field.
ChannelIdentity channel_identity_from_json(const nlohmann::json& j);

struct RecordingIndex {
  uint32_t version = 0;
  std::string session_json;                        ///< the session record's JSON text ("" if none)
  bool complete = false;                           ///< ends with its end record (a clean stop)
  uint64_t records = 0;                            ///< intact records
  std::vector<ChannelIdentity> channels;           ///< in first-seen order; a later record updates
  std::map<uint32_t, std::vector<ImuRecord>> imu;  ///< by channel id, file order
  std::map<uint32_t, std::vector<PositionRecord>> position;  ///< by channel id, file order
  std::vector<ReadIssue> issues;                             ///< damaged regions skipped
  uint64_t malformed_samples = 0;  ///< intact records whose sample payload did not decode
};

/// Reads a recording. Throws Error(SH_ERROR_IO) if it cannot be read, Error(SH_ERROR_FORMAT)
/// if it is not a recording (or a version this build does not read) or a channel record is
/// malformed. Damage is not an error: it is skipped and listed in `issues`.
RecordingIndex index_recording(const std::string& path);

}  // namespace steadyhand::record
