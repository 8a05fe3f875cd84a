// Yost Labs 3-Space 2.x binary protocol: a pure codec (no I/O).
// Bytes in, typed values out. Protocol facts: the 3-Space fact sheet in the team docs
// (sections 3-5, 8.3, 8.7); this file is the driver's own reading of it. The emulator in
// tools/yost has a separate encoder on purpose, so a symmetric bug cannot pass its own tests.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace steadyhand::yost {

// ---- Wire constants ------------------------------------------------------------------------

inline constexpr uint8_t kStartPlain = 0xF7;   ///< wired command, bare reply
inline constexpr uint8_t kStartHeader = 0xF9;  ///< wired command, reply with response header
inline constexpr uint8_t kStreamEcho = 0xFF;   ///< echo byte of streamed packets
inline constexpr uint8_t kEmptySlot = 0xFF;

namespace cmd {
inline constexpr uint8_t kTaredQuaternion = 0x00;
inline constexpr uint8_t kUntaredQuaternion = 0x06;
inline constexpr uint8_t kAllCorrected = 0x25;  ///< gyro rad/s, accel g, compass gauss (36 B)
inline constexpr uint8_t kAllRaw = 0x40;        ///< the same as float counts (36 B)
inline constexpr uint8_t kSetSlots = 0x50;
inline constexpr uint8_t kGetSlots = 0x51;
inline constexpr uint8_t kSetTiming = 0x52;
inline constexpr uint8_t kGetTiming = 0x53;
inline constexpr uint8_t kStartStreaming = 0x55;
inline constexpr uint8_t kStopStreaming = 0x56;
inline constexpr uint8_t kSetTimestamp = 0x5F;
inline constexpr uint8_t kSetFilterMode = 0x7B;
inline constexpr uint8_t kGetFilterMode = 0x98;
inline constexpr uint8_t kSetHeader = 0xDD;
inline constexpr uint8_t kGetHeader = 0xDE;
inline constexpr uint8_t kFirmwareVersion = 0xDF;  ///< 12 ASCII bytes
inline constexpr uint8_t kHardwareVersion = 0xE6;  ///< 32 ASCII bytes
inline constexpr uint8_t kSerialNumber = 0xED;     ///< u32 BE
}  // namespace cmd

/// Response header bitfield (command 0xDD); fields appear in ascending bit order.
namespace hdr {
inline constexpr uint32_t kStatus = 0x01;     ///< 1 byte, 0 = success
inline constexpr uint32_t kTimestamp = 0x02;  ///< u32 BE microseconds
inline constexpr uint32_t kEcho = 0x04;       ///< command byte; 0xFF when streamed
inline constexpr uint32_t kChecksum = 0x08;   ///< sum of the data bytes mod 256
inline constexpr uint32_t kLogicalId = 0x10;  ///< 0xFE on a wired link
inline constexpr uint32_t kSerial = 0x20;     ///< u32 BE
inline constexpr uint32_t kLength = 0x40;     ///< data byte count
inline constexpr uint32_t kKnownMask = 0x7F;
/// What the driver uses: status, timestamp, echo, checksum, length (8 bytes).
inline constexpr uint32_t kDriverBits = kStatus | kTimestamp | kEcho | kChecksum | kLength;
}  // namespace hdr

// ---- Primitive encoding ----------------------------------------------------------------------

uint8_t checksum(const uint8_t* bytes, size_t n) noexcept;
uint32_t read_u32_be(const uint8_t* p) noexcept;
float read_f32_be(const uint8_t* p) noexcept;
void append_u32_be(std::vector<uint8_t>& out, uint32_t v);

// ---- Host -> sensor commands -------------------------------------------------------------------

/// `start, cmd, args..., checksum(cmd + args)`.
std::vector<uint8_t> encode_command(uint8_t start, uint8_t command,
                                    const std::vector<uint8_t>& args = {});
std::vector<uint8_t> encode_set_header(uint8_t start, uint32_t bits);
std::vector<uint8_t> encode_set_slots(uint8_t start, const std::array<uint8_t, 8>& slots);
std::vector<uint8_t> encode_set_timing(uint8_t start, uint32_t interval_us, uint32_t duration_us,
                                       uint32_t delay_us);
std::vector<uint8_t> encode_set_filter_mode(uint8_t start, uint8_t mode);
std::vector<uint8_t> encode_set_timestamp(uint8_t start, uint32_t us);

/// Return-data size of the commands the driver sends (0 for set/action commands).
/// std::nullopt for commands this codec does not know.
std::optional<size_t> reply_length(uint8_t command) noexcept;
/// Data size of one streaming slot's command, nullopt if not streamable / unknown here.
std::optional<size_t> slot_length(uint8_t command) noexcept;

// ---- Sensor -> host --------------------------------------------------------------------------

/// Size of the response header for a bitfield.
size_t header_size(uint32_t bits) noexcept;

struct Header {
  uint32_t bits = 0;
  uint8_t status = 0;
  uint32_t timestamp_us = 0;
  uint8_t echo = 0;
  uint8_t checksum = 0;
  uint8_t logical_id = 0;
  uint32_t serial = 0;
  uint8_t length = 0;
};

/// Parses a header of `bits` from the first header_size(bits) bytes of p (n must be at least
/// that). Fields whose bit is clear stay 0.
Header parse_header(uint32_t bits, const uint8_t* p) noexcept;

/// Nine floats of 0x25 / 0x40 as the device sends them (sensor axes, device units).
struct Components {
  Eigen::Vector3f gyro = Eigen::Vector3f::Zero();
  Eigen::Vector3f accel = Eigen::Vector3f::Zero();
  Eigen::Vector3f mag = Eigen::Vector3f::Zero();
};
Components parse_components(const uint8_t* p36) noexcept;
/// x, y, z, w as sent by 0x00 / 0x06.
std::array<float, 4> parse_quaternion(const uint8_t* p16) noexcept;

// ---- Identity strings ------------------------------------------------------------------------

/// A firmware version string `DDMmmYYYY` + letter + 2 digits (12 characters).
struct FirmwareVersion {
  int year = 0, month = 0, day = 0;
  std::string text;
  /// yyyymmdd, for comparisons.
  int date_key() const noexcept { return year * 10000 + month * 100 + day; }
};
/// nullopt if `s` does not look like a 2.x firmware string.
std::optional<FirmwareVersion> parse_firmware_version(const std::string& s);
/// Earliest firmware with response-header support (25Apr2013), as yyyymmdd.
inline constexpr int kMinFirmwareDate = 20130425;

/// The family code of a 32-byte hardware version string ("TSS-USB ..." -> "USB"), or
/// nullopt if it does not start with "TSS-".
std::optional<std::string> parse_hardware_family(const std::string& s);

/// Trims trailing spaces and NULs; replaces non-printable bytes with '?'.
std::string printable(const uint8_t* p, size_t n);

// ---- Resynchronising frame decoder -------------------------------------------------------------

/// One accepted frame: a header and its data (copied; valid until the next call).
struct Frame {
  Header header;
  size_t size = 0;  ///< data bytes
  std::array<uint8_t, 256> data{};
  bool streamed() const noexcept { return header.echo == kStreamEcho; }
};

/// Decoder statistics (cumulative).
struct DecoderStats {
  uint64_t frames = 0;  ///< accepted frames (stream packets + replies)
  uint64_t stream_frames = 0;
  uint64_t checksum_errors = 0;  ///< well-formed headers whose data checksum failed
  uint64_t resyncs = 0;          ///< losses of framing that ended on a good frame
  uint64_t framing_errors = 0;   ///< resyncs that did not start with a checksum error
  uint64_t dropped_bytes = 0;    ///< bytes discarded while resynchronising
};

/// Finds frames in a byte stream framed by the response header. The header bitfield must
/// contain status, echo, checksum and length (hdr::kDriverBits does). A candidate at the
/// current offset is accepted when: status = 0 (or non-zero with length 0 for a reply),
/// echo = 0xFF with length = the stream size, or echo = the outstanding command with its
/// reply length, and the data checksum matches. Otherwise one byte is dropped and the scan
/// continues (fact sheet 8.7). Chunk boundaries never change the result.
class FrameDecoder {
 public:
  explicit FrameDecoder(uint32_t header_bits = hdr::kDriverBits);

  uint32_t header_bits() const noexcept { return bits_; }
  /// Stream packet size (sum of the slot sizes); 0 = no stream expected.
  void set_stream_length(size_t n) noexcept { stream_length_ = n; }
  /// The reply of an outstanding command, or clear_expected().
  void expect_reply(uint8_t command, size_t length) noexcept;
  void clear_expected() noexcept { expecting_ = false; }

  void push(const uint8_t* data, size_t n);
  /// The next frame, or nullptr if more bytes are needed. The pointer stays valid until the
  /// next call of next() or push().
  const Frame* next();
  /// Drops everything buffered (after a port flush); counts nothing.
  void reset() noexcept;
  size_t buffered() const noexcept { return buf_.size() - pos_; }
  const DecoderStats& stats() const noexcept { return stats_; }

 private:
  enum class Verdict { Accept, Reject, NeedMore };
  Verdict check(size_t at, bool& checksum_failed);
  void drop_one(bool checksum_failed);

  uint32_t bits_;
  size_t header_size_;
  size_t off_status_ = 0, off_ts_ = 0, off_echo_ = 0, off_cks_ = 0, off_len_ = 0;
  size_t stream_length_ = 0;
  bool expecting_ = false;
  uint8_t expected_cmd_ = 0;
  size_t expected_len_ = 0;
  std::vector<uint8_t> buf_;
  size_t pos_ = 0;
  bool in_resync_ = false;
  DecoderStats stats_;
  Frame frame_;
};

}  // namespace steadyhand::yost
