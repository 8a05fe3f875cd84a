// The NatNet source: `natnet://SERVER[:PORT]?...` (keys: docs/natnet.md). One channel: the
// wrist, from a rigid body (SH_CHANNEL_RIGID_BODY, position + orientation) or a labeled
// marker (SH_CHANNEL_POSITION), in the tracking frame (right-handed, Y up, metres).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "base/driver.hpp"

namespace steadyhand::natnet {

struct NatNetOptions {
  enum class Mode { Auto, Unicast, Multicast };
  enum class Target { FirstRigidBody, RigidBodyId, RigidBodyName, Marker };
  std::string host;
  uint16_t command_port = 1510;
  Mode mode = Mode::Auto;
  std::optional<uint32_t> group_be;      ///< override of the server-info group
  std::optional<uint16_t> data_port;     ///< override of the server-info data port
  std::optional<uint32_t> interface_be;  ///< local interface address
  Target target = Target::FirstRigidBody;
  int32_t target_id = 0;  ///< rigid body streaming id or labeled marker id
  std::string target_name;
  sh_hand hand = SH_HAND_RIGHT;
  Eigen::Vector3f offset_m = Eigen::Vector3f::Zero();  ///< marker -> wrist, wrist frame
  bool z_up = false;                                   ///< Motive "Up Axis = Z": convert to Y up
  double timeout_s = 2.0;                              ///< silence before the server counts as gone
};

/// Parses and validates the URI (throws Error(SH_ERROR_URI) naming the key).
NatNetOptions parse_natnet_options(const Uri& uri);

std::unique_ptr<Driver> make_natnet_driver(const Uri& uri);

}  // namespace steadyhand::natnet
