#include "drivers/natnet/natnet_parser.hpp"

#include <cstdio>
#include <cstring>
#include <limits>

namespace steadyhand::natnet {

// ---- Version ----------------------------------------------------------------------------

std::string Version::to_string() const {
  return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(build) + "." +
         std::to_string(revision);
}

bool Version::parse(const std::string& text, Version& out) {
  uint8_t parts[4] = {0, 0, 0, 0};
  size_t n = 0;
  size_t i = 0;
  while (i <= text.size()) {
    if (n == 4) return false;
    size_t start = i;
    unsigned value = 0;
    while (i < text.size() && text[i] >= '0' && text[i] <= '9') {
      value = value * 10 + static_cast<unsigned>(text[i] - '0');
      if (value > 255) return false;
      ++i;
    }
    if (i == start) return false;
    parts[n++] = static_cast<uint8_t>(value);
    if (i == text.size()) break;
    if (text[i] != '.') return false;
    ++i;
  }
  if (n < 2) return false;
  out = Version(parts[0], parts[1], parts[2], parts[3]);
  return true;
}

int32_t Response::as_int() const {
  int32_t v;
  std::memcpy(&v, raw.data(), 4);
  return v;
}

float Response::as_float() const {
  float v;
  std::memcpy(&v, raw.data(), 4);
  return v;
}

bool version_supported(const Version& v) { return v.major >= 3; }

const char* message_name(uint16_t id) {
  switch (id) {
    case kConnect: return "NAT_CONNECT";
    case kServerInfo: return "NAT_SERVERINFO";
    case kRequest: return "NAT_REQUEST";
    case kResponse: return "NAT_RESPONSE";
    case kRequestModelDef: return "NAT_REQUEST_MODELDEF";
    case kModelDef: return "NAT_MODELDEF";
    case kRequestFrameOfData: return "NAT_REQUEST_FRAMEOFDATA";
    case kFrameOfData: return "NAT_FRAMEOFDATA";
    case kMessageString: return "NAT_MESSAGESTRING";
    case kDisconnect: return "NAT_DISCONNECT";
    case kKeepAlive: return "NAT_KEEPALIVE";
    case kDisconnectByTimeout: return "NAT_DISCONNECTBYTIMEOUT";
    case kEchoRequest: return "NAT_ECHOREQUEST";
    case kEchoResponse: return "NAT_ECHORESPONSE";
    case kDiscovery: return "NAT_DISCOVERY";
    case kUnrecognizedRequest:
    case kUnrecognizedRequestAlt: return "NAT_UNRECOGNIZED_REQUEST";
    default: return "unknown";
  }
}

namespace {

// Sanity limit on any count (official clients reject > 10 000 / 16 000).
constexpr int32_t kMaxCount = 100000;

struct Failure {
  std::string what;
  size_t offset;
};

// A bounds-checked little-endian cursor over [begin, end). Throws Failure (caught at the API
// boundary of this file; never escapes it).
class Reader {
 public:
  Reader(const uint8_t* data, size_t size, size_t base, const char* context)
      : data_(data), size_(size), base_(base), context_(context) {}

  size_t pos() const { return pos_; }
  size_t remaining() const { return size_ - pos_; }
  size_t abs_pos() const { return base_ + pos_; }

  [[noreturn]] void fail(const std::string& what) const {
    throw Failure{std::string(context_) + ": " + what, abs_pos()};
  }

  // The checks are inline; building the message is out of line (cold).
  void need(size_t n, const char* what) const {
    if (n > remaining()) need_failed(n, what);
  }
  [[noreturn]] __attribute__((noinline, cold)) void need_failed(size_t n, const char* what) const {
    fail(std::string(what) + " needs " + std::to_string(n) + " bytes, " +
         std::to_string(remaining()) + " left");
  }

  template <typename T>
  T get(const char* what) {
    need(sizeof(T), what);
    T v;
    std::memcpy(&v, data_ + pos_, sizeof(T));  // little-endian host assumed (x86, ARM)
    pos_ += sizeof(T);
    return v;
  }
  int32_t i32(const char* what) { return get<int32_t>(what); }
  uint32_t u32(const char* what) { return get<uint32_t>(what); }
  int16_t i16(const char* what) { return get<int16_t>(what); }
  uint64_t u64(const char* what) { return get<uint64_t>(what); }
  float f32(const char* what) { return get<float>(what); }
  double f64(const char* what) { return get<double>(what); }
  Vec3f vec3(const char* what) {
    need(12, what);
    Vec3f v;
    v.x = f32(what);
    v.y = f32(what);
    v.z = f32(what);
    return v;
  }
  Quatf quat(const char* what) {
    need(16, what);
    Quatf q;
    q.x = f32(what);
    q.y = f32(what);
    q.z = f32(what);
    q.w = f32(what);
    return q;
  }

  void skip(size_t n, const char* what) {
    need(n, what);
    pos_ += n;
  }

  /// NUL-terminated string; the NUL must lie inside the bounds.
  std::string cstr(const char* what) {
    const void* nul = std::memchr(data_ + pos_, 0, remaining());
    if (!nul) fail(std::string(what) + ": string without terminating NUL");
    size_t len = static_cast<size_t>(static_cast<const uint8_t*>(nul) - (data_ + pos_));
    std::string s(reinterpret_cast<const char*>(data_ + pos_), len);
    pos_ += len + 1;
    return s;
  }
  /// Fills `s` in place (keeps its capacity).
  void cstr_into(std::string& s, const char* what) {
    const void* nul = std::memchr(data_ + pos_, 0, remaining());
    if (!nul) fail(std::string(what) + ": string without terminating NUL");
    size_t len = static_cast<size_t>(static_cast<const uint8_t*>(nul) - (data_ + pos_));
    s.assign(reinterpret_cast<const char*>(data_ + pos_), len);
    pos_ += len + 1;
  }

  /// Reads a count and checks that `count * min_entry` bytes remain.
  size_t count(const char* what, size_t min_entry) {
    int32_t n = i32(what);
    return check_count(n, what, min_entry);
  }
  size_t check_count(int32_t n, const char* what, size_t min_entry) const {
    if (n >= 0 && n <= kMaxCount &&
        (min_entry == 0 || static_cast<size_t>(n) <= remaining() / min_entry)) {
      return static_cast<size_t>(n);
    }
    count_failed(n, what, min_entry);
  }
  [[noreturn]] __attribute__((noinline, cold)) void count_failed(int32_t n, const char* what,
                                                                 size_t min_entry) const {
    if (n < 0) fail(std::string(what) + " " + std::to_string(n) + " is negative");
    if (n > kMaxCount) {
      fail(std::string(what) + " " + std::to_string(n) + " exceeds the limit " +
           std::to_string(kMaxCount));
    }
    size_t un = static_cast<size_t>(n);
    if (min_entry > 0 && un > remaining() / min_entry) {
      fail(std::string(what) + " " + std::to_string(n) + " needs at least " +
           std::to_string(un * min_entry) + " bytes, " + std::to_string(remaining()) + " left");
    }
    fail(std::string(what) + " is invalid");
  }

  /// A sub-reader over the next `n` bytes (which this reader then skips).
  Reader sub(size_t n, const char* context) {
    need(n, context);
    Reader r(data_ + pos_, n, base_ + pos_, context);
    pos_ += n;
    return r;
  }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
  size_t base_;
  const char* context_;
};

ParseResult failure(const Failure& f) {
  ParseResult r;
  r.ok = false;
  r.error = f.what;
  r.offset = f.offset;
  return r;
}

// ---- Frames -------------------------------------------------------------------------------

constexpr size_t kRigidBodyBytes = 38;
constexpr size_t kLabeledMarkerBytes = 26;

RigidBody read_rigid_body(Reader& r) {
  r.need(kRigidBodyBytes, "rigid body");
  RigidBody b;
  b.id = r.i32("rigid body id");
  b.position_m = r.vec3("rigid body position");
  b.orientation = r.quat("rigid body orientation");
  b.mean_error_m = r.f32("rigid body mean error");
  b.params = r.i16("rigid body params");
  return b;
}

// A section: count [+ byte size from 4.1]. For 4.1+ returns a sub-reader over the body;
// before 4.1 the body is read from the main reader (returned as a copy sharing nothing: the
// caller uses `body` either way and, before 4.1, writes the position back).
struct Section {
  size_t count = 0;
  bool sized = false;
  Reader body;
};

Section open_section(Reader& r, bool sized, const char* what, size_t min_entry) {
  int32_t n = r.i32(what);
  if (sized) {
    int32_t bytes = r.i32(what);
    if (bytes < 0)
      r.fail(std::string(what) + " byte size " + std::to_string(bytes) + " is negative");
    Reader body = r.sub(static_cast<size_t>(bytes), "frame");
    size_t count = body.check_count(n, what, min_entry);
    return Section{count, true, body};
  }
  size_t count = r.check_count(n, what, min_entry);
  return Section{count, false, r};
}

void close_section(Reader& r, Section& s, const char* what, bool exact) {
  if (s.sized) {
    if (exact && s.body.remaining() != 0) {
      s.body.fail(std::string(what) + ": " + std::to_string(s.body.remaining()) +
                  " bytes left over in the section (size field disagrees with the count)");
    }
  } else {
    r = s.body;  // the body reader continued from r: adopt its position
  }
}

void skip_channel_entries(Reader& r, size_t count, const char* what) {
  for (size_t i = 0; i < count; ++i) {
    (void)r.i32(what);  // id
    size_t channels = r.count(what, 4);
    for (size_t c = 0; c < channels; ++c) {
      size_t samples = r.count(what, 4);
      r.skip(samples * 4, what);
    }
  }
}

void read_frame(Reader& r, const Version& v, Frame& f) {
  const bool sized = v.at_least(4, 1);
  f.frame_number = r.i32("frame number");

  {  // marker sets
    Section s = open_section(r, sized, "marker-set count", 5);
    if (f.marker_sets.size() > s.count) f.marker_sets.resize(s.count);
    for (size_t i = 0; i < s.count; ++i) {
      if (i >= f.marker_sets.size()) f.marker_sets.emplace_back();
      MarkerSetData& m = f.marker_sets[i];
      s.body.cstr_into(m.name, "marker-set name");
      size_t n = s.body.count("marker-set marker count", 12);
      m.markers.resize(n);
      for (size_t k = 0; k < n; ++k) m.markers[k] = s.body.vec3("marker-set marker");
    }
    close_section(r, s, "marker sets", true);
  }
  {  // legacy "other" markers
    Section s = open_section(r, sized, "other-marker count", 12);
    f.other_markers.resize(s.count);
    for (size_t i = 0; i < s.count; ++i) f.other_markers[i] = s.body.vec3("other marker");
    close_section(r, s, "other markers", true);
  }
  {  // rigid bodies
    Section s = open_section(r, sized, "rigid-body count", kRigidBodyBytes);
    f.rigid_bodies.resize(s.count);
    for (size_t i = 0; i < s.count; ++i) f.rigid_bodies[i] = read_rigid_body(s.body);
    close_section(r, s, "rigid bodies", true);
  }
  {  // skeletons
    Section s = open_section(r, sized, "skeleton count", 8);
    f.skeletons.resize(s.count);
    for (size_t i = 0; i < s.count; ++i) {
      f.skeletons[i].id = s.body.i32("skeleton id");
      size_t bones = s.body.count("skeleton bone count", kRigidBodyBytes);
      f.skeletons[i].bones.resize(bones);
      for (size_t b = 0; b < bones; ++b) f.skeletons[i].bones[b] = read_rigid_body(s.body);
    }
    close_section(r, s, "skeletons", true);
  }
  f.asset_count = 0;
  if (sized) {  // assets (4.1+): skipped by size
    Section s = open_section(r, true, "asset count", 8);
    f.asset_count = static_cast<int32_t>(s.count);
    close_section(r, s, "assets", false);
  }
  {  // labeled markers
    Section s = open_section(r, sized, "labeled-marker count", kLabeledMarkerBytes);
    f.labeled_markers.resize(s.count);
    for (size_t i = 0; i < s.count; ++i) {
      LabeledMarker& m = f.labeled_markers[i];
      s.body.need(kLabeledMarkerBytes, "labeled marker");
      m.id = s.body.i32("labeled marker id");
      m.position_m = s.body.vec3("labeled marker position");
      m.size_m = s.body.f32("labeled marker size");
      m.params = s.body.i16("labeled marker params");
      m.residual_m = s.body.f32("labeled marker residual");
    }
    close_section(r, s, "labeled markers", true);
  }
  {  // force plates
    Section s = open_section(r, sized, "force-plate count", 8);
    f.force_plate_count = static_cast<int32_t>(s.count);
    if (!sized) skip_channel_entries(s.body, s.count, "force plate");
    close_section(r, s, "force plates", false);
  }
  {  // devices
    Section s = open_section(r, sized, "device count", 8);
    f.device_count = static_cast<int32_t>(s.count);
    if (!sized) skip_channel_entries(s.body, s.count, "device");
    close_section(r, s, "devices", false);
  }
  f.timecode = r.u32("timecode");
  f.timecode_subframe = r.u32("timecode subframe");
  f.timestamp_s = r.f64("timestamp");
  f.mid_exposure_ticks = r.u64("mid-exposure stamp");
  f.data_received_ticks = r.u64("data-received stamp");
  f.transmit_ticks = r.u64("transmit stamp");
  // Left: [precision 8] params 2 [eod 4]. Decide precision from the byte count (4.0 dispute).
  const size_t left = r.remaining();
  bool precision;
  if (v.at_least(4, 1)) {
    if (left != 10 && left != 14)
      r.fail("expected 10 or 14 bytes after the stamps, got " + std::to_string(left));
    precision = true;
  } else if (v.major == 4) {
    if (left != 2 && left != 6 && left != 10 && left != 14) {
      r.fail("expected 2, 6, 10 or 14 bytes after the stamps, got " + std::to_string(left));
    }
    precision = left >= 10;
  } else {
    if (left != 2 && left != 6)
      r.fail("expected 2 or 6 bytes after the stamps, got " + std::to_string(left));
    precision = false;
  }
  f.has_precision_timestamp = precision;
  f.precision_s = 0;
  f.precision_fraction = 0;
  if (precision) {
    f.precision_s = r.u32("precision timestamp");
    f.precision_fraction = r.u32("precision fraction");
  }
  f.params = r.i16("frame params");
  f.has_eod = r.remaining() == 4;
  if (f.has_eod) {
    int32_t eod = r.i32("end-of-data tag");
    if (eod != 0) r.fail("end-of-data tag is " + std::to_string(eod) + ", not 0");
  }
}

// ---- Descriptions -------------------------------------------------------------------------

RigidBodyDesc read_rigid_body_desc(Reader& r, const Version& v) {
  RigidBodyDesc d;
  d.name = r.cstr("rigid body name");
  d.id = r.i32("rigid body id");
  d.parent_id = r.i32("rigid body parent");
  d.offset_m = r.vec3("rigid body offset");
  if (v.at_least(4, 2)) {
    d.has_rotation_offset = true;
    d.rotation_offset = r.quat("rigid body rotation offset");
  }
  const bool names = v.at_least(4, 0);
  size_t n = r.count("rigid body marker count", names ? 17 : 16);
  d.markers.resize(n);
  for (size_t i = 0; i < n; ++i) d.markers[i].offset_m = r.vec3("marker offset");
  for (size_t i = 0; i < n; ++i) d.markers[i].active_label = r.i32("marker active label");
  if (names) {
    for (size_t i = 0; i < n; ++i) d.markers[i].name = r.cstr("marker name");
  }
  return d;
}

MarkerSetDesc read_marker_set_desc(Reader& r) {
  MarkerSetDesc d;
  d.name = r.cstr("marker set name");
  size_t n = r.count("marker set name count", 1);
  d.marker_names.resize(n);
  for (size_t i = 0; i < n; ++i) d.marker_names[i] = r.cstr("marker set marker name");
  return d;
}

void skip_names(Reader& r, const char* what) {
  size_t n = r.count(what, 1);
  for (size_t i = 0; i < n; ++i) (void)r.cstr(what);
}

void skip_force_plate_desc(Reader& r) {
  (void)r.i32("force plate id");
  (void)r.cstr("force plate serial");
  r.skip(4 * (2 + 3 + 144 + 12) + 4 + 4, "force plate description");
  skip_names(r, "force plate channel");
}

void skip_device_desc(Reader& r) {
  (void)r.i32("device id");
  (void)r.cstr("device name");
  (void)r.cstr("device serial");
  r.skip(8, "device type");
  skip_names(r, "device channel");
}

void skip_camera_desc(Reader& r) {
  (void)r.cstr("camera name");
  r.skip(28, "camera pose");
}

void read_model_defs(Reader& r, const Version& v, ModelDefinitions& out) {
  const bool sized = v.at_least(4, 1);
  out.dataset_count = r.i32("dataset count");
  size_t n = r.check_count(out.dataset_count, "dataset count", sized ? 8 : 4);
  for (size_t i = 0; i < n; ++i) {
    int32_t type = r.i32("dataset type");
    if (sized) {
      int32_t bytes = r.i32("dataset size");
      if (bytes < 0) r.fail("dataset size " + std::to_string(bytes) + " is negative");
      Reader body = r.sub(static_cast<size_t>(bytes), "dataset");
      // Fields newer than we know may follow: what is left in a dataset is skipped.
      if (type == 0) {
        out.marker_sets.push_back(read_marker_set_desc(body));
      } else if (type == 1) {
        out.rigid_bodies.push_back(read_rigid_body_desc(body, v));
      } else {
        out.skipped_types.push_back(type);
      }
      continue;
    }
    switch (type) {
      case 0: out.marker_sets.push_back(read_marker_set_desc(r)); break;
      case 1: out.rigid_bodies.push_back(read_rigid_body_desc(r, v)); break;
      case 3:
        skip_force_plate_desc(r);
        out.skipped_types.push_back(type);
        break;
      case 4:
        skip_device_desc(r);
        out.skipped_types.push_back(type);
        break;
      case 5:
        skip_camera_desc(r);
        out.skipped_types.push_back(type);
        break;
      default:
        // Skeletons (bone layout disputed before 4.1), assets, unknown: cannot be skipped.
        out.skipped_types.push_back(type);
        out.incomplete = true;
        return;
    }
  }
}

template <typename Fn>
ParseResult guarded(Fn&& fn) {
  try {
    fn();
  } catch (const Failure& f) {
    return failure(f);
  }
  return ParseResult{};
}

ParseResult unsupported(const Version& v, const char* what) {
  ParseResult r;
  r.ok = false;
  r.error = std::string(what) + ": NatNet " + v.to_string() +
            " is not supported (3.0 or newer is needed)";
  return r;
}

}  // namespace

ParseResult parse_header(const uint8_t* data, size_t size, uint16_t& id, const uint8_t*& payload,
                         size_t& payload_size) {
  if (size < kHeaderSize) {
    ParseResult r;
    r.ok = false;
    r.error = "datagram of " + std::to_string(size) + " bytes is shorter than the 4-byte header";
    return r;
  }
  uint16_t declared;
  std::memcpy(&id, data, 2);
  std::memcpy(&declared, data + 2, 2);
  if (size_t{declared} != size - kHeaderSize) {
    ParseResult r;
    r.ok = false;
    r.error = std::string(message_name(id)) + ": header declares " + std::to_string(declared) +
              " payload bytes, the datagram carries " + std::to_string(size - kHeaderSize) +
              (size_t{declared} > size - kHeaderSize ? " (truncated)" : " (oversized)");
    r.offset = 2;
    return r;
  }
  payload = data + kHeaderSize;
  payload_size = size - kHeaderSize;
  return ParseResult{};
}

ParseResult parse_server_info(const uint8_t* payload, size_t size, ServerInfo& out) {
  return guarded([&] {
    Reader r(payload, size, kHeaderSize, "server info");
    if (size < 264) r.fail("payload of " + std::to_string(size) + " bytes, at least 264 expected");
    const void* nul = std::memchr(payload, 0, 256);
    size_t len = nul ? static_cast<size_t>(static_cast<const uint8_t*>(nul) - payload) : 256;
    out.app_name.assign(reinterpret_cast<const char*>(payload), len);
    r.skip(256, "server name");
    uint8_t v[8];
    for (uint8_t& b : v) b = r.get<uint8_t>("versions");
    out.app_version = Version(v[0], v[1], v[2], v[3]);
    out.natnet_version = Version(v[4], v[5], v[6], v[7]);
    out.has_connection_info = size >= 279;
    if (out.has_connection_info) {
      out.clock_hz = r.u64("clock frequency");
      out.data_port = r.get<uint16_t>("data port");
      out.multicast = r.get<uint8_t>("multicast flag") != 0;
      for (uint8_t& b : out.multicast_group) b = r.get<uint8_t>("multicast group");
    } else {
      out.clock_hz = 0;
      out.data_port = 0;
      out.multicast = false;
      out.multicast_group = {0, 0, 0, 0};
    }
  });
}

ParseResult parse_model_definitions(const uint8_t* payload, size_t size, const Version& version,
                                    ModelDefinitions& out) {
  out = ModelDefinitions{};
  if (!version_supported(version)) return unsupported(version, "model definitions");
  return guarded([&] {
    Reader r(payload, size, kHeaderSize, "model definitions");
    read_model_defs(r, version, out);
  });
}

ParseResult parse_frame(const uint8_t* payload, size_t size, const Version& version, Frame& out) {
  if (!version_supported(version)) return unsupported(version, "frame");
  return guarded([&] {
    Reader r(payload, size, kHeaderSize, "frame");
    read_frame(r, version, out);
  });
}

ParseResult parse_response(const uint8_t* payload, size_t size, Response& out) {
  out = Response{};
  if (size == 4) {
    out.is_raw4 = true;
    std::memcpy(out.raw.data(), payload, 4);
  } else {
    const void* nul = std::memchr(payload, 0, size);
    size_t len = nul ? static_cast<size_t>(static_cast<const uint8_t*>(nul) - payload) : size;
    out.text.assign(reinterpret_cast<const char*>(payload), len);
  }
  return ParseResult{};
}

ParseResult parse_echo_response(const uint8_t* payload, size_t size, EchoResponse& out) {
  return guarded([&] {
    Reader r(payload, size, kHeaderSize, "echo response");
    out.request_stamp = r.u64("echoed stamp");
    out.server_ticks = r.u64("server ticks");
    if (r.remaining() != 0) r.fail(std::to_string(r.remaining()) + " unexpected trailing bytes");
  });
}

ParseResult parse_message(const uint8_t* data, size_t size, const Version& version, Message& out) {
  const uint8_t* payload = nullptr;
  size_t n = 0;
  ParseResult h = parse_header(data, size, out.id, payload, n);
  if (!h) return h;
  out.payload_size = n;
  switch (out.id) {
    case kServerInfo: return parse_server_info(payload, n, out.server_info);
    case kModelDef: return parse_model_definitions(payload, n, version, out.model_defs);
    case kFrameOfData: return parse_frame(payload, n, version, out.frame);
    case kResponse: return parse_response(payload, n, out.response);
    case kEchoResponse: return parse_echo_response(payload, n, out.echo);
    case kMessageString:
    case kRequest: {
      const void* nul = std::memchr(payload, 0, n);
      size_t len = nul ? static_cast<size_t>(static_cast<const uint8_t*>(nul) - payload) : n;
      out.text.assign(reinterpret_cast<const char*>(payload), len);
      return ParseResult{};
    }
    case kUnrecognizedRequest:
    case kUnrecognizedRequestAlt:
    case kConnect:
    case kRequestModelDef:
    case kRequestFrameOfData:
    case kDisconnect:
    case kKeepAlive:
    case kDisconnectByTimeout:
    case kEchoRequest:
    case kDiscovery: return ParseResult{};  // payload not needed by a client
    default: {
      ParseResult r;
      r.ok = false;
      r.error = "unknown message id " + std::to_string(out.id);
      return r;
    }
  }
}

}  // namespace steadyhand::natnet
