#include "base/udp_socket.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace steadyhand::net {
namespace {

[[noreturn]] void os_fail(const std::string& what) {
  throw std::runtime_error(what + ": " + std::strerror(errno));
}

// The descriptor, kept as intptr_t in the header for Windows' SOCKET.
int sock(std::intptr_t fd) { return static_cast<int>(fd); }

sockaddr_in to_sockaddr(uint32_t addr_be, uint16_t port) {
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_addr.s_addr = addr_be;
  sa.sin_port = htons(port);
  return sa;
}

}  // namespace

std::string error_text(int code) { return std::strerror(code); }

bool parse_ipv4(const std::string& text, uint32_t& addr_be) {
  in_addr a{};
  if (inet_pton(AF_INET, text.c_str(), &a) != 1) return false;
  addr_be = a.s_addr;
  return true;
}

uint32_t resolve_ipv4(const std::string& host) {
  uint32_t v = 0;
  if (parse_ipv4(host, v)) return v;
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* res = nullptr;
  int rc = getaddrinfo(host.c_str(), nullptr, &hints, &res);
  if (rc != 0 || !res) {
    throw std::runtime_error("cannot resolve host '" + host + "': " + gai_strerror(rc));
  }
  v = reinterpret_cast<const sockaddr_in*>(res->ai_addr)->sin_addr.s_addr;
  freeaddrinfo(res);
  return v;
}

void UdpSocket::open() {
  close();
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd_ < 0) os_fail("socket");
}

void UdpSocket::close() noexcept {
  if (fd_ >= 0) {
    ::close(sock(fd_));
    fd_ = -1;
  }
}

void UdpSocket::set_reuse_address(bool on) {
  int v = on ? 1 : 0;
  if (setsockopt(sock(fd_), SOL_SOCKET, SO_REUSEADDR, &v, sizeof v) != 0) os_fail("SO_REUSEADDR");
#ifdef SO_REUSEPORT
  (void)setsockopt(sock(fd_), SOL_SOCKET, SO_REUSEPORT, &v, sizeof v);
#endif
}

int UdpSocket::set_receive_buffer(int bytes) {
  (void)setsockopt(sock(fd_), SOL_SOCKET, SO_RCVBUF, &bytes, sizeof bytes);
  int got = 0;
  socklen_t len = sizeof got;
  if (getsockopt(sock(fd_), SOL_SOCKET, SO_RCVBUF, &got, &len) != 0) os_fail("SO_RCVBUF");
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
  socklen_t len = sizeof sa;
  if (getsockname(sock(fd_), reinterpret_cast<sockaddr*>(&sa), &len) != 0) os_fail("getsockname");
  return Endpoint{sa.sin_addr.s_addr, ntohs(sa.sin_port)};
}

void UdpSocket::join_multicast(uint32_t group_be, uint32_t iface_be) {
  ip_mreq m{};
  m.imr_multiaddr.s_addr = group_be;
  m.imr_interface.s_addr = iface_be;
  if (setsockopt(sock(fd_), IPPROTO_IP, IP_ADD_MEMBERSHIP, &m, sizeof m) != 0) {
    os_fail("join multicast group " + ipv4_to_string(group_be) + " on " + ipv4_to_string(iface_be));
  }
}

void UdpSocket::set_multicast_sender(uint32_t iface_be, int ttl, bool loop) {
  in_addr a{};
  a.s_addr = iface_be;
  if (setsockopt(sock(fd_), IPPROTO_IP, IP_MULTICAST_IF, &a, sizeof a) != 0)
    os_fail("IP_MULTICAST_IF");
  unsigned char t = static_cast<unsigned char>(ttl);
  if (setsockopt(sock(fd_), IPPROTO_IP, IP_MULTICAST_TTL, &t, sizeof t) != 0)
    os_fail("IP_MULTICAST_TTL");
  unsigned char l = loop ? 1 : 0;
  if (setsockopt(sock(fd_), IPPROTO_IP, IP_MULTICAST_LOOP, &l, sizeof l) != 0)
    os_fail("IP_MULTICAST_LOOP");
}

bool UdpSocket::send_to(const Endpoint& to, const uint8_t* data, size_t size, int* errno_out) {
  sockaddr_in sa = to_sockaddr(to.addr_be, to.port);
  ssize_t n = ::sendto(sock(fd_), data, size, MSG_NOSIGNAL, reinterpret_cast<const sockaddr*>(&sa),
                       sizeof sa);
  if (n < 0 || static_cast<size_t>(n) != size) {
    if (errno_out) *errno_out = errno;
    return false;
  }
  return true;
}

long UdpSocket::receive(uint8_t* buffer, size_t capacity, Endpoint* from, int* errno_out) {
  sockaddr_in sa{};
  socklen_t len = sizeof sa;
  ssize_t n = ::recvfrom(sock(fd_), buffer, capacity, MSG_DONTWAIT | MSG_TRUNC,
                         reinterpret_cast<sockaddr*>(&sa), &len);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return -1;
    if (errno_out) *errno_out = errno;
    return -2;
  }
  if (from) *from = Endpoint{sa.sin_addr.s_addr, ntohs(sa.sin_port)};
  if (static_cast<size_t>(n) > capacity) return -3;
  return static_cast<long>(n);
}

int wait_readable(const UdpSocket* const* sockets, size_t count, int timeout_ms, bool* ready) {
  pollfd fds[4];
  size_t n = count > 4 ? 4 : count;
  for (size_t i = 0; i < n; ++i) {
    fds[i].fd = sockets[i] && sockets[i]->is_open() ? sock(sockets[i]->fd()) : -1;
    fds[i].events = POLLIN;
    fds[i].revents = 0;
    ready[i] = false;
  }
  int rc = ::poll(fds, static_cast<nfds_t>(n), timeout_ms);
  if (rc <= 0) return 0;
  int k = 0;
  for (size_t i = 0; i < n; ++i) {
    ready[i] = (fds[i].revents & (POLLIN | POLLERR)) != 0;
    if (ready[i]) ++k;
  }
  return k;
}

}  // namespace steadyhand::net
