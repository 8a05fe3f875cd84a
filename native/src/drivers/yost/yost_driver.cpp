#include "drivers/yost/yost_driver.hpp"

#include <cmath>
#include <cstring>

#include "base/clock.hpp"
#include "base/error.hpp"
#include "base/names.hpp"
#include "drivers/yost/clock_mapper.hpp"
#include "drivers/yost/codec.hpp"
#include "drivers/yost/device.hpp"
#ifndef _WIN32
#  include "drivers/yost/serialport_api.hpp"
#endif

namespace steadyhand::yost {
namespace {

constexpr double kStandardGravity = 9.80665;  // m/s^2 per g
constexpr double kMicroteslaPerGauss = 100.0;

std::string base_name(const std::string& path) {
  size_t slash = path.find_last_of("/\\");  // "\\.\COM5" is named COM5
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

class YostDriver final : public Driver {
 public:
  explicit YostDriver(YostConfig cfg) : cfg_(std::move(cfg)) {
    setup_.slots = {{cfg_.data == DataKind::Raw ? cmd::kAllRaw : cmd::kAllCorrected, 0xFF, 0xFF,
                     0xFF, 0xFF, 0xFF, 0xFF, 0xFF}};
    setup_.interval_us = static_cast<uint32_t>(std::lround(1e6 / cfg_.rate_hz));
    setup_.filter_mode = 0;
    if (cfg_.data == DataKind::Raw) {
      for (int i = 0; i < 3; ++i)
        scale_[i] = static_cast<float>(cfg_.raw_scale[static_cast<size_t>(i)]);
    }
    // scale_[0]: the gyro is in rad/s already.
    scale_[1] *= static_cast<float>(kStandardGravity * cfg_.accel_sign);
    scale_[2] *= static_cast<float>(kMicroteslaPerGauss);
  }

  void declare(SourceContext& ctx) override {
    ChannelDesc d;
    d.kind = SH_CHANNEL_IMU;
    d.name = cfg_.name;
    d.hand = cfg_.segment == SH_SEGMENT_NONE ? SH_HAND_COUNT : cfg_.hand;
    d.segment = cfg_.segment;
    channel_ = ctx.add_channel(d);
  }

  void run(SourceContext& ctx) override {
    ctx.set_state(SH_SOURCE_CONNECTING);
    bool lost = false;        // a connection was lost: next success is a reconnect
    std::string last_reason;  // avoid repeating the same error while retrying
    ReconnectBackoff backoff(0.1, cfg_.reconnect_max_s);
    while (!ctx.stop_requested()) {
      std::unique_ptr<Transport> t;
      std::string outcome;
      try {
        std::string resolved;
        t = open_transport(cfg_.port, cfg_.transport, cfg_.baud, &resolved);
        Device dev(*t, decoder_, cfg_.reply_timeout_ms, [&ctx] { return ctx.stop_requested(); });
        connect(ctx, dev);
        if (lost) ctx.counters().reconnects.fetch_add(1, std::memory_order_relaxed);
        lost = false;
        ctx.set_state(SH_SOURCE_CONNECTED);
        ctx.log(SH_LOG_INFO, "yost: streaming from " + cfg_.port + " (" + resolved + ", " +
                                 t->name() + ") at " + std::to_string(cfg_.rate_hz) + " Hz");
        last_reason.clear();
        backoff.reset();
        outcome = stream(ctx, *t, dev);
        if (outcome.empty()) return;  // stop requested
        lost = true;
        ctx.set_state(SH_SOURCE_DISCONNECTED, "yost: " + outcome);  // logs it (once)
        last_reason = outcome;
      } catch (const ProtocolError& e) {
        if (e.kind() == ProtocolError::Kind::Stopped) return;
        if (e.kind() == ProtocolError::Kind::Unsupported) {
          // set_state records and logs the reason (once).
          ctx.set_state(SH_SOURCE_FAILED,
                        std::string("yost: ") + e.what() + " (" + cfg_.port + ")");
          return;
        }
        report(ctx, std::string("connect to ") + cfg_.port + " failed: " + e.what(), true,
               last_reason);
      } catch (const TransportError& e) {
        // Absent device: expected while unplugged; counted once, not on every retry.
        report(ctx, e.what(), !e.gone(), last_reason);
      }
      if (t) t->close();
      if (backoff.wait(ctx)) return;
    }
  }

 private:
  void report(SourceContext& ctx, const std::string& msg, bool count, std::string& last) {
    // Once per distinct reason: set_error records, counts and logs it (a retry that fails the
    // same way again is neither counted nor logged again).
    if (msg != last) ctx.set_error(msg, count);
    last = msg;
  }

  void connect(SourceContext& ctx, Device& dev) {
    dev.stop_and_flush();
    Identity id = dev.identify();
    ctx.set_identity("3-Space " + id.family + " " + id.serial_hex, id.firmware);
    ctx.set_channel_serial(channel_, id.serial_hex);
    dev.configure_and_start(setup_);
    clock_.reset();
    last_packet_ns_ = monotonic_ns();
    sync_counters(ctx);
  }

  /// Streams until stop (returns "") or loss of the device (returns the reason).
  std::string stream(SourceContext& ctx, Transport& t, Device& dev) {
    uint8_t buf[4096];
    const int64_t stall_ns = seconds_to_ns(std::max(cfg_.stall_timeout_s, 10.0 / cfg_.rate_hz));
    while (!ctx.stop_requested()) {
      ReadResult r = t.read(buf, sizeof buf, 50);
      const int64_t now = monotonic_ns();
      if (r.status == ReadStatus::HangUp) {
        sync_counters(ctx);
        return "device unplugged (hang-up on " + cfg_.port + "); reconnecting";
      }
      if (r.bytes) {
        decoder_.push(buf, r.bytes);
        while (const Frame* f = decoder_.next()) handle(ctx, *f, now);
        sync_counters(ctx);
      }
      if (now - last_packet_ns_ > stall_ns) {
        // The sensor stopped streaming (overflow rule, reset, firmware hiccup): re-arm it.
        ctx.set_error("no data from " + cfg_.port + " for " +
                          std::to_string(ns_to_seconds(now - last_packet_ns_)) +
                          " s; restarting the stream",
                      true);
        try {
          dev.stop_and_flush();
          dev.configure_and_start(setup_);
          clock_.reset();
          last_packet_ns_ = monotonic_ns();
        } catch (const ProtocolError& e) {
          if (e.kind() == ProtocolError::Kind::Stopped) return {};
          if (e.kind() == ProtocolError::Kind::HangUp) {
            return "device unplugged (hang-up on " + cfg_.port + "); reconnecting";
          }
          return std::string("stream lost and could not be restarted: ") + e.what();
        }
      }
    }
    return {};
  }

  void handle(SourceContext& ctx, const Frame& f, int64_t arrival_ns) {
    if (!f.streamed() || f.size != 36) return;
    Components c = parse_components(f.data.data());
    if (!c.gyro.allFinite() || !c.accel.allFinite() || !c.mag.allFinite()) {
      ++malformed_;
      return;
    }
    ImuSample s;
    s.time_ns = clock_.map(f.header.timestamp_us, arrival_ns);
    s.device_time_ns = clock_.unwrapped_us() * 1000;  // the sensor's µs clock, unwrapped
    s.arrival_ns = arrival_ns;
    // Yost axes (x right, y up, z forward) are left-handed: negate Z (DESIGN.md §4).
    const Eigen::Vector3f flip(1.0f, 1.0f, -1.0f);
    s.gyro_rad_s = c.gyro.cwiseProduct(flip) * scale_[0];
    s.accel_m_s2 = c.accel.cwiseProduct(flip) * scale_[1];
    s.mag_uT = c.mag.cwiseProduct(flip) * scale_[2];
    s.has_mag = true;
    last_packet_ns_ = arrival_ns;
    ctx.counters().packets.fetch_add(1, std::memory_order_relaxed);
    ctx.push_imu(channel_, s);
  }

  void sync_counters(SourceContext& ctx) {
    const DecoderStats& s = decoder_.stats();
    SourceCounters& c = ctx.counters();
    auto add = [](std::atomic<uint64_t>& a, uint64_t now, uint64_t& seen) {
      if (now > seen) a.fetch_add(now - seen, std::memory_order_relaxed);
      seen = now;
    };
    uint64_t err_now = s.checksum_errors + s.framing_errors + malformed_;
    add(c.checksum_errors, s.checksum_errors, seen_.checksum_errors);
    add(c.resyncs, s.resyncs, seen_.resyncs);
    add(c.dropped_bytes, s.dropped_bytes, seen_.dropped_bytes);
    add(c.malformed_packets, malformed_, seen_malformed_);
    add(c.errors, err_now, seen_errors_);
  }

  YostConfig cfg_;
  StreamSetup setup_;
  float scale_[3] = {1.0f, 1.0f, 1.0f};
  int channel_ = 0;
  FrameDecoder decoder_{hdr::kDriverBits};
  ClockMapper clock_;
  int64_t last_packet_ns_ = 0;
  uint64_t malformed_ = 0;
  DecoderStats seen_;
  uint64_t seen_malformed_ = 0;
  uint64_t seen_errors_ = 0;
};

}  // namespace

YostConfig parse_yost_uri(const Uri& uri) {
  YostConfig c;
  if (uri.has_authority) {
    throw_bad_uri(uri.text, "yost: takes a port path (yost:/dev/ttyACM0), not //host");
  }
  c.port = uri.path;
  if (c.port.empty()) {
    throw_bad_uri(uri.text, "missing port (e.g. yost:/dev/ttyACM0)");
  }
  UriOptions o(uri);
  c.hand = o.get_choice("hand", 1, {"left", "right"}) == 0 ? SH_HAND_LEFT : SH_HAND_RIGHT;
  std::string seg = o.get_string("segment", "");
  if (!seg.empty() && seg != "none") {
    int found = segment_from_name(seg.c_str());
    if (found < 0) {
      throw_bad_uri(uri.text, "key 'segment': unknown segment '" + seg +
                                  "' (expected an OpenXR joint name such as palm, "
                                  "index_proximal, index_intermediate)");
    }
    c.segment = static_cast<sh_segment>(found);
  }
  c.name = o.get_string("name", base_name(c.port));
  static const int kBauds[] = {1200,  2400,  4800,   9600,   19200,  28800,
                               38400, 57600, 115200, 230400, 460800, 921600};
  c.baud = static_cast<int>(o.get_int("baud", 115200, 1200, 921600));
  bool ok = false;
  for (int b : kBauds) ok = ok || b == c.baud;
  if (!ok) {
    throw_bad_uri(uri.text,
                  "key 'baud': " + std::to_string(c.baud) + " is not a 3-Space baud rate");
  }
  c.rate_hz = o.get_double("rate_hz", 200.0, 1.0, 1000.0);
  c.data = o.get_choice("data", 0, {"corrected", "raw"}) == 0 ? DataKind::Corrected : DataKind::Raw;
  if (c.data == DataKind::Raw) {
    if (!o.has("raw_scale")) {
      throw_bad_uri(uri.text,
                    "data=raw needs key 'raw_scale=GYRO,ACCEL,MAG' (rad/s, g "
                    "and gauss per count; they depend on the sensor's ranges)");
    }
    auto v = o.get_doubles("raw_scale", {}, 3);
    for (size_t i = 0; i < 3; ++i) {
      if (!(v[i] > 0) || !std::isfinite(v[i])) {
        throw_bad_uri(uri.text, "key 'raw_scale': values must be > 0");
      }
      c.raw_scale[i] = v[i];
    }
  } else if (o.has("raw_scale")) {
    (void)o.get_doubles("raw_scale", {1, 1, 1}, 3);
    throw_bad_uri(uri.text, "key 'raw_scale' needs data=raw");
  }
  c.transport =
      static_cast<TransportKind>(o.get_choice("transport", 0, {"auto", "serialport", "pty"}));
#ifdef _WIN32
  if (c.transport != TransportKind::Auto) {
    throw_bad_uri(uri.text,
                  "key 'transport': Windows has one serial transport (Win32); use auto or leave "
                  "the key out");
  }
#endif
  c.accel_sign = o.get_choice("accel_up", 0, {"positive", "negative"}) == 0 ? 1.0 : -1.0;
  c.reply_timeout_ms = static_cast<int>(o.get_int("timeout_ms", 1000, 50, 10000));
  c.stall_timeout_s = o.get_double("stall_s", 0.5, 0.05, 60.0);
  c.reconnect_max_s = o.get_double("reconnect_max_s", 1.0, 0.1, 60.0);
  o.finish();
  return c;
}

std::unique_ptr<Driver> make_yost_driver(const Uri& uri) {
  YostConfig c = parse_yost_uri(uri);
#ifndef _WIN32  // Windows refuses every transport but auto (the Win32 one) in the parser
  if (c.transport == TransportKind::SerialPort && !serialport_available()) {
    throw Error(SH_ERROR_UNSUPPORTED, "yost: transport=serialport: " + serialport_load_error());
  }
#endif
  return std::make_unique<YostDriver>(std::move(c));
}

}  // namespace steadyhand::yost
