// The client-side NatNet parser: bytes in, typed message out. Pure (no I/O, no globals,
// thread-compatible). Every read is bounded by the datagram; counts from the wire are checked
// against the bytes that remain before anything is sized from them, so a hostile datagram of
// N bytes can never make the parser allocate more than O(N).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "drivers/natnet/natnet_protocol.hpp"

namespace steadyhand::natnet {

struct ParseResult {
  bool ok = true;
  std::string error;  ///< "frame: rigid-body count 1000000 needs more than the 120 bytes left"
  size_t offset = 0;  ///< payload offset where the problem was found
  explicit operator bool() const { return ok; }
};

/// Frame layouts and description layouts handled (see docs/natnet.md):
///   3.0 / 3.1 / 4.0 : no section sizes; 4.0 precision timestamps decided by the byte count
///   4.1+            : section sizes, asset section, precision timestamps
///   4.2+            : rigid-body descriptions carry a rotation offset
/// Versions below 3.0 are rejected with an error naming the version.
bool version_supported(const Version& v);

/// Splits a datagram into id and payload; checks the header's payload count against the
/// datagram length (the datagram length is authoritative; any disagreement is an error).
ParseResult parse_header(const uint8_t* data, size_t size, uint16_t& id, const uint8_t*& payload,
                         size_t& payload_size);

ParseResult parse_server_info(const uint8_t* payload, size_t size, ServerInfo& out);
ParseResult parse_model_definitions(const uint8_t* payload, size_t size, const Version& version,
                                    ModelDefinitions& out);
/// Reuses `out`'s vectors (cleared first): no allocation once they have grown to the scene.
ParseResult parse_frame(const uint8_t* payload, size_t size, const Version& version, Frame& out);
ParseResult parse_response(const uint8_t* payload, size_t size, Response& out);
ParseResult parse_echo_response(const uint8_t* payload, size_t size, EchoResponse& out);

/// Whole datagram: header + the payload parser for its id. `version` is the server's NatNet
/// version (needed for frames and descriptions only). Unknown ids are an error.
ParseResult parse_message(const uint8_t* data, size_t size, const Version& version, Message& out);

/// Human-readable message name ("NAT_FRAMEOFDATA"), "unknown" otherwise.
const char* message_name(uint16_t id);

}  // namespace steadyhand::natnet
