// NatNet (OptiTrack Motive streaming) protocol: message ids and the typed messages the
// client-side parser produces. Pure data, no I/O. Facts: docs/natnet.md.
//
// Every multi-byte field on the wire is little-endian; the layout of frames and descriptions
// depends on the NatNet ("bitstream") version the server announced in its server info.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace steadyhand::natnet {

/// Message ids (u16 at offset 0 of every datagram).
enum MessageId : uint16_t {
  kConnect = 0,
  kServerInfo = 1,
  kRequest = 2,
  kResponse = 3,
  kRequestModelDef = 4,
  kModelDef = 5,
  kRequestFrameOfData = 6,
  kFrameOfData = 7,
  kMessageString = 8,
  kDisconnect = 9,
  kKeepAlive = 10,
  kDisconnectByTimeout = 11,
  kEchoRequest = 12,
  kEchoResponse = 13,
  kDiscovery = 14,
  kUnrecognizedRequest = 100,
  kUnrecognizedRequestAlt = 256,  ///< claimed by one open-source client; accepted too
};

constexpr size_t kHeaderSize = 4;
constexpr size_t kMaxPayload = 65503;  ///< SDK constant
constexpr size_t kMaxDatagram = 65536;
constexpr uint16_t kDefaultCommandPort = 1510;
constexpr uint16_t kDefaultDataPort = 1511;
constexpr std::array<uint8_t, 4> kDefaultGroup = {239, 255, 42, 99};

/// A NatNet version [major, minor, build, revision].
struct Version {
  uint8_t major = 0, minor = 0, build = 0, revision = 0;

  constexpr Version() = default;
  constexpr Version(uint8_t ma, uint8_t mi, uint8_t b = 0, uint8_t r = 0)
      : major(ma), minor(mi), build(b), revision(r) {}
  constexpr uint32_t packed() const {
    return (uint32_t{major} << 24) | (uint32_t{minor} << 16) | (uint32_t{build} << 8) | revision;
  }
  constexpr bool at_least(uint8_t ma, uint8_t mi) const {
    return major > ma || (major == ma && minor >= mi);
  }
  friend constexpr bool operator==(const Version& a, const Version& b) {
    return a.packed() == b.packed();
  }
  friend constexpr bool operator!=(const Version& a, const Version& b) { return !(a == b); }
  /// "4.1.0.0"
  std::string to_string() const;
  /// "4.1", "4.1.0" or "4.1.0.0"; returns false on anything else.
  static bool parse(const std::string& text, Version& out);
};

struct Vec3f {
  float x = 0, y = 0, z = 0;
};
struct Quatf {
  float x = 0, y = 0, z = 0, w = 1;
};

/// NAT_SERVERINFO.
struct ServerInfo {
  std::string app_name;  ///< read up to the first NUL (bytes after it are junk in Motive)
  Version app_version;
  Version natnet_version;            ///< drives the frame / description parser
  bool has_connection_info = false;  ///< payload was 279 bytes (3.0+), not 264
  uint64_t clock_hz = 0;             ///< high-resolution tick frequency
  uint16_t data_port = 0;
  bool multicast = false;
  std::array<uint8_t, 4> multicast_group{};  ///< address order
};

/// NAT_CONNECT (decoded by the emulator with its own code; the client only encodes it).
struct ConnectRequest {
  std::string client_name;  ///< at most 255 bytes
  Version client_app_version;
  Version client_natnet_version;
  bool subscribed_data_only = false;
  Version requested_bitstream;     ///< 0.0.0.0 = server default
  size_t trailing_zero_bytes = 0;  ///< the Python SDK sends 2, the C++ sample 4
};

struct MarkerDesc {
  Vec3f offset_m;
  int32_t active_label = 0;
  std::string name;  ///< 4.0+
};

/// Data description type 1.
struct RigidBodyDesc {
  std::string name;
  int32_t id = 0;
  int32_t parent_id = -1;
  Vec3f offset_m;
  bool has_rotation_offset = false;  ///< 4.2+
  Quatf rotation_offset;
  std::vector<MarkerDesc> markers;
};

/// Data description type 0.
struct MarkerSetDesc {
  std::string name;
  std::vector<std::string> marker_names;
};

/// NAT_MODELDEF.
struct ModelDefinitions {
  int32_t dataset_count = 0;
  std::vector<MarkerSetDesc> marker_sets;
  std::vector<RigidBodyDesc> rigid_bodies;
  /// Datasets of other types (skeletons, force plates, devices, cameras, assets), skipped.
  std::vector<int32_t> skipped_types;
  /// Before 4.1 descriptions have no sizes: parsing stops at a type that cannot be skipped
  /// safely (skeleton, asset, unknown); the rest is not decoded.
  bool incomplete = false;
};

struct RigidBody {
  int32_t id = 0;
  Vec3f position_m;
  Quatf orientation;  ///< qx, qy, qz, qw as on the wire
  float mean_error_m = 0;
  int16_t params = 0;
  bool tracking_valid() const { return (params & 0x01) != 0; }
};

struct LabeledMarker {
  int32_t id = 0;
  Vec3f position_m;
  float size_m = 0;
  int16_t params = 0;
  float residual_m = 0;
  bool occluded() const { return (params & 0x01) != 0; }
};

struct MarkerSetData {
  std::string name;
  std::vector<Vec3f> markers;
};

struct SkeletonData {
  int32_t id = 0;
  std::vector<RigidBody> bones;
};

/// NAT_FRAMEOFDATA.
struct Frame {
  int32_t frame_number = 0;
  std::vector<MarkerSetData> marker_sets;
  std::vector<Vec3f> other_markers;
  std::vector<RigidBody> rigid_bodies;
  std::vector<SkeletonData> skeletons;
  int32_t asset_count = 0;  ///< 4.1+; entries skipped by size
  std::vector<LabeledMarker> labeled_markers;
  int32_t force_plate_count = 0;  ///< entries skipped
  int32_t device_count = 0;       ///< entries skipped
  uint32_t timecode = 0, timecode_subframe = 0;
  double timestamp_s = 0;  ///< seconds since the server started
  uint64_t mid_exposure_ticks = 0, data_received_ticks = 0, transmit_ticks = 0;
  bool has_precision_timestamp = false;
  uint32_t precision_s = 0, precision_fraction = 0;
  int16_t params = 0;
  bool has_eod = false;  ///< the end-of-data tag was present
  bool recording() const { return (params & 0x01) != 0; }
  bool models_changed() const { return (params & 0x02) != 0; }
};

/// NAT_RESPONSE: 4 raw bytes (int32 status or float32) or a string.
struct Response {
  bool is_raw4 = false;
  std::array<uint8_t, 4> raw{};
  std::string text;
  int32_t as_int() const;
  float as_float() const;
};

struct EchoResponse {
  uint64_t request_stamp = 0;
  uint64_t server_ticks = 0;
};

/// Any decoded message. Only the member matching `id` is filled.
struct Message {
  uint16_t id = 0;
  size_t payload_size = 0;
  ServerInfo server_info;
  ModelDefinitions model_defs;
  Frame frame;
  Response response;
  EchoResponse echo;
  std::string text;  ///< NAT_MESSAGESTRING, NAT_REQUEST
};

}  // namespace steadyhand::natnet
