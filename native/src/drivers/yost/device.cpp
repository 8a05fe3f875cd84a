#include "drivers/yost/device.hpp"

#include <chrono>
#include <cstdio>
#include <thread>

namespace steadyhand::yost {
namespace {

using Clock = std::chrono::steady_clock;

int remaining_ms(Clock::time_point deadline) {
  auto d = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
  if (d < 0) return 0;
  return d > 50 ? 50 : static_cast<int>(d);
}

}  // namespace

bool is_v3_usb_product(int pid) noexcept { return (pid & 0x3000) == 0x3000; }

std::string hex32(uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "%08X", v);
  return b;
}

std::unique_ptr<Transport> open_transport(const std::string& port, TransportKind kind, int baud,
                                          std::string* resolved_out) {
  std::string resolved = resolve_port_path(port);
  if (resolved_out) *resolved_out = resolved;
  if (resolved.empty()) throw TransportError("no such port " + port, true);
#ifdef _WIN32
  (void)kind;  // parse_yost_uri allows only transport=auto on Windows
  std::unique_ptr<Transport> t = make_win32_transport();
  t->open(resolved, baud);
  return t;
#else
  if (kind == TransportKind::Auto) {
    // Without libserialport a real port still opens through termios (no USB ids then).
    kind = is_pty_path(resolved) || !serialport_available() ? TransportKind::Pty
                                                            : TransportKind::SerialPort;
  }
  std::unique_ptr<Transport> t =
      kind == TransportKind::Pty ? make_termios_transport() : make_serialport_transport();
  t->open(kind == TransportKind::Pty ? resolved : port, baud);
  return t;
#endif
}

Device::Device(Transport& transport, FrameDecoder& decoder, int reply_timeout_ms,
               std::function<bool()> should_stop)
    : t_(transport),
      dec_(decoder),
      timeout_ms_(reply_timeout_ms),
      should_stop_(std::move(should_stop)) {}

void Device::check_stop() {
  if (should_stop_ && should_stop_()) throw ProtocolError(ProtocolError::Kind::Stopped, "stopped");
}

void Device::write(const std::vector<uint8_t>& bytes) {
  try {
    t_.write_all(bytes.data(), bytes.size(), timeout_ms_);
  } catch (const TransportError& e) {
    throw ProtocolError(e.gone() ? ProtocolError::Kind::HangUp : ProtocolError::Kind::Timeout,
                        e.what());
  }
}

void Device::stop_and_flush() {
  const auto stop = encode_command(kStartPlain, cmd::kStopStreaming);
  write(stop);
  // Drain until the line has been quiet for 30 ms (a sensor stops at once; a stream that
  // keeps coming gets the stop again), at most 1.5 s.
  uint8_t buf[1024];
  const auto start = Clock::now();
  auto last_stop = start;
  auto last_byte = start;
  for (;;) {
    check_stop();
    ReadResult r = t_.read(buf, sizeof buf, 10);
    auto now = Clock::now();
    if (r.status == ReadStatus::HangUp) {
      throw ProtocolError(ProtocolError::Kind::HangUp, "port hung up during stop");
    }
    if (r.status == ReadStatus::Data) {
      drained_ += r.bytes;
      last_byte = now;
      if (now - last_stop > std::chrono::milliseconds(200)) {
        write(stop);
        last_stop = now;
      }
    } else if (now - last_byte >= std::chrono::milliseconds(30)) {
      break;
    }
    if (now - start > std::chrono::milliseconds(1500)) {
      throw ProtocolError(
          ProtocolError::Kind::Timeout,
          "the device keeps sending after stop-streaming (is it a 3-Space sensor?)");
    }
  }
  t_.flush();
  dec_.reset();
}

std::vector<uint8_t> Device::query_plain(uint8_t command, size_t reply_len) {
  write(encode_command(kStartPlain, command));
  std::vector<uint8_t> out;
  out.reserve(reply_len);
  const auto deadline = Clock::now() + std::chrono::milliseconds(timeout_ms_);
  uint8_t buf[64];
  while (out.size() < reply_len) {
    check_stop();
    if (Clock::now() >= deadline) {
      char m[96];
      std::snprintf(m, sizeof m, "no reply to command 0x%02X (%zu of %zu bytes)", command,
                    out.size(), reply_len);
      throw ProtocolError(ProtocolError::Kind::Timeout, m);
    }
    size_t want = reply_len - out.size();
    ReadResult r = t_.read(buf, want < sizeof buf ? want : sizeof buf, remaining_ms(deadline));
    if (r.status == ReadStatus::HangUp) throw ProtocolError(ProtocolError::Kind::HangUp, "hang-up");
    received_ += r.bytes;
    out.insert(out.end(), buf, buf + r.bytes);
  }
  return out;
}

bool Device::answers_v3_text() {
  t_.flush();
  const char probe[] = "?valid_commands\n";
  write(std::vector<uint8_t>(probe, probe + sizeof probe - 1));
  std::string line;
  const auto deadline = Clock::now() + std::chrono::milliseconds(300);
  uint8_t buf[256];
  while (Clock::now() < deadline) {
    check_stop();
    ReadResult r = t_.read(buf, sizeof buf, remaining_ms(deadline));
    if (r.status == ReadStatus::HangUp) throw ProtocolError(ProtocolError::Kind::HangUp, "hang-up");
    received_ += r.bytes;
    for (size_t i = 0; i < r.bytes; ++i) line.push_back(static_cast<char>(buf[i]));
    if (line.find('\n') != std::string::npos) break;
  }
  t_.flush();
  size_t nl = line.find('\n');
  if (nl == std::string::npos || nl == 0) return false;
  for (size_t i = 0; i < nl; ++i) {
    unsigned char c = static_cast<unsigned char>(line[i]);
    if (c != '\r' && (c < 0x20 || c > 0x7E)) return false;
  }
  return true;
}

Identity Device::identify() {
  int vid = 0, pid = 0;
  if (t_.usb_ids(vid, pid) && vid == kYostUsbVendorId && is_v3_usb_product(pid)) {
    char m[160];
    std::snprintf(m, sizeof m,
                  "Yost 3-Space 3.0 device (USB product id 0x%04X): only 2.x firmware is "
                  "supported",
                  pid);
    throw ProtocolError(ProtocolError::Kind::Unsupported, m);
  }
  std::string problem;
  const uint64_t heard_before = received_ + drained_;
  for (int attempt = 0; attempt < 2; ++attempt) {
    try {
      Identity id;
      auto s = query_plain(cmd::kSerialNumber, 4);
      auto fw = query_plain(cmd::kFirmwareVersion, 12);
      auto hw = query_plain(cmd::kHardwareVersion, 32);
      id.serial = read_u32_be(s.data());
      id.serial_hex = hex32(id.serial);
      id.firmware = printable(fw.data(), fw.size());
      id.hardware = printable(hw.data(), hw.size());
      auto v = parse_firmware_version(std::string(fw.begin(), fw.end()));
      auto fam = parse_hardware_family(std::string(hw.begin(), hw.end()));
      if (v && fam) {
        id.family = *fam;
        if (v->date_key() < kMinFirmwareDate) {
          throw ProtocolError(ProtocolError::Kind::Unsupported,
                              "firmware " + id.firmware +
                                  " is older than 25Apr2013 and has no response header; update "
                                  "the sensor's firmware");
        }
        return id;
      }
      problem =
          "unexpected identity (firmware '" + id.firmware + "', hardware '" + id.hardware + "')";
    } catch (const ProtocolError& e) {
      if (e.kind() != ProtocolError::Kind::Timeout) throw;
      problem = e.what();
    }
    // Not a 2.x answer: is it a 3.0 device (text settings protocol)?
    if (answers_v3_text()) {
      throw ProtocolError(ProtocolError::Kind::Unsupported,
                          "Yost 3-Space 3.0 protocol device detected (it answers text settings "
                          "queries): only 2.x firmware is supported");
    }
    stop_and_flush();
  }
  if (received_ + drained_ == heard_before) {
    // Not one byte in either attempt: a sensor that is still booting, resetting, hung or
    // unpowered behind its USB-serial chip says nothing at all. That is no proof that it is
    // not a 3-Space sensor, so the caller retries rather than giving up.
    char m[160];
    std::snprintf(m, sizeof m,
                  "no reply from the sensor (not one byte to command 0x%02X within %d ms, twice, "
                  "nor to the 3.0 text query)",
                  cmd::kSerialNumber, timeout_ms_);
    throw ProtocolError(ProtocolError::Kind::Timeout, m);
  }
  throw ProtocolError(ProtocolError::Kind::Unsupported, "not a 3-Space 2.x sensor: " + problem);
}

std::vector<uint8_t> Device::command(uint8_t command, const std::vector<uint8_t>& args,
                                     size_t reply_len) {
  dec_.expect_reply(command, reply_len);
  write(encode_command(kStartHeader, command, args));
  const auto deadline = Clock::now() + std::chrono::milliseconds(timeout_ms_);
  uint8_t buf[512];
  for (;;) {
    while (const Frame* f = dec_.next()) {
      if (f->streamed()) continue;
      if (f->header.echo != command) continue;
      if (f->header.status != 0) {
        char m[80];
        std::snprintf(m, sizeof m, "the sensor refused command 0x%02X", command);
        throw ProtocolError(ProtocolError::Kind::Refused, m);
      }
      return std::vector<uint8_t>(f->data.begin(),
                                  f->data.begin() + static_cast<std::ptrdiff_t>(f->size));
    }
    check_stop();
    if (Clock::now() >= deadline) {
      dec_.clear_expected();
      char m[80];
      std::snprintf(m, sizeof m, "no reply to command 0x%02X within %d ms", command, timeout_ms_);
      throw ProtocolError(ProtocolError::Kind::Timeout, m);
    }
    ReadResult r = t_.read(buf, sizeof buf, remaining_ms(deadline));
    if (r.status == ReadStatus::HangUp) throw ProtocolError(ProtocolError::Kind::HangUp, "hang-up");
    if (r.bytes) dec_.push(buf, r.bytes);
  }
}

void Device::configure_and_start(const StreamSetup& setup) {
  // The header goes out plain (whatever header state the sensor is in) and is read back
  // with F9, which proves it is in effect.
  write(encode_set_header(kStartPlain, hdr::kDriverBits));
  auto bits = command(cmd::kGetHeader, {}, 4);
  if (read_u32_be(bits.data()) != hdr::kDriverBits) {
    throw ProtocolError(ProtocolError::Kind::Refused, "the sensor did not accept header bits 0x4F");
  }
  command(cmd::kSetFilterMode, {setup.filter_mode}, 0);
  auto mode = command(cmd::kGetFilterMode, {}, 1);
  if (mode[0] != setup.filter_mode) {
    throw ProtocolError(ProtocolError::Kind::Refused, "the sensor did not accept the filter mode");
  }
  size_t stream_len = 0;
  for (uint8_t s : setup.slots) {
    if (s == kEmptySlot) continue;
    auto n = slot_length(s);
    if (!n) throw ProtocolError(ProtocolError::Kind::Refused, "not a streamable slot command");
    stream_len += *n;
  }
  command(cmd::kSetSlots, std::vector<uint8_t>(setup.slots.begin(), setup.slots.end()), 0);
  auto slots = command(cmd::kGetSlots, {}, 8);
  if (!std::equal(slots.begin(), slots.end(), setup.slots.begin())) {
    throw ProtocolError(ProtocolError::Kind::Refused,
                        "the sensor did not keep the streaming slots");
  }
  std::vector<uint8_t> timing;
  append_u32_be(timing, setup.interval_us);
  append_u32_be(timing, 0xFFFFFFFFu);
  append_u32_be(timing, 0);
  command(cmd::kSetTiming, timing, 0);
  auto back = command(cmd::kGetTiming, {}, 12);
  if (back != timing) {
    throw ProtocolError(ProtocolError::Kind::Refused,
                        "the sensor did not keep the streaming timing");
  }
  dec_.set_stream_length(stream_len);
  command(cmd::kStartStreaming, {}, 0);
}

}  // namespace steadyhand::yost
