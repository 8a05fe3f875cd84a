// A pose output's URI (docs/uris.md "Pose outputs"):
//   vmc://HOST[:PORT][?rate_hz=R&hands=both|left|right&trackers=B]   (port 39539)
//   osc://HOST:PORT[?rate_hz=R&hands=...&prefix=/ADDRESS]
#pragma once

#include <cstdint>
#include <string>

namespace steadyhand::output {

enum class Protocol { kVmc, kOsc };

struct OutputConfig {
  Protocol protocol = Protocol::kVmc;
  std::string uri;
  std::string host;
  uint32_t addr_be = 0;  ///< the resolved IPv4 address, network byte order
  uint16_t port = 0;
  double rate_hz = 60;
  bool hands[2] = {true, true};        ///< indexed by sh_hand
  bool trackers = true;                ///< vmc: the wrists as /VMC/Ext/Tra/Pos trackers
  std::string prefix = "/steadyhand";  ///< osc: the address prefix
};

/// The VMC Marionette's (receiver's) default port.
constexpr uint16_t kVmcDefaultPort = 39539;
constexpr double kDefaultRate_hz = 60;

/// Parses and validates an output URI and resolves its host (IPv4). Throws Error(SH_ERROR_URI)
/// naming the fault, Error(SH_ERROR_UNKNOWN_SCHEME) for another scheme, Error(SH_ERROR_DEVICE)
/// when the host cannot be resolved.
OutputConfig parse_output_uri(const std::string& uri);

}  // namespace steadyhand::output
