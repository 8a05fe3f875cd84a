// libserialport transport for real serial ports (USB CDC ttyACM, UARTs, Bluetooth SPP).
// Reads poll() the port's file descriptor ourselves: sp_wait and sp_blocking_read spin on a
// hung-up port (PLATFORM.md §2), poll() reports POLLHUP instead.
#include <poll.h>

#include <cerrno>
#include <cstring>

#include "drivers/yost/serialport_api.hpp"
#include "drivers/yost/transport.hpp"

namespace steadyhand::yost {
namespace {

std::string sp_message(const SerialPortApi& sp, const char* what, sp_return r) {
  std::string m = what;
  if (r == SP_ERR_FAIL) {
    char* msg = sp.last_error_message();
    m += ": ";
    m += msg ? msg : "failed";
    sp.free_error_message(msg);
  } else if (r == SP_ERR_ARG) {
    m += ": invalid argument / no such port";
  } else if (r == SP_ERR_MEM) {
    m += ": out of memory";
  } else if (r == SP_ERR_SUPP) {
    m += ": not supported";
  }
  return m;
}

class SerialPortTransport final : public Transport {
 public:
  explicit SerialPortTransport(const SerialPortApi& sp) : sp_(sp) {}
  ~SerialPortTransport() override { close(); }

  void open(const std::string& path, int baud) override {
    close();
    // Symlinked names (/dev/serial/by-id/...) must be resolved: libserialport looks the name
    // up under /sys/class/tty. If the resolved name is refused, try the name as given.
    std::string resolved = resolve_port_path(path);
    if (resolved.empty()) throw TransportError("no such port " + path, true);
    sp_port* port = nullptr;
    sp_return r = sp_.get_port_by_name(resolved.c_str(), &port);
    if (r != SP_OK && resolved != path) r = sp_.get_port_by_name(path.c_str(), &port);
    if (r != SP_OK)
      throw TransportError(sp_message(sp_, ("cannot find port " + path).c_str(), r), false);
    r = sp_.open(port, SP_MODE_READ_WRITE);
    if (r != SP_OK) {
      std::string m = sp_message(sp_, ("cannot open " + path).c_str(), r);
      sp_.free_port(port);
      throw TransportError(m, false);
    }
    port_ = port;
    auto check = [&](sp_return rr, const char* what) {
      if (rr != SP_OK) {
        std::string m = sp_message(sp_, what, rr);
        close();
        throw TransportError(m, false);
      }
    };
    check(sp_.set_baudrate(port_, baud), "set baud rate");
    check(sp_.set_bits(port_, 8), "set data bits");
    check(sp_.set_parity(port_, SP_PARITY_NONE), "set parity");
    check(sp_.set_stopbits(port_, 1), "set stop bits");
    check(sp_.set_flowcontrol(port_, SP_FLOWCONTROL_NONE), "set flow control");
    // DTR on, as the vendor's Python API (pyserial) does; not fatal where unsupported.
    (void)sp_.set_dtr(port_, SP_DTR_ON);
    int fd = -1;
    check(sp_.get_port_handle(port_, &fd), "get port handle");
    fd_ = fd;
    int vid = 0, pid = 0;
    if (sp_.get_port_transport(port_) == SP_TRANSPORT_USB &&
        sp_.get_port_usb_vid_pid(port_, &vid, &pid) == SP_OK) {
      has_usb_ = true;
      vid_ = vid;
      pid_ = pid;
    }
  }

  void close() noexcept override {
    if (port_) {
      sp_.close(port_);
      sp_.free_port(port_);
    }
    port_ = nullptr;
    fd_ = -1;
    has_usb_ = false;
  }

  bool is_open() const noexcept override { return port_ != nullptr; }

  ReadResult read(uint8_t* buf, size_t cap, int timeout_ms) override {
    ReadResult r;
    if (!port_) {
      r.status = ReadStatus::HangUp;
      return r;
    }
    pollfd p{fd_, POLLIN, 0};
    int n = ::poll(&p, 1, timeout_ms);
    if (n < 0) {
      if (errno != EINTR) r.status = ReadStatus::HangUp;
      return r;
    }
    if (n == 0) return r;
    int got = sp_.nonblocking_read(port_, buf, cap);
    if (got > 0) {
      r.status = ReadStatus::Data;
      r.bytes = static_cast<size_t>(got);
      return r;
    }
    // "readable but nothing to read": check whether the port is still there.
    if (got < 0 || (p.revents & (POLLHUP | POLLERR)) || sp_.input_waiting(port_) < 0) {
      r.status = ReadStatus::HangUp;
    }
    return r;
  }

  void write_all(const uint8_t* data, size_t n, int timeout_ms) override {
    if (!port_) throw TransportError("port closed", false);
    int w =
        sp_.blocking_write(port_, data, n, static_cast<unsigned>(timeout_ms > 0 ? timeout_ms : 1));
    if (w < 0)
      throw TransportError(sp_message(sp_, "write failed", static_cast<sp_return>(w)), true);
    if (static_cast<size_t>(w) != n) throw TransportError("write timed out", false);
  }

  void flush() noexcept override {
    if (port_) sp_.flush(port_, SP_BUF_BOTH);
  }

  bool usb_ids(int& vid, int& pid) const noexcept override {
    if (!has_usb_) return false;
    vid = vid_;
    pid = pid_;
    return true;
  }

  const char* name() const noexcept override { return "serialport"; }

 private:
  const SerialPortApi& sp_;
  sp_port* port_ = nullptr;
  int fd_ = -1;
  bool has_usb_ = false;
  int vid_ = 0, pid_ = 0;
};

}  // namespace

bool serialport_available() noexcept { return serialport_api() != nullptr; }

std::unique_ptr<Transport> make_serialport_transport() {
  const SerialPortApi* sp = serialport_api();
  if (sp == nullptr) throw TransportError(serialport_load_error(), false);
  return std::make_unique<SerialPortTransport>(*sp);
}

}  // namespace steadyhand::yost
