#include "drivers/natnet/natnet_client_encoder.hpp"

#include <cstring>
#include <stdexcept>

namespace steadyhand::natnet {
namespace {

std::vector<uint8_t> header_only(uint16_t id) {
  return {static_cast<uint8_t>(id & 0xff), static_cast<uint8_t>(id >> 8), 0, 0};
}

void put_u16(std::vector<uint8_t>& out, size_t at, uint16_t v) {
  out[at] = static_cast<uint8_t>(v & 0xff);
  out[at + 1] = static_cast<uint8_t>(v >> 8);
}

std::vector<uint8_t> with_payload(uint16_t id, const std::vector<uint8_t>& payload) {
  if (payload.size() > kMaxPayload) throw std::invalid_argument("NatNet payload too large");
  std::vector<uint8_t> out(kHeaderSize + payload.size());
  put_u16(out, 0, id);
  put_u16(out, 2, static_cast<uint16_t>(payload.size()));
  if (!payload.empty()) std::memcpy(out.data() + kHeaderSize, payload.data(), payload.size());
  return out;
}

void put_version(std::vector<uint8_t>& p, size_t at, const Version& v) {
  p[at] = v.major;
  p[at + 1] = v.minor;
  p[at + 2] = v.build;
  p[at + 3] = v.revision;
}

}  // namespace

std::vector<uint8_t> encode_connect(const ConnectRequest& request) {
  if (request.client_name.size() > 255) {
    throw std::invalid_argument("NatNet client name longer than 255 bytes");
  }
  std::vector<uint8_t> p(269 + request.trailing_zero_bytes, 0);
  std::memcpy(p.data(), request.client_name.data(), request.client_name.size());
  put_version(p, 256, request.client_app_version);
  put_version(p, 260, request.client_natnet_version);
  p[264] = request.subscribed_data_only ? 1 : 0;
  put_version(p, 265, request.requested_bitstream);
  return with_payload(kConnect, p);
}

ConnectRequest default_connect_request() {
  ConnectRequest c;
  c.client_name = "steadyhand";
#ifdef SH_NATNET_APP_VERSION_MAJOR
  c.client_app_version = Version(SH_NATNET_APP_VERSION_MAJOR, SH_NATNET_APP_VERSION_MINOR,
                                 SH_NATNET_APP_VERSION_PATCH, 0);
#endif
  c.client_natnet_version = Version(4, 1, 0, 0);
  c.subscribed_data_only = false;
  c.requested_bitstream = Version(0, 0, 0, 0);
  return c;
}

std::vector<uint8_t> encode_request_model_def() { return header_only(kRequestModelDef); }
std::vector<uint8_t> encode_keep_alive() { return header_only(kKeepAlive); }
std::vector<uint8_t> encode_disconnect() { return header_only(kDisconnect); }
std::vector<uint8_t> encode_request_frame() { return header_only(kRequestFrameOfData); }

std::vector<uint8_t> encode_request(const std::string& command) {
  std::vector<uint8_t> p(command.begin(), command.end());
  p.push_back(0);
  return with_payload(kRequest, p);
}

std::vector<uint8_t> encode_echo_request(uint64_t client_stamp) {
  std::vector<uint8_t> p(8);
  for (size_t i = 0; i < 8; ++i) p[i] = static_cast<uint8_t>(client_stamp >> (8 * i));
  return with_payload(kEchoRequest, p);
}

}  // namespace steadyhand::natnet
