// Minimal IPv4 UDP socket wrapper: the NatNet driver and emulator, the pose outputs. POSIX
// sockets in udp_socket.cpp, Winsock 2 in udp_socket_win32.cpp.
// Errors throw std::runtime_error with the OS message; receive never blocks (poll first).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace steadyhand::net {

/// The text of an error code an errno_out below returned (errno; a WSA code on Windows).
std::string error_text(int code);

/// An IPv4 endpoint; the address in network byte order.
struct Endpoint {
  uint32_t addr_be = 0;
  uint16_t port = 0;
  std::string to_string() const;
  friend bool operator==(const Endpoint& a, const Endpoint& b) {
    return a.addr_be == b.addr_be && a.port == b.port;
  }
  friend bool operator!=(const Endpoint& a, const Endpoint& b) { return !(a == b); }
};

/// Dotted quad only; false otherwise.
bool parse_ipv4(const std::string& text, uint32_t& addr_be);
/// Dotted quad or a host name (IPv4 lookup); throws std::runtime_error naming the host.
uint32_t resolve_ipv4(const std::string& host);
uint32_t ipv4_be(uint8_t a, uint8_t b, uint8_t c, uint8_t d);
std::string ipv4_to_string(uint32_t addr_be);
inline bool is_multicast(uint32_t addr_be) {
  const auto* b = reinterpret_cast<const uint8_t*>(&addr_be);
  return (b[0] & 0xF0) == 0xE0;
}

class UdpSocket {
 public:
  UdpSocket() = default;
  ~UdpSocket();
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;
  UdpSocket(UdpSocket&& other) noexcept;
  UdpSocket& operator=(UdpSocket&& other) noexcept;

  void open();
  void close() noexcept;
  bool is_open() const { return fd_ >= 0; }
  /// The descriptor (POSIX) or SOCKET (Windows), -1 when closed.
  std::intptr_t fd() const { return fd_; }

  void set_reuse_address(bool on);
  /// Requests `bytes` of receive buffer; returns what the kernel granted (it may cap it at
  /// net.core.rmem_max; Linux reports twice the usable size).
  int set_receive_buffer(int bytes);
  void bind(uint32_t addr_be, uint16_t port);
  Endpoint local_endpoint() const;
  /// IP_ADD_MEMBERSHIP on the interface with address iface_be (0 = kernel's choice).
  void join_multicast(uint32_t group_be, uint32_t iface_be);
  /// Sender side: IP_MULTICAST_IF, TTL and loopback.
  void set_multicast_sender(uint32_t iface_be, int ttl, bool loop);

  /// Sends one datagram; returns false (and errno_out) on failure instead of throwing:
  /// a peer going away is a normal event for both sides.
  bool send_to(const Endpoint& to, const uint8_t* data, size_t size, int* errno_out = nullptr);
  /// Non-blocking receive of one datagram: its size, or -1 if none is queued, or -2 on an
  /// error (errno_out set). Datagrams longer than `capacity` are reported as -3 (discarded).
  long receive(uint8_t* buffer, size_t capacity, Endpoint* from, int* errno_out = nullptr);

 private:
  std::intptr_t fd_ = -1;
};

/// poll() (Windows: select()) on up to 4 sockets; ready[i] tells which are readable. Returns the
/// number ready (0 on timeout). EINTR counts as a timeout.
int wait_readable(const UdpSocket* const* sockets, size_t count, int timeout_ms, bool* ready);

}  // namespace steadyhand::net
