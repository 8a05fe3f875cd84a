#include "output/osc.hpp"

#include <cmath>
#include <cstring>

#include "base/error.hpp"

namespace steadyhand::osc {
namespace {

constexpr size_t kNoSlot = static_cast<size_t>(-1);
constexpr char kBundleTag[8] = {'#', 'b', 'u', 'n', 'd', 'l', 'e', '\0'};

[[noreturn]] void misuse(const std::string& what) {
  throw Error(SH_ERROR_INTERNAL, "OSC writer misuse: " + what);
}

[[noreturn]] void malformed(const std::string& what, size_t offset) {
  throw Error(SH_ERROR_FORMAT,
              "malformed OSC packet: " + what + " (at byte " + std::to_string(offset) + ")");
}

size_t padded(size_t n) { return (n + 3) & ~static_cast<size_t>(3); }

uint32_t get_u32(const uint8_t* p) {
  return (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | uint32_t{p[3]};
}

uint64_t get_u64(const uint8_t* p) { return (uint64_t{get_u32(p)} << 32) | get_u32(p + 4); }

bool known_writer_tag(char c) {
  return c == 'i' || c == 'f' || c == 's' || c == 'h' || c == 'd' || c == 't';
}

struct Cursor {
  const uint8_t* base;  // the whole packet, for offsets in messages
  const uint8_t* p;
  size_t n;
  size_t pos = 0;
  size_t at() const { return static_cast<size_t>(p - base) + pos; }
  void need(size_t bytes, const char* what) const {
    if (n - pos < bytes) malformed(std::string("truncated ") + what, at());
  }
  std::string_view string(const char* what) {
    const void* nul = std::memchr(p + pos, 0, n - pos);
    if (!nul) malformed(std::string(what) + " without its NUL", at());
    size_t len = static_cast<size_t>(static_cast<const uint8_t*>(nul) - (p + pos));
    size_t total = padded(len + 1);
    if (total > n - pos) malformed(std::string(what) + " padding runs past the end", at());
    std::string_view s(reinterpret_cast<const char*>(p + pos), len);
    pos += total;
    return s;
  }
};

void decode_message(Cursor c, uint64_t timetag, int depth, std::vector<Message>& out) {
  Message m;
  m.timetag = timetag;
  m.depth = depth;
  m.address = c.string("address");
  if (m.address.empty() || m.address[0] != '/') {
    malformed("address does not start with '/'", c.at());
  }
  if (c.pos == c.n) malformed("no type tag string", c.at());
  std::string_view tags = c.string("type tag string");
  if (tags.empty() || tags[0] != ',') malformed("type tag string does not start with ','", c.at());
  m.tags = tags.substr(1);
  m.args.reserve(m.tags.size());
  for (char tag : m.tags) {
    Argument a;
    a.tag = tag;
    switch (tag) {
      case 'i':
        c.need(4, "int32");
        a.i = static_cast<int32_t>(get_u32(c.p + c.pos));
        c.pos += 4;
        break;
      case 'f': {
        c.need(4, "float32");
        uint32_t bits = get_u32(c.p + c.pos);
        std::memcpy(&a.f, &bits, 4);
        c.pos += 4;
        break;
      }
      case 's': a.s = c.string("string argument"); break;
      case 'b': {
        c.need(4, "blob size");
        int32_t size = static_cast<int32_t>(get_u32(c.p + c.pos));
        c.pos += 4;
        if (size < 0) malformed("negative blob size", c.at());
        size_t total = padded(static_cast<size_t>(size));
        c.need(total, "blob");
        a.s = std::string_view(reinterpret_cast<const char*>(c.p + c.pos), size_t(size));
        c.pos += total;
        break;
      }
      case 'h':
        c.need(8, "int64");
        a.h = static_cast<int64_t>(get_u64(c.p + c.pos));
        c.pos += 8;
        break;
      case 'd': {
        c.need(8, "float64");
        uint64_t bits = get_u64(c.p + c.pos);
        std::memcpy(&a.d, &bits, 8);
        c.pos += 8;
        break;
      }
      case 't':
        c.need(8, "time tag");
        a.t = get_u64(c.p + c.pos);
        c.pos += 8;
        break;
      case 'T':
      case 'F':
      case 'N':
      case 'I': break;  // no data
      default: malformed(std::string("unknown type tag '") + tag + "'", c.at());
    }
    m.args.push_back(a);
  }
  if (c.pos != c.n) malformed("bytes after the last argument", c.at());
  out.push_back(std::move(m));
}

void decode_element(Cursor c, uint64_t timetag, int depth, std::vector<Message>& out) {
  if (c.n % 4 != 0) malformed("size not a multiple of 4", c.at());
  if (c.n >= 8 && std::memcmp(c.p, kBundleTag, 8) == 0) {
    if (depth >= kMaxBundleDepth) malformed("bundles nested too deep", c.at());
    c.pos = 8;
    c.need(8, "bundle time tag");
    uint64_t tag = get_u64(c.p + 8);
    c.pos = 16;
    while (c.pos < c.n) {
      c.need(4, "bundle element size");
      int32_t size = static_cast<int32_t>(get_u32(c.p + c.pos));
      c.pos += 4;
      if (size <= 0 || size % 4 != 0) {
        malformed(
            "bundle element size " + std::to_string(size) + " is not a positive multiple of 4",
            c.at());
      }
      c.need(static_cast<size_t>(size), "bundle element");
      decode_element(Cursor{c.base, c.p + c.pos, static_cast<size_t>(size)}, tag, depth + 1, out);
      c.pos += static_cast<size_t>(size);
    }
    return;
  }
  if (c.n == 0) malformed("empty packet", c.at());
  decode_message(c, timetag, depth, out);
}

}  // namespace

uint64_t timetag_from_unix_ns(int64_t unix_ns) {
  if (unix_ns < 0) unix_ns = 0;
  const uint64_t ns = static_cast<uint64_t>(unix_ns);
  const uint64_t seconds = ns / 1000000000ull + kNtpUnixOffsetS;
  const uint64_t rem = ns % 1000000000ull;
  // fraction = rem / 1e9 * 2^32, rounded down (exact in 64-bit: rem < 2^30).
  const uint64_t fraction = (rem << 32) / 1000000000ull;
  return (seconds << 32) | (fraction & 0xFFFFFFFFull);
}

int64_t unix_ns_from_timetag(uint64_t timetag) {
  const uint64_t seconds = timetag >> 32;
  const uint64_t fraction = timetag & 0xFFFFFFFFull;
  const int64_t s = static_cast<int64_t>(seconds) - static_cast<int64_t>(kNtpUnixOffsetS);
  const int64_t ns = static_cast<int64_t>((fraction * 1000000000ull + (1ull << 31)) >> 32);
  return s * 1000000000ll + ns;
}

void Writer::clear() {
  bytes_.clear();
  open_.clear();
  tags_.clear();
  in_bundle_message_ = false;
  messages_ = 0;
}

void Writer::put_u32(uint32_t v) {
  const uint8_t b[4] = {static_cast<uint8_t>(v >> 24), static_cast<uint8_t>(v >> 16),
                        static_cast<uint8_t>(v >> 8), static_cast<uint8_t>(v)};
  bytes_.insert(bytes_.end(), b, b + 4);
}

void Writer::put_u64(uint64_t v) {
  put_u32(static_cast<uint32_t>(v >> 32));
  put_u32(static_cast<uint32_t>(v));
}

void Writer::put_padded(std::string_view s) {
  bytes_.insert(bytes_.end(), s.begin(), s.end());
  const size_t total = padded(s.size() + 1);
  bytes_.insert(bytes_.end(), total - s.size(), uint8_t{0});
}

void Writer::open_element() {
  if (!tags_.empty() || in_bundle_message_) misuse("a message is still open");
  if (open_.empty() && !bytes_.empty()) misuse("a packet holds one message or one bundle");
}

void Writer::begin_bundle(uint64_t timetag) {
  open_element();
  size_t slot = kNoSlot;
  if (!open_.empty()) {
    slot = bytes_.size();
    put_u32(0);
  }
  open_.push_back(slot);
  bytes_.insert(bytes_.end(), kBundleTag, kBundleTag + 8);
  put_u64(timetag);
}

void Writer::end_bundle() {
  if (open_.empty()) misuse("end_bundle without begin_bundle");
  if (!tags_.empty() || in_bundle_message_) misuse("a message is still open");
  size_t slot = open_.back();
  open_.pop_back();
  if (slot != kNoSlot) {
    const size_t size = bytes_.size() - slot - 4;
    for (int k = 0; k < 4; ++k) bytes_[slot + k] = static_cast<uint8_t>(size >> (24 - 8 * k));
  }
}

void Writer::begin_message(std::string_view address, std::string_view tags) {
  open_element();
  if (address.empty() || address[0] != '/' || address.find('\0') != std::string_view::npos) {
    misuse("address '" + std::string(address) + "' does not start with '/'");
  }
  for (char c : tags) {
    if (!known_writer_tag(c)) misuse(std::string("unsupported type tag '") + c + "'");
  }
  if (!open_.empty()) {
    open_.push_back(bytes_.size());  // the message's own size field, popped by end_message
    put_u32(0);
    in_bundle_message_ = true;
  }
  put_padded(address);
  bytes_.push_back(',');
  bytes_.insert(bytes_.end(), tags.begin(), tags.end());
  const size_t total = padded(tags.size() + 2);
  bytes_.insert(bytes_.end(), total - tags.size() - 1, uint8_t{0});
  // The tags still to come, in reverse so that each argument pops the last one.
  tags_.assign(tags.rbegin(), tags.rend());
  if (tags_.empty()) tags_.push_back('\0');  // a message without arguments is open too
}

void Writer::next_tag(char tag) {
  if (tags_.empty() || tags_.back() != tag) {
    misuse(std::string("argument '") + tag + "' does not match the message's type tags");
  }
  tags_.pop_back();
  if (tags_.empty()) tags_.push_back('\0');
}

void Writer::add_int32(int32_t value) {
  next_tag('i');
  put_u32(static_cast<uint32_t>(value));
}

void Writer::add_float32(float value) {
  next_tag('f');
  uint32_t bits;
  std::memcpy(&bits, &value, 4);
  put_u32(bits);
}

void Writer::add_string(std::string_view value) {
  next_tag('s');
  if (value.find('\0') != std::string_view::npos) misuse("a string argument holds a NUL");
  put_padded(value);
}

void Writer::add_int64(int64_t value) {
  next_tag('h');
  put_u64(static_cast<uint64_t>(value));
}

void Writer::add_double(double value) {
  next_tag('d');
  uint64_t bits;
  std::memcpy(&bits, &value, 8);
  put_u64(bits);
}

void Writer::add_timetag(uint64_t value) {
  next_tag('t');
  put_u64(value);
}

void Writer::end_message() {
  if (tags_.size() != 1 || tags_.back() != '\0') misuse("end_message before every argument");
  tags_.clear();
  if (in_bundle_message_) {
    size_t slot = open_.back();
    open_.pop_back();
    const size_t size = bytes_.size() - slot - 4;
    for (int k = 0; k < 4; ++k) bytes_[slot + k] = static_cast<uint8_t>(size >> (24 - 8 * k));
    in_bundle_message_ = false;
  }
  ++messages_;
}

void decode(const uint8_t* data, size_t size, std::vector<Message>& out) {
  if (!data && size) malformed("no data", 0);
  decode_element(Cursor{data, data, size}, kImmediately, 0, out);
}

}  // namespace steadyhand::osc
