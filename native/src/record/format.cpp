#include "record/format.hpp"

#include "record/crc32c.hpp"

namespace steadyhand::record {
namespace {

// Cursor over a payload: floats as their IEEE-754 bit patterns (bit-exact round trip).
struct Out {
  uint8_t* p;
  void u32(uint32_t v) {
    put_u32(p, v);
    p += 4;
  }
  void i64(int64_t v) {
    put_u64(p, static_cast<uint64_t>(v));
    p += 8;
  }
  void f32(float v) {
    uint32_t bits;
    std::memcpy(&bits, &v, 4);
    u32(bits);
  }
  void vec(const Eigen::Vector3f& v) {
    f32(v.x());
    f32(v.y());
    f32(v.z());
  }
  void quat(const Eigen::Quaternionf& q) {
    f32(q.x());
    f32(q.y());
    f32(q.z());
    f32(q.w());
  }
};

struct In {
  const uint8_t* p;
  uint32_t u32() {
    uint32_t v = get_u32(p);
    p += 4;
    return v;
  }
  int64_t i64() {
    uint64_t v = get_u64(p);
    p += 8;
    return static_cast<int64_t>(v);
  }
  float f32() {
    uint32_t bits = u32();
    float v;
    std::memcpy(&v, &bits, 4);
    return v;
  }
  Eigen::Vector3f vec() {
    float x = f32(), y = f32(), z = f32();
    return Eigen::Vector3f(x, y, z);
  }
  Eigen::Quaternionf quat() {
    float x = f32(), y = f32(), z = f32(), w = f32();
    return Eigen::Quaternionf(w, x, y, z);
  }
};

}  // namespace

const char* record_type_name(uint16_t type) {
  switch (type) {
    case kSession: return "session";
    case kSource: return "source";
    case kChannel: return "channel";
    case kCalibration: return "calibration";
    case kEnd: return "end";
    case kImu: return "imu";
    case kPosition: return "position";
    default: return "unknown";
  }
}

void encode_preamble(uint8_t out[kPreambleSize], uint32_t version) {
  std::memcpy(out, kMagic, 8);
  put_u32(out + 8, version);
  put_u32(out + 12, crc32c(out, 12));
}

size_t frame_record(uint8_t* out, uint16_t type, const void* payload, size_t size) {
  put_u32(out, kSync);
  put_u32(out + 4, static_cast<uint32_t>(size));
  put_u16(out + 8, type);
  put_u16(out + 10, 0);
  if (size) std::memcpy(out + kRecordHeaderSize, payload, size);
  uint32_t crc = crc32c(out + 4, 8);
  crc = crc32c(out + kRecordHeaderSize, size, crc);
  put_u32(out + 12, crc);
  return kRecordHeaderSize + size;
}

void append_record(std::vector<uint8_t>& out, uint16_t type, const void* payload, size_t size) {
  size_t at = out.size();
  out.resize(at + kRecordHeaderSize + size);
  frame_record(out.data() + at, type, payload, size);
}

size_t encode_imu(const ImuRecord& r, uint8_t* out) {
  const ImuSample& s = r.sample;
  Out o{out};
  o.u32(r.channel);
  o.u32((s.has_mag ? kImuHasMag : 0u) | (s.has_truth ? kImuHasTruth : 0u));
  o.i64(s.time_ns);
  o.i64(r.arrival_ns);
  o.i64(s.device_time_ns);
  o.vec(s.gyro_rad_s);
  o.vec(s.accel_m_s2);
  o.vec(s.mag_uT);
  if (s.has_truth) {
    o.quat(s.truth);
    o.quat(s.truth_segment);
    o.vec(s.bias_truth_rad_s);
  }
  return static_cast<size_t>(o.p - out);
}

bool decode_imu(const uint8_t* p, size_t size, ImuRecord& r) {
  if (size < kImuPayloadBase) return false;
  In in{p};
  r = ImuRecord{};
  ImuSample& s = r.sample;
  r.channel = in.u32();
  uint32_t flags = in.u32();
  s.has_mag = (flags & kImuHasMag) != 0;
  s.has_truth = (flags & kImuHasTruth) != 0;
  if (size != kImuPayloadBase + (s.has_truth ? kImuPayloadTruth : 0)) return false;
  s.time_ns = in.i64();
  r.arrival_ns = in.i64();
  s.device_time_ns = in.i64();
  s.gyro_rad_s = in.vec();
  s.accel_m_s2 = in.vec();
  s.mag_uT = in.vec();
  if (s.has_truth) {
    s.truth = in.quat();
    s.truth_segment = in.quat();
    s.bias_truth_rad_s = in.vec();
  }
  return true;
}

size_t encode_position(const PositionRecord& r, uint8_t* out) {
  const PositionSample& s = r.sample;
  Out o{out};
  o.u32(r.channel);
  o.u32((s.tracked ? kPosTracked : 0u) | (s.has_orientation ? kPosHasOrientation : 0u) |
        (s.has_truth ? kPosHasTruth : 0u));
  o.i64(s.time_ns);
  o.i64(r.arrival_ns);
  o.i64(s.device_time_ns);
  o.vec(s.position_m);
  o.quat(s.orientation);
  if (s.has_truth) o.vec(s.position_truth_m);
  return static_cast<size_t>(o.p - out);
}

bool decode_position(const uint8_t* p, size_t size, PositionRecord& r) {
  if (size < kPosPayloadBase) return false;
  In in{p};
  r = PositionRecord{};
  PositionSample& s = r.sample;
  r.channel = in.u32();
  uint32_t flags = in.u32();
  s.tracked = (flags & kPosTracked) != 0;
  s.has_orientation = (flags & kPosHasOrientation) != 0;
  s.has_truth = (flags & kPosHasTruth) != 0;
  if (size != kPosPayloadBase + (s.has_truth ? kPosPayloadTruth : 0)) return false;
  s.time_ns = in.i64();
  r.arrival_ns = in.i64();
  s.device_time_ns = in.i64();
  s.position_m = in.vec();
  s.orientation = in.quat();
  if (s.has_truth) s.position_truth_m = in.vec();
  return true;
}

}  // namespace steadyhand::record
