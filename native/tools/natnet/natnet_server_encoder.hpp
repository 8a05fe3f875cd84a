// The NatNet emulator's own encoder (server side) and its decoder for the few client
// messages it reads. Deliberately independent of the client's parser/encoder in
// native/src/drivers/natnet: a bug shared by both sides cannot pass the golden tests.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace steadyhand::natnet_emu {

using Bytes = std::vector<uint8_t>;
using Ver = std::array<uint8_t, 4>;  ///< major, minor, build, revision

constexpr uint16_t kIdConnect = 0, kIdServerInfo = 1, kIdRequest = 2, kIdResponse = 3,
                   kIdRequestModelDef = 4, kIdModelDef = 5, kIdRequestFrame = 6, kIdFrame = 7,
                   kIdMessageString = 8, kIdDisconnect = 9, kIdKeepAlive = 10, kIdEchoRequest = 12,
                   kIdEchoResponse = 13, kIdDiscovery = 14, kIdUnrecognized = 100;

inline bool ver_at_least(const Ver& v, int major, int minor) {
  return v[0] > major || (v[0] == major && v[1] >= minor);
}

struct ServerInfoOut {
  std::string app_name = "Motive";
  Ver app_version{3, 1, 0, 0};
  Ver natnet_version{4, 1, 0, 0};
  uint64_t clock_hz = 10000000;
  uint16_t data_port = 1511;
  bool multicast = false;
  std::array<uint8_t, 4> group{239, 255, 42, 99};
  bool legacy_264 = false;  ///< omit the 3.0+ connection block (fault: pre-3.0 server info)
};

struct MarkerDef {
  std::array<float, 3> offset{};
  int32_t active_label = 0;
  std::string name;
};

struct RigidBodyDef {
  std::string name;
  int32_t id = 1;
  int32_t parent_id = -1;
  std::array<float, 3> offset{};
  std::array<float, 4> rotation_offset{0, 0, 0, 1};  ///< sent from 4.2 on
  std::vector<MarkerDef> markers;
};

struct MarkerSetDef {
  std::string name;
  std::vector<std::string> marker_names;
};

/// Descriptions, sent as: every rigid body, then every marker set (Motive's order in the
/// golden scene).
struct SceneDefs {
  std::vector<RigidBodyDef> rigid_bodies;
  std::vector<MarkerSetDef> marker_sets;
};

struct RigidBodyOut {
  int32_t id = 1;
  std::array<float, 3> position{};
  std::array<float, 4> orientation{0, 0, 0, 1};  ///< x, y, z, w
  float mean_error = 0;
  int16_t params = 1;
};

struct LabeledMarkerOut {
  int32_t id = 0;
  std::array<float, 3> position{};
  float size = 0;
  int16_t params = 0;
  float residual = 0;
};

struct MarkerSetOut {
  std::string name;
  std::vector<std::array<float, 3>> markers;
};

struct FrameOut {
  int32_t frame_number = 0;
  std::vector<MarkerSetOut> marker_sets;
  std::vector<std::array<float, 3>> other_markers;
  std::vector<RigidBodyOut> rigid_bodies;
  std::vector<LabeledMarkerOut> labeled_markers;
  uint32_t timecode = 0, timecode_subframe = 0;
  double timestamp = 0;
  uint64_t mid_exposure = 0, data_received = 0, transmit = 0;
  uint32_t precision_s = 0, precision_fraction = 0;
  int16_t params = 0;
};

struct FrameLayout {
  Ver version{4, 1, 0, 0};
  bool end_of_data = true;
  bool precision_in_4_0 = false;  ///< Python-SDK variant of 4.0 frames
  /// Fault injection: write this rigid-body count instead of the true one.
  std::optional<int32_t> lie_rigid_body_count;
  /// Fault injection (4.1+): add this to the rigid-body section's byte size.
  int32_t rigid_body_size_error = 0;
};

Bytes encode_server_info(const ServerInfoOut& info);
Bytes encode_model_defs(const SceneDefs& scene, const Ver& version);
Bytes encode_frame(const FrameOut& frame, const FrameLayout& layout);
Bytes encode_response_int(int32_t value);
Bytes encode_response_float(float value);
Bytes encode_response_string(const std::string& text);
Bytes encode_echo_response(uint64_t echoed, uint64_t server_ticks);
Bytes encode_unrecognized();
Bytes encode_message_string(const std::string& text);

/// What the emulator reads from a NAT_CONNECT payload (any length is accepted).
struct ClientHello {
  size_t payload_size = 0;
  std::string name;
  Ver app_version{0, 0, 0, 0};
  Ver natnet_version{0, 0, 0, 0};
  bool subscribed_data_only = false;
  Ver requested_bitstream{0, 0, 0, 0};
};
ClientHello decode_connect(const uint8_t* payload, size_t size);

}  // namespace steadyhand::natnet_emu
