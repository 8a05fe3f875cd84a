// The steadyhand recording format, version 1 (docs/recording.md is the specification).
//
//   file     = preamble record*
//   preamble = magic "SHREC\r\n\x1a" (8) | u32 version | u32 CRC-32C of the 12 bytes before
//   record   = u32 sync 0x43455253 ("SREC") | u32 payload length | u16 type | u16 flags (0)
//              | u32 CRC-32C of (length, type, flags, payload) | payload
//
// Everything is little-endian. Metadata records (session, source, channel, calibration, end)
// carry JSON; sample records are fixed binary layouts so that replay is bit-exact.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "base/driver.hpp"

namespace steadyhand::record {

constexpr uint8_t kMagic[8] = {'S', 'H', 'R', 'E', 'C', '\r', '\n', 0x1A};
constexpr uint32_t kFormatVersion = 1;
constexpr size_t kPreambleSize = 16;
constexpr uint32_t kSync = 0x43455253u;  // bytes "SREC"
constexpr size_t kRecordHeaderSize = 16;
/// Larger lengths are corruption (the biggest real record is a few kB of JSON).
constexpr uint32_t kMaxPayload = 1u << 20;

enum RecordType : uint16_t {
  kSession = 0x0001,      ///< JSON: library, start time, metadata, tracker settings, filter params
  kSource = 0x0002,       ///< JSON: a source (id, uri, clock, identity); repeated on change
  kChannel = 0x0003,      ///< JSON: a channel (id, source, kind, name, serial, binding, ...)
  kCalibration = 0x0004,  ///< JSON: heading alignment and every channel's mounting
  kEnd = 0x0005,          ///< JSON: clean stop, with counts
  kImu = 0x0010,          ///< binary: one raw IMU sample
  kPosition = 0x0011,     ///< binary: one optical frame of a position / rigid-body channel
};

const char* record_type_name(uint16_t type);

/// Writes the 16-byte preamble.
void encode_preamble(uint8_t out[kPreambleSize], uint32_t version = kFormatVersion);

/// Appends one framed record (header + payload) to `out`.
void append_record(std::vector<uint8_t>& out, uint16_t type, const void* payload, size_t size);
/// Frames a record into a caller buffer of at least kRecordHeaderSize + size bytes.
size_t frame_record(uint8_t* out, uint16_t type, const void* payload, size_t size);

// --- sample records ---------------------------------------------------------------------

/// IMU record flags.
enum : uint32_t { kImuHasMag = 1u << 0, kImuHasTruth = 1u << 1 };
/// Position record flags.
enum : uint32_t { kPosTracked = 1u << 0, kPosHasOrientation = 1u << 1, kPosHasTruth = 1u << 2 };

constexpr size_t kImuPayloadBase = 68;   ///< without truth
constexpr size_t kImuPayloadTruth = 44;  ///< extra with truth
constexpr size_t kPosPayloadBase = 60;
constexpr size_t kPosPayloadTruth = 12;
constexpr size_t kMaxSamplePayload = kImuPayloadBase + kImuPayloadTruth;

struct ImuRecord {
  uint32_t channel = 0;    ///< tracker channel id at recording time
  int64_t arrival_ns = 0;  ///< the tracker clock of the sample's source when it was pushed
  ImuSample sample;
};

struct PositionRecord {
  uint32_t channel = 0;
  int64_t arrival_ns = 0;
  PositionSample sample;
};

/// Encodes the payload into `out` (kMaxSamplePayload bytes); returns its size.
size_t encode_imu(const ImuRecord& r, uint8_t* out);
size_t encode_position(const PositionRecord& r, uint8_t* out);
/// Decodes; false if the payload's size does not match its flags.
bool decode_imu(const uint8_t* p, size_t size, ImuRecord& out);
bool decode_position(const uint8_t* p, size_t size, PositionRecord& out);

// --- little-endian helpers ---------------------------------------------------------------

inline void put_u16(uint8_t* p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v);
  p[1] = static_cast<uint8_t>(v >> 8);
}
inline void put_u32(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}
inline void put_u64(uint8_t* p, uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}
inline uint16_t get_u16(const uint8_t* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }
inline uint32_t get_u32(const uint8_t* p) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(p[i]) << (8 * i);
  return v;
}
inline uint64_t get_u64(const uint8_t* p) {
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<uint64_t>(p[i]) << (8 * i);
  return v;
}

}  // namespace steadyhand::record
