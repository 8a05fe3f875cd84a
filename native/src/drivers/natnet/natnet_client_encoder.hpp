// Client-side NatNet encoder: the messages a client sends to the server's command port.
// Pure; each function returns one complete datagram (4-byte header + payload).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "drivers/natnet/natnet_protocol.hpp"

namespace steadyhand::natnet {

/// NAT_CONNECT in the 4.x form: 256-byte zero-padded name, app version, NatNet version,
/// subscribedDataOnly, requested bitstream (269 bytes), then `trailing_zero_bytes` zeros.
/// Throws std::invalid_argument if the name does not fit in 255 bytes.
std::vector<uint8_t> encode_connect(const ConnectRequest& request);
/// The connect steadyhand's driver sends: name "steadyhand", the library version as app
/// version, NatNet 4.1.0.0 as client version, all data, server-default bitstream.
ConnectRequest default_connect_request();

std::vector<uint8_t> encode_request_model_def();
std::vector<uint8_t> encode_keep_alive();
std::vector<uint8_t> encode_disconnect();
std::vector<uint8_t> encode_request_frame();
/// NAT_REQUEST with a NUL-terminated command ("FrameRate", "Bitstream,4.1").
std::vector<uint8_t> encode_request(const std::string& command);
/// NAT_ECHOREQUEST carrying a client timestamp.
std::vector<uint8_t> encode_echo_request(uint64_t client_stamp);

}  // namespace steadyhand::natnet
