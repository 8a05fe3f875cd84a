// The platform-independent part of the IPv4 UDP socket (udp_socket.cpp: POSIX,
// udp_socket_win32.cpp: Winsock): addresses as text and bytes, and the socket's ownership.
#include <cstring>
#include <string>

#include "base/udp_socket.hpp"

namespace steadyhand::net {

std::string ipv4_to_string(uint32_t addr_be) {
  const auto* b = reinterpret_cast<const uint8_t*>(&addr_be);  // network order: a.b.c.d
  return std::to_string(b[0]) + "." + std::to_string(b[1]) + "." + std::to_string(b[2]) + "." +
         std::to_string(b[3]);
}

std::string Endpoint::to_string() const {
  return ipv4_to_string(addr_be) + ":" + std::to_string(port);
}

uint32_t ipv4_be(uint8_t a, uint8_t b, uint8_t c, uint8_t d) {
  uint8_t bytes[4] = {a, b, c, d};
  uint32_t v;
  std::memcpy(&v, bytes, 4);
  return v;
}

UdpSocket::~UdpSocket() { close(); }

UdpSocket::UdpSocket(UdpSocket&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }

UdpSocket& UdpSocket::operator=(UdpSocket&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

}  // namespace steadyhand::net
