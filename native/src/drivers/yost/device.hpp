// The 2.x command conversation with one sensor over a Transport: stop and flush, identity,
// header, filter mode, slots, timing, start. No SourceContext here, so `steadyhand probe`
// uses it too.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "drivers/yost/codec.hpp"
#include "drivers/yost/transport.hpp"

namespace steadyhand::yost {

/// Yost Labs' USB vendor id, and the 3.0 product-id rule ((pid & 0x3000) == 0x3000).
inline constexpr int kYostUsbVendorId = 0x2476;
bool is_v3_usb_product(int pid) noexcept;

class ProtocolError : public std::runtime_error {
 public:
  enum class Kind {
    Timeout,      ///< no (valid) reply in time
    Refused,      ///< the sensor answered with a failure status or a different value
    Unsupported,  ///< a 3.0 device, too old firmware, not a 3-Space sensor: give up
    HangUp,       ///< the port went away
    Stopped,      ///< the caller asked to stop
  };
  ProtocolError(Kind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  Kind kind() const noexcept { return kind_; }

 private:
  Kind kind_;
};

struct Identity {
  uint32_t serial = 0;
  std::string serial_hex;  ///< 8 upper-case hex digits, the calibration key
  std::string firmware;    ///< e.g. "01Jan2016E00"
  std::string hardware;    ///< e.g. "TSS-USB"
  std::string family;      ///< e.g. "USB"
};

struct StreamSetup {
  std::array<uint8_t, 8> slots{{cmd::kAllCorrected, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}};
  uint32_t interval_us = 5000;
  uint8_t filter_mode = 0;  ///< 0 = IMU mode: no on-board fusion, component data only
};

class Device {
 public:
  /// should_stop is polled at least every 50 ms while waiting.
  Device(Transport& transport, FrameDecoder& decoder, int reply_timeout_ms,
         std::function<bool()> should_stop);

  /// Stops any running stream (F7 56 56), waits until the line is quiet, flushes.
  void stop_and_flush();
  /// Reads serial, firmware and hardware version with plain commands and checks that this is
  /// a 2.x sensor (throws ProtocolError Unsupported for a 3.0 device, old firmware or a wrong
  /// answer; Timeout "no reply from the sensor ..." when not one byte came back: retry).
  Identity identify();
  /// Header 0x4F, filter mode, slots, timing, start (F9 55). Verifies each setting by
  /// reading it back. After it returns, stream packets follow.
  void configure_and_start(const StreamSetup& setup);

  /// Sends an F9 command and waits for its reply (status 0, expected length).
  std::vector<uint8_t> command(uint8_t command, const std::vector<uint8_t>& args, size_t reply_len);
  /// Sends a plain (F7) command and reads exactly reply_len bytes.
  std::vector<uint8_t> query_plain(uint8_t command, size_t reply_len);
  /// Sends the 3.0 text query "?valid_commands\n"; true if a text line comes back.
  bool answers_v3_text();

  /// Bytes read during the connect sequence and thrown away (stop/flush drain).
  uint64_t drained_bytes() const noexcept { return drained_; }

 private:
  void write(const std::vector<uint8_t>& bytes);
  void check_stop();
  Transport& t_;
  FrameDecoder& dec_;
  int timeout_ms_;
  std::function<bool()> should_stop_;
  uint64_t drained_ = 0;
  uint64_t received_ = 0;  ///< reply bytes read by query_plain and answers_v3_text
};

/// Opens a port the way the driver does (kind Auto: termios for /dev/pts, else libserialport,
/// or termios when libserialport is not there).
std::unique_ptr<Transport> open_transport(const std::string& port, TransportKind kind, int baud,
                                          std::string* resolved_out = nullptr);

std::string hex32(uint32_t v);

}  // namespace steadyhand::yost
