// The Yost Labs 3-Space 2.x serial driver: `yost:PORT?key=value&...` (keys: docs/yost.md).
#pragma once

#include <array>
#include <memory>
#include <string>

#include "base/driver.hpp"
#include "drivers/yost/transport.hpp"

namespace steadyhand::yost {

enum class DataKind { Corrected = 0, Raw = 1 };

/// Everything a yost: URI configures (validated).
struct YostConfig {
  std::string port;  ///< as given (symlinks are resolved at each open)
  sh_hand hand = SH_HAND_RIGHT;
  sh_segment segment = SH_SEGMENT_NONE;  ///< none = unbound channel
  std::string name;                      ///< channel name; default: the port's file name
  int baud = 115200;
  double rate_hz = 200.0;
  DataKind data = DataKind::Corrected;
  std::array<double, 3> raw_scale{{0, 0, 0}};  ///< data=raw: rad/s, g, gauss per count
  TransportKind transport = TransportKind::Auto;
  double accel_sign = 1.0;  ///< +1: the device reports +1 g up at rest
  int reply_timeout_ms = 1000;
  double stall_timeout_s = 0.5;  ///< silence before the stream is re-armed
  double reconnect_max_s = 1.0;  ///< back-off cap while the device is absent
};

/// Parses and validates a yost: URI. Throws Error(SH_ERROR_URI) naming the key.
YostConfig parse_yost_uri(const Uri& uri);

std::unique_ptr<Driver> make_yost_driver(const Uri& uri);

}  // namespace steadyhand::yost
