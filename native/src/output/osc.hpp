// Open Sound Control 1.0: messages and bundles as bytes (docs/vmc.md "OSC"). Big-endian; the
// address, the type-tag string and string arguments are NUL-terminated and zero-padded to a
// multiple of 4 bytes; a bundle is "#bundle\0", an 8-byte NTP time tag, then elements, each
// prefixed by its size (int32). Used by the pose outputs (vmc://, osc://) to encode, and by
// the tests and the fuzzer to decode.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace steadyhand::osc {

/// The time tag that means "immediately" (OSC 1.0).
constexpr uint64_t kImmediately = 1;
/// Seconds from the NTP epoch (1900-01-01) to the Unix epoch (1970-01-01).
constexpr uint64_t kNtpUnixOffsetS = 2208988800ull;

/// NTP time tag (seconds since 1900 in the high 32 bits, a binary fraction in the low 32) of a
/// Unix time in nanoseconds (>= 0).
uint64_t timetag_from_unix_ns(int64_t unix_ns);
/// The inverse, rounded to the nanosecond.
int64_t unix_ns_from_timetag(uint64_t timetag);

/// Builds one OSC packet (a message, or a bundle of messages and bundles) in a buffer that is
/// reused: once it has grown to the largest packet, encoding allocates nothing. A message is
/// begin_message(address, tags), one add_* per tag in order, end_message(); a misuse (an
/// argument of the wrong type, too few or too many, an unbalanced bundle) throws
/// Error(SH_ERROR_INTERNAL): it is a bug of the caller, never of the input.
class Writer {
 public:
  /// Empties the packet (keeps the capacity).
  void clear();
  void begin_bundle(uint64_t timetag);
  void end_bundle();
  /// `address` must start with '/'; `tags` lists the argument types without the leading ','
  /// (supported: i f s h d t).
  void begin_message(std::string_view address, std::string_view tags);
  void add_int32(int32_t value);
  void add_float32(float value);
  void add_string(std::string_view value);  ///< no NUL inside
  void add_int64(int64_t value);
  void add_double(double value);
  void add_timetag(uint64_t value);
  void end_message();

  /// The packet so far; complete once every bundle and message has ended.
  const uint8_t* data() const { return bytes_.data(); }
  size_t size() const { return bytes_.size(); }
  bool complete() const { return open_.empty() && tags_.empty(); }
  /// Messages ended since clear().
  uint32_t messages() const { return messages_; }

 private:
  void next_tag(char tag);
  void put_u32(uint32_t v);
  void put_u64(uint64_t v);
  void put_padded(std::string_view s);
  void open_element();

  std::vector<uint8_t> bytes_;
  std::vector<size_t> open_;  ///< offsets of the size fields of the open bundle elements
  std::string tags_;          ///< the open message's remaining tags
  bool in_bundle_message_ = false;
  uint32_t messages_ = 0;
};

/// One decoded argument. Strings and blobs point into the decoded packet.
struct Argument {
  char tag = 0;  ///< i f s b h d t T F N I
  int32_t i = 0;
  float f = 0;
  int64_t h = 0;
  double d = 0;
  uint64_t t = 0;
  std::string_view s;  ///< 's' and 'b' (the blob's bytes)
};

/// One decoded message with the time tag of the innermost bundle holding it (kImmediately for
/// a message on its own) and its nesting depth (0: not in a bundle).
struct Message {
  std::string_view address;
  std::string_view tags;  ///< without the leading ','
  std::vector<Argument> args;
  uint64_t timetag = kImmediately;
  int depth = 0;
};

/// Bundles nested deeper than this are refused.
constexpr int kMaxBundleDepth = 8;

/// Decodes one packet, appending its messages in order to `out` (bundles flattened).
/// Throws Error(SH_ERROR_FORMAT) naming the first fault: a truncated or misaligned packet, a
/// string without its NUL, an address not starting with '/', a missing ',' type tag string, an
/// unknown type tag, a bundle element whose size is not a positive multiple of 4 or runs past
/// its bundle, nesting deeper than kMaxBundleDepth. On a throw, `out` keeps what was decoded
/// before the fault. The pointers in `out` stay valid while `data` does.
void decode(const uint8_t* data, size_t size, std::vector<Message>& out);

}  // namespace steadyhand::osc
