#include "natnet/natnet_server_encoder.hpp"

#include <cstring>
#include <stdexcept>

namespace steadyhand::natnet_emu {
namespace {

// Little-endian byte writer with a message header whose size is filled in at the end.
class Out {
 public:
  explicit Out(uint16_t id) {
    u16(id);
    u16(0);
  }

  void u8(uint8_t v) { b_.push_back(v); }
  void u16(uint16_t v) { raw(&v, 2); }
  void i16(int16_t v) { raw(&v, 2); }
  void i32(int32_t v) { raw(&v, 4); }
  void u32(uint32_t v) { raw(&v, 4); }
  void u64(uint64_t v) { raw(&v, 8); }
  void f32(float v) { raw(&v, 4); }
  void f64(double v) { raw(&v, 8); }
  void f32s(const float* v, size_t n) {
    for (size_t i = 0; i < n; ++i) f32(v[i]);
  }
  void str(const std::string& s) {
    b_.insert(b_.end(), s.begin(), s.end());
    b_.push_back(0);
  }
  void zeros(size_t n) { b_.insert(b_.end(), n, 0); }
  void ver(const Ver& v) { b_.insert(b_.end(), v.begin(), v.end()); }

  size_t size() const { return b_.size(); }
  /// Reserves an i32 to patch later; returns its position.
  size_t placeholder() {
    size_t at = b_.size();
    i32(0);
    return at;
  }
  void patch_i32(size_t at, int32_t v) { std::memcpy(b_.data() + at, &v, 4); }

  Bytes finish() {
    size_t payload = b_.size() - 4;
    if (payload > 65503) throw std::length_error("NatNet payload over 65503 bytes");
    uint16_t n = static_cast<uint16_t>(payload);
    std::memcpy(b_.data() + 2, &n, 2);
    return std::move(b_);
  }

 private:
  void raw(const void* p, size_t n) {
    const auto* c = static_cast<const uint8_t*>(p);  // little-endian host
    b_.insert(b_.end(), c, c + n);
  }
  Bytes b_;
};

// Section opener for frames: count [+ byte size from 4.1]; closes by patching the size.
struct SectionScope {
  Out& out;
  bool sized;
  size_t size_at = 0;
  size_t body_start = 0;
  int32_t size_error = 0;
  SectionScope(Out& o, bool s, int32_t count) : out(o), sized(s) {
    out.i32(count);
    if (sized) size_at = out.placeholder();
    body_start = out.size();
  }
  void close() {
    if (sized) out.patch_i32(size_at, static_cast<int32_t>(out.size() - body_start) + size_error);
  }
};

void rigid_body_entry(Out& o, const RigidBodyOut& rb) {
  o.i32(rb.id);
  o.f32s(rb.position.data(), 3);
  o.f32s(rb.orientation.data(), 4);
  o.f32(rb.mean_error);
  o.i16(rb.params);
}

}  // namespace

Bytes encode_server_info(const ServerInfoOut& info) {
  Out o(kIdServerInfo);
  if (info.app_name.size() > 255) throw std::invalid_argument("server name too long");
  std::string name = info.app_name;
  o.str(name);
  o.zeros(256 - name.size() - 1);
  o.ver(info.app_version);
  o.ver(info.natnet_version);
  if (!info.legacy_264) {
    o.u64(info.clock_hz);
    o.u16(info.data_port);
    o.u8(info.multicast ? 1 : 0);
    for (uint8_t b : info.group) o.u8(b);
  }
  return o.finish();
}

Bytes encode_model_defs(const SceneDefs& scene, const Ver& v) {
  const bool sized = ver_at_least(v, 4, 1);
  Out o(kIdModelDef);
  o.i32(static_cast<int32_t>(scene.rigid_bodies.size() + scene.marker_sets.size()));
  for (const RigidBodyDef& rb : scene.rigid_bodies) {
    o.i32(1);
    size_t size_at = sized ? o.placeholder() : 0;
    size_t start = o.size();
    o.str(rb.name);
    o.i32(rb.id);
    o.i32(rb.parent_id);
    o.f32s(rb.offset.data(), 3);
    if (ver_at_least(v, 4, 2)) o.f32s(rb.rotation_offset.data(), 4);
    o.i32(static_cast<int32_t>(rb.markers.size()));
    for (const MarkerDef& m : rb.markers) o.f32s(m.offset.data(), 3);
    for (const MarkerDef& m : rb.markers) o.i32(m.active_label);
    if (ver_at_least(v, 4, 0)) {
      for (const MarkerDef& m : rb.markers) o.str(m.name);
    }
    if (sized) o.patch_i32(size_at, static_cast<int32_t>(o.size() - start));
  }
  for (const MarkerSetDef& ms : scene.marker_sets) {
    o.i32(0);
    size_t size_at = sized ? o.placeholder() : 0;
    size_t start = o.size();
    o.str(ms.name);
    o.i32(static_cast<int32_t>(ms.marker_names.size()));
    for (const std::string& n : ms.marker_names) o.str(n);
    if (sized) o.patch_i32(size_at, static_cast<int32_t>(o.size() - start));
  }
  return o.finish();
}

Bytes encode_frame(const FrameOut& f, const FrameLayout& layout) {
  const Ver& v = layout.version;
  const bool sized = ver_at_least(v, 4, 1);
  Out o(kIdFrame);
  o.i32(f.frame_number);
  {
    SectionScope s(o, sized, static_cast<int32_t>(f.marker_sets.size()));
    for (const MarkerSetOut& ms : f.marker_sets) {
      o.str(ms.name);
      o.i32(static_cast<int32_t>(ms.markers.size()));
      for (const auto& m : ms.markers) o.f32s(m.data(), 3);
    }
    s.close();
  }
  {
    SectionScope s(o, sized, static_cast<int32_t>(f.other_markers.size()));
    for (const auto& m : f.other_markers) o.f32s(m.data(), 3);
    s.close();
  }
  {
    int32_t count = layout.lie_rigid_body_count ? *layout.lie_rigid_body_count
                                                : static_cast<int32_t>(f.rigid_bodies.size());
    SectionScope s(o, sized, count);
    s.size_error = layout.rigid_body_size_error;
    for (const RigidBodyOut& rb : f.rigid_bodies) rigid_body_entry(o, rb);
    s.close();
  }
  {  // skeletons: none emulated
    SectionScope s(o, sized, 0);
    s.close();
  }
  if (sized) {  // assets (4.1+): none emulated
    SectionScope s(o, true, 0);
    s.close();
  }
  {
    SectionScope s(o, sized, static_cast<int32_t>(f.labeled_markers.size()));
    for (const LabeledMarkerOut& m : f.labeled_markers) {
      o.i32(m.id);
      o.f32s(m.position.data(), 3);
      o.f32(m.size);
      o.i16(m.params);
      o.f32(m.residual);
    }
    s.close();
  }
  {  // force plates
    SectionScope s(o, sized, 0);
    s.close();
  }
  {  // devices
    SectionScope s(o, sized, 0);
    s.close();
  }
  o.u32(f.timecode);
  o.u32(f.timecode_subframe);
  o.f64(f.timestamp);
  o.u64(f.mid_exposure);
  o.u64(f.data_received);
  o.u64(f.transmit);
  bool precision = sized || (v[0] == 4 && layout.precision_in_4_0);
  if (precision) {
    o.u32(f.precision_s);
    o.u32(f.precision_fraction);
  }
  o.i16(f.params);
  if (layout.end_of_data) o.i32(0);
  return o.finish();
}

Bytes encode_response_int(int32_t value) {
  Out o(kIdResponse);
  o.i32(value);
  return o.finish();
}

Bytes encode_response_float(float value) {
  Out o(kIdResponse);
  o.f32(value);
  return o.finish();
}

Bytes encode_response_string(const std::string& text) {
  Out o(kIdResponse);
  o.str(text);
  return o.finish();
}

Bytes encode_echo_response(uint64_t echoed, uint64_t server_ticks) {
  Out o(kIdEchoResponse);
  o.u64(echoed);
  o.u64(server_ticks);
  return o.finish();
}

Bytes encode_unrecognized() {
  Out o(kIdUnrecognized);
  return o.finish();
}

Bytes encode_message_string(const std::string& text) {
  Out o(kIdMessageString);
  o.str(text);
  return o.finish();
}

ClientHello decode_connect(const uint8_t* payload, size_t size) {
  ClientHello h;
  h.payload_size = size;
  if (size == 0) return h;
  size_t name_len = 0;
  size_t limit = size < 256 ? size : 256;
  while (name_len < limit && payload[name_len] != 0) ++name_len;
  h.name.assign(reinterpret_cast<const char*>(payload), name_len);
  auto ver_at = [&](size_t at, Ver& out) {
    if (size >= at + 4) std::memcpy(out.data(), payload + at, 4);
  };
  ver_at(256, h.app_version);
  ver_at(260, h.natnet_version);
  if (size >= 265) h.subscribed_data_only = payload[264] != 0;
  ver_at(265, h.requested_bitstream);
  return h;
}

}  // namespace steadyhand::natnet_emu
