// The IPv4 UDP socket on Winsock 2 (udp_socket.cpp is the POSIX one). Differences handled here:
// WSAStartup once per process, closesocket, ioctlsocket(FIONBIO) for non-blocking reads,
// WSAEMSGSIZE instead of MSG_TRUNC, select() instead of poll(), WSAGetLastError codes and
// FormatMessage texts, and SIO_UDP_CONNRESET off (an ICMP "port unreachable" would otherwise
// fail the next recvfrom with WSAECONNRESET).
#include <windows.h>
#include <winsock2.h>
#include <ws2tcpip.h>

#include <cstring>
#include <mutex>
#include <stdexcept>

#include "base/udp_socket.hpp"

namespace steadyhand::net {
namespace {

SOCKET sock(std::intptr_t fd) { return static_cast<SOCKET>(fd); }

/// Winsock 2.2, started once for the process and never cleaned up (the DLL may be unloaded
/// while an engine still uses Winsock; WSACleanup then would pull it from under the engine).
void ensure_winsock() {
  static std::once_flag once;
  static int rc = 0;
  std::call_once(once, [] {
    WSADATA d;
    rc = WSAStartup(MAKEWORD(2, 2), &d);
  });
  if (rc != 0) throw std::runtime_error("WSAStartup failed: " + error_text(rc));
}

[[noreturn]] void os_fail(const std::string& what) {
  throw std::runtime_error(what + ": " + error_text(WSAGetLastError()));
}

sockaddr_in to_sockaddr(uint32_t addr_be, uint16_t port) {
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_addr.s_addr = addr_be;
  sa.sin_port = htons(port);
  return sa;
}

}  // namespace

std::string error_text(int code) {
  char buf[256] = {0};
  DWORD n = FormatMessageA(FORMAT_MESSAGE_FROM_SYSTEM | FORMAT_MESSAGE_IGNORE_INSERTS, nullptr,
                           static_cast<DWORD>(code), 0, buf, sizeof buf, nullptr);
  while (n > 0 && (buf[n - 1] == '\r' || buf[n - 1] == '\n' || buf[n - 1] == ' ')) buf[--n] = 0;
  std::string text = n > 0 ? std::string(buf, n) : std::string("error");
  return text + " (" + std::to_string(code) + ")";
}

bool parse_ipv4(const std::string& text, uint32_t& addr_be) {
  in_addr a{};
  if (inet_pton(AF_INET, text.c_str(), &a) != 1) return false;
  addr_be = a.s_addr;
  return true;
}

uint32_t resolve_ipv4(const std::string& host) {
  uint32_t v = 0;
  if (parse_ipv4(host, v)) return v;
  ensure_winsock();
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* res = nullptr;
  int rc = getaddrinfo(host.c_str(), nullptr, &hints, &res);
  if (rc != 0 || !res) {
    throw std::runtime_error("cannot resolve host '" + host + "': " + error_text(rc));
  }
  v = reinterpret_cast<const sockaddr_in*>(res->ai_addr)->sin_addr.s_addr;
  freeaddrinfo(res);
  return v;
}

void UdpSocket::open() {
  close();
  ensure_winsock();
  // WSA_FLAG_NO_HANDLE_INHERIT: the CLOEXEC of Windows (7 SP1 and later).
  SOCKET s = WSASocketW(AF_INET, SOCK_DGRAM, IPPROTO_UDP, nullptr, 0,
                        WSA_FLAG_OVERLAPPED | WSA_FLAG_NO_HANDLE_INHERIT);
  if (s == INVALID_SOCKET) os_fail("socket");
  u_long on = 1;
  if (ioctlsocket(s, FIONBIO, &on) != 0) {
    int e = WSAGetLastError();
    closesocket(s);
    throw std::runtime_error("FIONBIO: " + error_text(e));
  }
  BOOL report = FALSE;
  DWORD got = 0;
  // Not every Winsock has it (Wine may not): best effort; receive() treats the error as "none".
  (void)WSAIoctl(s, _WSAIOW(IOC_VENDOR, 12) /* SIO_UDP_CONNRESET */, &report, sizeof report,
                 nullptr, 0, &got, nullptr, nullptr);
  fd_ = static_cast<std::intptr_t>(s);
}

void UdpSocket::close() noexcept {
  if (fd_ >= 0) {
    closesocket(sock(fd_));
    fd_ = -1;
  }
}

void UdpSocket::set_reuse_address(bool on) {
  BOOL v = on ? TRUE : FALSE;
  if (setsockopt(sock(fd_), SOL_SOCKET, SO_REUSEADDR, reinterpret_cast<const char*>(&v),
                 sizeof v) != 0)
    os_fail("SO_REUSEADDR");
}

int UdpSocket::set_receive_buffer(int bytes) {
  (void)setsockopt(sock(fd_), SOL_SOCKET, SO_RCVBUF, reinterpret_cast<const char*>(&bytes),
                   sizeof bytes);
  int got = 0;
  int len = sizeof got;
  if (getsockopt(sock(fd_), SOL_SOCKET, SO_RCVBUF, reinterpret_cast<char*>(&got), &len) != 0)
    os_fail("SO_RCVBUF");
  return got;
}

void UdpSocket::bind(uint32_t addr_be, uint16_t port) {
  sockaddr_in sa = to_sockaddr(addr_be, port);
  if (::bind(sock(fd_), reinterpret_cast<const sockaddr*>(&sa), sizeof sa) != 0) {
    os_fail("bind " + Endpoint{addr_be, port}.to_string());
  }
}

Endpoint UdpSocket::local_endpoint() const {
  sockaddr_in sa{};
  int len = sizeof sa;
  if (getsockname(sock(fd_), reinterpret_cast<sockaddr*>(&sa), &len) != 0) os_fail("getsockname");
  return Endpoint{sa.sin_addr.s_addr, ntohs(sa.sin_port)};
}

void UdpSocket::join_multicast(uint32_t group_be, uint32_t iface_be) {
  ip_mreq m{};
  m.imr_multiaddr.s_addr = group_be;
  m.imr_interface.s_addr = iface_be;
  if (setsockopt(sock(fd_), IPPROTO_IP, IP_ADD_MEMBERSHIP, reinterpret_cast<const char*>(&m),
                 sizeof m) != 0) {
    os_fail("join multicast group " + ipv4_to_string(group_be) + " on " + ipv4_to_string(iface_be));
  }
}

void UdpSocket::set_multicast_sender(uint32_t iface_be, int ttl, bool loop) {
  in_addr a{};
  a.s_addr = iface_be;
  if (setsockopt(sock(fd_), IPPROTO_IP, IP_MULTICAST_IF, reinterpret_cast<const char*>(&a),
                 sizeof a) != 0)
    os_fail("IP_MULTICAST_IF");
  // Winsock takes DWORDs for both (POSIX: unsigned char).
  DWORD t = static_cast<DWORD>(ttl);
  if (setsockopt(sock(fd_), IPPROTO_IP, IP_MULTICAST_TTL, reinterpret_cast<const char*>(&t),
                 sizeof t) != 0)
    os_fail("IP_MULTICAST_TTL");
  DWORD l = loop ? 1 : 0;
  if (setsockopt(sock(fd_), IPPROTO_IP, IP_MULTICAST_LOOP, reinterpret_cast<const char*>(&l),
                 sizeof l) != 0)
    os_fail("IP_MULTICAST_LOOP");
}

bool UdpSocket::send_to(const Endpoint& to, const uint8_t* data, size_t size, int* errno_out) {
  sockaddr_in sa = to_sockaddr(to.addr_be, to.port);
  int n = ::sendto(sock(fd_), reinterpret_cast<const char*>(data), static_cast<int>(size), 0,
                   reinterpret_cast<const sockaddr*>(&sa), sizeof sa);
  if (n == SOCKET_ERROR || static_cast<size_t>(n) != size) {
    if (errno_out) *errno_out = n == SOCKET_ERROR ? WSAGetLastError() : WSAEMSGSIZE;
    return false;
  }
  return true;
}

long UdpSocket::receive(uint8_t* buffer, size_t capacity, Endpoint* from, int* errno_out) {
  sockaddr_in sa{};
  int len = sizeof sa;
  int n = ::recvfrom(sock(fd_), reinterpret_cast<char*>(buffer), static_cast<int>(capacity), 0,
                     reinterpret_cast<sockaddr*>(&sa), &len);
  if (n == SOCKET_ERROR) {
    int e = WSAGetLastError();
    if (e == WSAEMSGSIZE) return -3;  // the datagram did not fit; Winsock discards the rest
    // WSAECONNRESET: an ICMP port-unreachable for an earlier send (where SIO_UDP_CONNRESET
    // could not be turned off): not a receive error.
    if (e == WSAEWOULDBLOCK || e == WSAEINTR || e == WSAECONNRESET) return -1;
    if (errno_out) *errno_out = e;
    return -2;
  }
  if (from) *from = Endpoint{sa.sin_addr.s_addr, ntohs(sa.sin_port)};
  return static_cast<long>(n);
}

int wait_readable(const UdpSocket* const* sockets, size_t count, int timeout_ms, bool* ready) {
  size_t n = count > 4 ? 4 : count;
  fd_set set;
  FD_ZERO(&set);
  bool any = false;
  for (size_t i = 0; i < n; ++i) {
    ready[i] = false;
    if (sockets[i] && sockets[i]->is_open()) {
      FD_SET(sock(sockets[i]->fd()), &set);
      any = true;
    }
  }
  if (!any) {  // select() with no socket fails at once: wait like poll() would
    Sleep(static_cast<DWORD>(timeout_ms < 0 ? 0 : timeout_ms));
    return 0;
  }
  timeval tv{};
  tv.tv_sec = timeout_ms / 1000;
  tv.tv_usec = (timeout_ms % 1000) * 1000;
  int rc = ::select(0, &set, nullptr, nullptr, timeout_ms < 0 ? nullptr : &tv);
  if (rc <= 0) return 0;
  int k = 0;
  for (size_t i = 0; i < n; ++i) {
    ready[i] = sockets[i] && sockets[i]->is_open() && FD_ISSET(sock(sockets[i]->fd()), &set);
    if (ready[i]) ++k;
  }
  return k;
}

}  // namespace steadyhand::net
