// POSIX termios transport, for pseudo-terminals (and any tty libserialport refuses).
#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>

#include "drivers/yost/transport.hpp"

namespace steadyhand::yost {

std::string resolve_port_path(const std::string& path) {
  char buf[PATH_MAX];
  if (::realpath(path.c_str(), buf) == nullptr) return {};
  return buf;
}

bool is_pty_path(const std::string& resolved) { return resolved.rfind("/dev/pts/", 0) == 0; }

namespace {

speed_t to_speed(int baud) {
  switch (baud) {
    case 1200: return B1200;
    case 2400: return B2400;
    case 4800: return B4800;
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 921600: return B921600;
    default: return B115200;
  }
}

class TermiosTransport final : public Transport {
 public:
  ~TermiosTransport() override { close(); }

  void open(const std::string& path, int baud) override {
    close();
    int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
      int e = errno;
      throw TransportError("cannot open " + path + ": " + std::strerror(e),
                           e == ENOENT || e == ENXIO || e == ENODEV);
    }
    termios t{};
    if (::tcgetattr(fd, &t) != 0) {
      int e = errno;
      ::close(fd);
      throw TransportError(path + " is not a terminal: " + std::strerror(e), false);
    }
    ::cfmakeraw(&t);
    t.c_cflag |= CLOCAL | CREAD;
    t.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS);
    t.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
    t.c_cc[VMIN] = 0;
    t.c_cc[VTIME] = 0;
    ::cfsetispeed(&t, to_speed(baud));
    ::cfsetospeed(&t, to_speed(baud));
    if (::tcsetattr(fd, TCSANOW, &t) != 0) {
      int e = errno;
      ::close(fd);
      throw TransportError("cannot configure " + path + ": " + std::strerror(e), false);
    }
    fd_ = fd;
  }

  void close() noexcept override {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

  bool is_open() const noexcept override { return fd_ >= 0; }

  ReadResult read(uint8_t* buf, size_t cap, int timeout_ms) override {
    ReadResult r;
    if (fd_ < 0) {
      r.status = ReadStatus::HangUp;
      return r;
    }
    pollfd p{fd_, POLLIN, 0};
    int n = ::poll(&p, 1, timeout_ms);
    if (n < 0) {
      if (errno == EINTR) return r;
      r.status = ReadStatus::HangUp;
      return r;
    }
    if (n == 0) return r;
    ssize_t got = ::read(fd_, buf, cap);
    if (got > 0) {
      r.status = ReadStatus::Data;
      r.bytes = static_cast<size_t>(got);
      return r;
    }
    if (got < 0 && (errno == EAGAIN || errno == EINTR)) {
      if (p.revents & (POLLHUP | POLLERR)) r.status = ReadStatus::HangUp;
      return r;
    }
    // EOF or EIO after a readable poll: the other side is gone (an unplugged USB device and a
    // closed pty master look the same). A 0 without POLLHUP/POLLERR is only a spurious wake.
    if (got == 0 && !(p.revents & (POLLHUP | POLLERR))) return r;
    r.status = ReadStatus::HangUp;
    return r;
  }

  void write_all(const uint8_t* data, size_t n, int timeout_ms) override {
    size_t done = 0;
    while (done < n) {
      if (fd_ < 0) throw TransportError("port closed", false);
      ssize_t w = ::write(fd_, data + done, n - done);
      if (w > 0) {
        done += static_cast<size_t>(w);
        continue;
      }
      if (w < 0 && (errno == EAGAIN || errno == EINTR)) {
        pollfd p{fd_, POLLOUT, 0};
        int pr = ::poll(&p, 1, timeout_ms);
        if (pr == 0) throw TransportError("write timed out", false);
        if (pr > 0 && (p.revents & (POLLHUP | POLLERR))) throw TransportError("hang-up", true);
        continue;
      }
      throw TransportError(std::string("write failed: ") + std::strerror(errno), errno == EIO);
    }
  }

  void flush() noexcept override {
    if (fd_ >= 0) ::tcflush(fd_, TCIOFLUSH);
  }

  const char* name() const noexcept override { return "pty"; }

 private:
  int fd_ = -1;
};

}  // namespace

std::unique_ptr<Transport> make_termios_transport() { return std::make_unique<TermiosTransport>(); }

}  // namespace steadyhand::yost
