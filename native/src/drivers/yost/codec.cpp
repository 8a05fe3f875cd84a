#include "drivers/yost/codec.hpp"

#include <cctype>
#include <cstring>

namespace steadyhand::yost {

uint8_t checksum(const uint8_t* bytes, size_t n) noexcept {
  unsigned sum = 0;
  for (size_t i = 0; i < n; ++i) sum += bytes[i];
  return static_cast<uint8_t>(sum & 0xFFu);
}

uint32_t read_u32_be(const uint8_t* p) noexcept {
  return (static_cast<uint32_t>(p[0]) << 24) | (static_cast<uint32_t>(p[1]) << 16) |
         (static_cast<uint32_t>(p[2]) << 8) | static_cast<uint32_t>(p[3]);
}

float read_f32_be(const uint8_t* p) noexcept {
  uint32_t u = read_u32_be(p);
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}

void append_u32_be(std::vector<uint8_t>& out, uint32_t v) {
  out.push_back(static_cast<uint8_t>(v >> 24));
  out.push_back(static_cast<uint8_t>(v >> 16));
  out.push_back(static_cast<uint8_t>(v >> 8));
  out.push_back(static_cast<uint8_t>(v));
}

std::vector<uint8_t> encode_command(uint8_t start, uint8_t command,
                                    const std::vector<uint8_t>& args) {
  std::vector<uint8_t> out;
  out.reserve(args.size() + 3);
  out.push_back(start);
  out.push_back(command);
  out.insert(out.end(), args.begin(), args.end());
  out.push_back(checksum(out.data() + 1, out.size() - 1));
  return out;
}

std::vector<uint8_t> encode_set_header(uint8_t start, uint32_t bits) {
  std::vector<uint8_t> a;
  append_u32_be(a, bits);
  return encode_command(start, cmd::kSetHeader, a);
}

std::vector<uint8_t> encode_set_slots(uint8_t start, const std::array<uint8_t, 8>& slots) {
  return encode_command(start, cmd::kSetSlots, std::vector<uint8_t>(slots.begin(), slots.end()));
}

std::vector<uint8_t> encode_set_timing(uint8_t start, uint32_t interval_us, uint32_t duration_us,
                                       uint32_t delay_us) {
  std::vector<uint8_t> a;
  append_u32_be(a, interval_us);
  append_u32_be(a, duration_us);
  append_u32_be(a, delay_us);
  return encode_command(start, cmd::kSetTiming, a);
}

std::vector<uint8_t> encode_set_filter_mode(uint8_t start, uint8_t mode) {
  return encode_command(start, cmd::kSetFilterMode, {mode});
}

std::vector<uint8_t> encode_set_timestamp(uint8_t start, uint32_t us) {
  std::vector<uint8_t> a;
  append_u32_be(a, us);
  return encode_command(start, cmd::kSetTimestamp, a);
}

std::optional<size_t> reply_length(uint8_t command) noexcept {
  switch (command) {
    case cmd::kSetSlots:
    case cmd::kSetTiming:
    case cmd::kStartStreaming:
    case cmd::kStopStreaming:
    case cmd::kSetTimestamp:
    case cmd::kSetFilterMode:
    case cmd::kSetHeader: return 0;
    case cmd::kGetSlots: return 8;
    case cmd::kGetTiming: return 12;
    case cmd::kGetFilterMode: return 1;
    case cmd::kGetHeader: return 4;
    case cmd::kFirmwareVersion: return 12;
    case cmd::kHardwareVersion: return 32;
    case cmd::kSerialNumber: return 4;
    default: break;
  }
  if (auto s = slot_length(command)) return s;
  return std::nullopt;
}

std::optional<size_t> slot_length(uint8_t command) noexcept {
  // One line per group of commands, as the fact sheet lists them.
  // clang-format off
  switch (command) {
    case 0x00: case 0x05: case 0x06: return 16;
    case 0x20: case 0x25: case 0x40: return 36;
    case 0x21: case 0x22: case 0x23: case 0x26: case 0x27: case 0x28: case 0x29:
    case 0x41: case 0x42: case 0x43:
      return 12;
    case 0x2B: case 0x2C: case 0x2D: return 4;
    case 0xFA: return 1;
    default: return std::nullopt;
  }
  // clang-format on
}

size_t header_size(uint32_t bits) noexcept {
  size_t n = 0;
  if (bits & hdr::kStatus) n += 1;
  if (bits & hdr::kTimestamp) n += 4;
  if (bits & hdr::kEcho) n += 1;
  if (bits & hdr::kChecksum) n += 1;
  if (bits & hdr::kLogicalId) n += 1;
  if (bits & hdr::kSerial) n += 4;
  if (bits & hdr::kLength) n += 1;
  return n;
}

Header parse_header(uint32_t bits, const uint8_t* p) noexcept {
  Header h;
  h.bits = bits;
  size_t i = 0;
  if (bits & hdr::kStatus) h.status = p[i++];
  if (bits & hdr::kTimestamp) {
    h.timestamp_us = read_u32_be(p + i);
    i += 4;
  }
  if (bits & hdr::kEcho) h.echo = p[i++];
  if (bits & hdr::kChecksum) h.checksum = p[i++];
  if (bits & hdr::kLogicalId) h.logical_id = p[i++];
  if (bits & hdr::kSerial) {
    h.serial = read_u32_be(p + i);
    i += 4;
  }
  if (bits & hdr::kLength) h.length = p[i++];
  return h;
}

Components parse_components(const uint8_t* p) noexcept {
  Components c;
  for (int i = 0; i < 3; ++i) {
    c.gyro[i] = read_f32_be(p + 4 * i);
    c.accel[i] = read_f32_be(p + 12 + 4 * i);
    c.mag[i] = read_f32_be(p + 24 + 4 * i);
  }
  return c;
}

std::array<float, 4> parse_quaternion(const uint8_t* p) noexcept {
  return {read_f32_be(p), read_f32_be(p + 4), read_f32_be(p + 8), read_f32_be(p + 12)};
}

std::optional<FirmwareVersion> parse_firmware_version(const std::string& s) {
  static const char* const kMonths[] = {"Jan", "Feb", "Mar", "Apr", "May", "Jun",
                                        "Jul", "Aug", "Sep", "Oct", "Nov", "Dec"};
  if (s.size() != 12) return std::nullopt;
  auto digit = [&](size_t i) { return std::isdigit(static_cast<unsigned char>(s[i])) != 0; };
  if (!digit(0) || !digit(1) || !digit(5) || !digit(6) || !digit(7) || !digit(8)) {
    return std::nullopt;
  }
  if (!std::isalpha(static_cast<unsigned char>(s[9])) || !digit(10) || !digit(11)) {
    return std::nullopt;
  }
  FirmwareVersion v;
  v.text = s;
  v.day = (s[0] - '0') * 10 + (s[1] - '0');
  v.year = std::stoi(s.substr(5, 4));
  for (int m = 0; m < 12; ++m) {
    if (s.compare(2, 3, kMonths[m]) == 0) v.month = m + 1;
  }
  if (v.month == 0 || v.day < 1 || v.day > 31 || v.year < 2000) return std::nullopt;
  return v;
}

std::optional<std::string> parse_hardware_family(const std::string& s) {
  if (s.rfind("TSS-", 0) != 0) return std::nullopt;
  // Characters 4 .. len-8 hold the family; the last 8 hold a revision field.
  size_t end = s.size() >= 12 ? s.size() - 8 : s.size();
  std::string fam = s.substr(4, end > 4 ? end - 4 : 0);
  while (!fam.empty() && (fam.back() == ' ' || fam.back() == '\0')) fam.pop_back();
  if (fam.empty()) return std::nullopt;
  return fam;
}

std::string printable(const uint8_t* p, size_t n) {
  std::string s;
  s.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    char c = static_cast<char>(p[i]);
    s.push_back(std::isprint(static_cast<unsigned char>(c)) ? c : (p[i] == 0 ? '\0' : '?'));
  }
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
  for (char& c : s) {
    if (c == '\0') c = '?';
  }
  return s;
}

// ---- FrameDecoder --------------------------------------------------------------------------

FrameDecoder::FrameDecoder(uint32_t header_bits)
    : bits_(header_bits), header_size_(header_size(header_bits)) {
  size_t i = 0;
  if (bits_ & hdr::kStatus) off_status_ = i++;
  if (bits_ & hdr::kTimestamp) {
    off_ts_ = i;
    i += 4;
  }
  if (bits_ & hdr::kEcho) off_echo_ = i++;
  if (bits_ & hdr::kChecksum) off_cks_ = i++;
  if (bits_ & hdr::kLogicalId) i += 1;
  if (bits_ & hdr::kSerial) i += 4;
  if (bits_ & hdr::kLength) off_len_ = i++;
  (void)off_ts_;
  buf_.reserve(8192);
}

void FrameDecoder::expect_reply(uint8_t command, size_t length) noexcept {
  expecting_ = true;
  expected_cmd_ = command;
  expected_len_ = length;
}

void FrameDecoder::push(const uint8_t* data, size_t n) {
  if (pos_ > 0 && (pos_ >= 4096 || pos_ == buf_.size())) {
    buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(pos_));
    pos_ = 0;
  }
  buf_.insert(buf_.end(), data, data + n);
}

void FrameDecoder::reset() noexcept {
  buf_.clear();
  pos_ = 0;
  in_resync_ = false;
}

FrameDecoder::Verdict FrameDecoder::check(size_t at, bool& checksum_failed) {
  checksum_failed = false;
  if (buf_.size() - at < header_size_) return Verdict::NeedMore;
  const uint8_t* h = buf_.data() + at;
  uint8_t status = h[off_status_];
  uint8_t echo = h[off_echo_];
  size_t len = h[off_len_];
  bool plausible = false;
  if (echo == kStreamEcho) {
    plausible = stream_length_ > 0 && status == 0 && len == stream_length_;
  } else if (expecting_ && echo == expected_cmd_) {
    plausible = (status == 0 && len == expected_len_) || (status != 0 && len == 0);
  }
  if (!plausible) return Verdict::Reject;
  if (buf_.size() - at < header_size_ + len) return Verdict::NeedMore;
  if (checksum(h + header_size_, len) != h[off_cks_]) {
    checksum_failed = true;
    return Verdict::Reject;
  }
  return Verdict::Accept;
}

void FrameDecoder::drop_one(bool checksum_failed) {
  if (checksum_failed) ++stats_.checksum_errors;
  if (!in_resync_) {
    in_resync_ = true;
    if (!checksum_failed) ++stats_.framing_errors;
  }
  ++stats_.dropped_bytes;
  ++pos_;
}

const Frame* FrameDecoder::next() {
  for (;;) {
    bool checksum_failed = false;
    Verdict v = check(pos_, checksum_failed);
    if (v == Verdict::NeedMore) return nullptr;
    if (v == Verdict::Reject) {
      drop_one(checksum_failed);
      continue;
    }
    const uint8_t* h = buf_.data() + pos_;
    frame_.header = parse_header(bits_, h);
    frame_.size = frame_.header.length;
    std::memcpy(frame_.data.data(), h + header_size_, frame_.size);
    pos_ += header_size_ + frame_.size;
    if (in_resync_) {
      in_resync_ = false;
      ++stats_.resyncs;
    }
    ++stats_.frames;
    if (frame_.streamed()) {
      ++stats_.stream_frames;
    } else {
      expecting_ = false;
    }
    return &frame_;
  }
}

}  // namespace steadyhand::yost
