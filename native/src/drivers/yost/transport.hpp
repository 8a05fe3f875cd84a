// The byte transport under the Yost driver: libserialport for real ports, POSIX termios for
// pseudo-terminals (libserialport 0.1.1 refuses ptys), and on Windows the Win32 serial API
// (serial_win32.cpp). None ever busy-waits: reads block (poll(), or the Win32 read timeout)
// for at most the given timeout.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace steadyhand::yost {

enum class TransportKind { Auto = 0, SerialPort = 1, Pty = 2 };

/// Thrown by open() and write_all(); `gone` means the device node does not exist (unplugged).
class TransportError : public std::exception {
 public:
  TransportError(std::string message, bool gone) : message_(std::move(message)), gone_(gone) {}
  const char* what() const noexcept override { return message_.c_str(); }
  bool gone() const noexcept { return gone_; }

 private:
  std::string message_;
  bool gone_;
};

enum class ReadStatus { Data, Timeout, HangUp };

struct ReadResult {
  ReadStatus status = ReadStatus::Timeout;
  size_t bytes = 0;
};

class Transport {
 public:
  virtual ~Transport() = default;
  /// Opens `path` at 8N1, no flow control, `baud`. Throws TransportError.
  virtual void open(const std::string& path, int baud) = 0;
  virtual void close() noexcept = 0;
  virtual bool is_open() const noexcept = 0;
  /// Waits up to timeout_ms for input, then reads what is there (up to cap bytes).
  /// HangUp: the device went away (EOF / EIO / POLLHUP); the caller should close().
  virtual ReadResult read(uint8_t* buf, size_t cap, int timeout_ms) = 0;
  /// Writes all bytes within timeout_ms. Throws TransportError on failure or hang-up.
  virtual void write_all(const uint8_t* data, size_t n, int timeout_ms) = 0;
  /// Discards pending input (and output).
  virtual void flush() noexcept = 0;
  /// USB vendor / product id if the port has them (real USB ports), else false.
  virtual bool usb_ids(int& vid, int& pid) const noexcept {
    (void)vid;
    (void)pid;
    return false;
  }
  virtual const char* name() const noexcept = 0;
};

#ifdef _WIN32
/// Windows: the only transport (every TransportKind but Auto is refused by the URI parser).
std::unique_ptr<Transport> make_win32_transport();
/// The COM ports present ("COM3", ...): HKLM\HARDWARE\DEVICEMAP\SERIALCOMM and QueryDosDevice.
std::vector<std::string> list_serial_ports();
#else
/// Throws TransportError (not gone) if libserialport could not be loaded (serialport_api.hpp).
std::unique_ptr<Transport> make_serialport_transport();
/// True if libserialport was found (loads it on the first call).
bool serialport_available() noexcept;
std::unique_ptr<Transport> make_termios_transport();
#endif

/// realpath() of a user-given port name ("" if it does not exist). Windows: "COM5", "com5" and
/// "\\.\COM5" give "\\.\COM5"; other names are returned as given.
std::string resolve_port_path(const std::string& path);
/// True if a resolved path is a pseudo-terminal slave (/dev/pts/N).
bool is_pty_path(const std::string& resolved);

}  // namespace steadyhand::yost
