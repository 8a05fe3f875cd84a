#include "drivers/natnet/natnet_driver.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "base/clock.hpp"
#include "base/error.hpp"
#include "base/udp_socket.hpp"
#include "drivers/natnet/natnet_client_encoder.hpp"
#include "drivers/natnet/natnet_clock.hpp"
#include "drivers/natnet/natnet_parser.hpp"

namespace steadyhand::natnet {

using net::Endpoint;
using net::ipv4_be;
using net::ipv4_to_string;
using net::is_multicast;
using net::parse_ipv4;
using net::resolve_ipv4;
using net::UdpSocket;
using net::wait_readable;

namespace {

[[noreturn]] void uri_fail(const Uri& uri, const std::string& what) {
  throw_bad_uri(uri.text, what);
}

bool all_digits(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

constexpr int64_t kMs = 1000000;
constexpr int kPollMs = 100;                 // never block longer (Driver::run contract)
constexpr int64_t kKeepAliveNs = 500 * kMs;  // unicast keep-alive period (<= 1 s)
constexpr int64_t kConnectRetryNs = 500 * kMs;
constexpr int64_t kModelRetryNs = 1000 * kMs;
constexpr int kReceiveBuffer = 4 << 20;

/// How a connection attempt or session ended (Connected: step 1 reached the server).
enum class Outcome { Connected, Stopped, Lost, NoServer };

class NatNetDriver final : public Driver {
 public:
  explicit NatNetDriver(NatNetOptions o) : opt_(std::move(o)) {}

  void declare(SourceContext& ctx) override {
    ChannelDesc d;
    switch (opt_.target) {
      case NatNetOptions::Target::Marker:
        d.kind = SH_CHANNEL_POSITION;
        d.name = "marker_" + std::to_string(opt_.target_id);
        break;
      case NatNetOptions::Target::RigidBodyId:
        d.kind = SH_CHANNEL_RIGID_BODY;
        d.name = "rigid_body_" + std::to_string(opt_.target_id);
        break;
      case NatNetOptions::Target::RigidBodyName:
        d.kind = SH_CHANNEL_RIGID_BODY;
        d.name = opt_.target_name;
        break;
      case NatNetOptions::Target::FirstRigidBody:
        d.kind = SH_CHANNEL_RIGID_BODY;
        d.name = "rigid_body";
        break;
    }
    d.hand = opt_.hand;
    d.segment = SH_SEGMENT_WRIST;
    d.marker_to_wrist_m = opt_.offset_m;
    channel_ = ctx.add_channel(d);
  }

  void run(SourceContext& ctx) override;

 private:
  /// One connection: the steps below in turn, until a stop, a timeout or a lost stream.
  Outcome session(SourceContext& ctx, uint32_t server_be);
  /// Step 1: connect requests until the server's info arrives (NoServer after timeout_s).
  Outcome await_server_info(SourceContext& ctx);
  /// Step 2: the data path (unicast on the command socket, or a multicast group joined on
  /// `iface`); returns how frames arrive, for the log.
  std::string open_data_path(uint32_t iface);
  /// Step 3: descriptions, then frames, keep-alives and description retries until a stop or
  /// no frame for timeout_s (Lost).
  Outcome receive_frames(SourceContext& ctx);
  void handle(SourceContext& ctx, const uint8_t* data, size_t size, int64_t now);
  void handle_frame(SourceContext& ctx, const Frame& f, int64_t now);
  void malformed(SourceContext& ctx, const std::string& what, int64_t now);
  void send(SourceContext& ctx, const std::vector<uint8_t>& b);
  void resolve_target(SourceContext& ctx);
  /// Throws Error(SH_ERROR_UNSUPPORTED) for a server older than NatNet 3.0.
  void require_supported_version() const;

  NatNetOptions opt_;
  int channel_ = 0;

  // Session state (driver thread only).
  UdpSocket cmd_, data_;
  Endpoint server_;
  bool have_info_ = false;
  ServerInfo info_;
  Version version_;
  bool multicast_ = false;
  bool have_defs_ = false;
  int64_t last_defs_request_ns_ = 0;
  bool target_resolved_ = false;
  int32_t resolved_id_ = 0;
  std::string warned_missing_;
  bool have_frame_number_ = false;
  int32_t last_frame_number_ = 0;
  int64_t last_frame_ns_ = 0;
  bool connected_ = false;
  bool ever_established_ = false;
  int64_t last_sample_ns_ = 0;
  Eigen::Vector3f last_position_ = Eigen::Vector3f::Zero();
  OpticalClock clock_;
  int64_t last_info_request_ns_ = 0;
  int64_t last_malformed_log_ns_ = 0;
  uint64_t malformed_since_log_ = 0;
  Message msg_;  // reused: no per-frame allocation once warmed up
  std::vector<uint8_t> buf_ = std::vector<uint8_t>(kMaxDatagram);
};

void NatNetDriver::require_supported_version() const {
  if (!version_supported(info_.natnet_version)) {
    throw Error(SH_ERROR_UNSUPPORTED, "natnet: server " + info_.app_name + " " +
                                          info_.app_version.to_string() + " speaks NatNet " +
                                          info_.natnet_version.to_string() +
                                          "; steadyhand needs NatNet 3.0 or newer (Motive 2.0+)");
  }
}

void NatNetDriver::send(SourceContext& ctx, const std::vector<uint8_t>& b) {
  int err = 0;
  if (!cmd_.send_to(server_, b.data(), b.size(), &err)) {
    ctx.log(SH_LOG_DEBUG, std::string("natnet: send failed: ") + net::error_text(err));
  }
}

void NatNetDriver::malformed(SourceContext& ctx, const std::string& what, int64_t now) {
  ctx.counters().malformed_packets.fetch_add(1, std::memory_order_relaxed);
  ctx.set_error("natnet: malformed packet: " + what, true);
  ++malformed_since_log_;
  if (now - last_malformed_log_ns_ >= 1000 * kMs) {
    ctx.log(SH_LOG_WARNING, "natnet: malformed packet (" + std::to_string(malformed_since_log_) +
                                " since last report): " + what);
    last_malformed_log_ns_ = now;
    malformed_since_log_ = 0;
  }
}

void NatNetDriver::resolve_target(SourceContext& ctx) {
  using T = NatNetOptions::Target;
  if (opt_.target == T::RigidBodyId || opt_.target == T::Marker) {
    target_resolved_ = true;
    resolved_id_ = opt_.target_id;
    return;
  }
  const auto& rbs = msg_.model_defs.rigid_bodies;
  if (opt_.target == T::FirstRigidBody) {
    if (!rbs.empty()) {
      target_resolved_ = true;
      resolved_id_ = rbs.front().id;
    }
    return;
  }
  for (const RigidBodyDesc& d : rbs) {
    if (d.name == opt_.target_name) {
      target_resolved_ = true;
      resolved_id_ = d.id;
      return;
    }
  }
  target_resolved_ = false;
  if (warned_missing_ != opt_.target_name) {
    std::string known;
    for (const RigidBodyDesc& d : rbs) known += (known.empty() ? "" : ", ") + d.name;
    ctx.set_error(
        "natnet: no rigid body named '" + opt_.target_name +
            "' in the server's model definitions (known: " + (known.empty() ? "none" : known) + ")",
        false);
    warned_missing_ = opt_.target_name;
  }
}

void NatNetDriver::handle_frame(SourceContext& ctx, const Frame& f, int64_t now) {
  last_frame_ns_ = now;
  if (have_frame_number_) {
    if (f.frame_number == last_frame_number_) return;  // duplicate datagram
    if (f.frame_number > last_frame_number_) {
      int64_t gap = int64_t{f.frame_number} - last_frame_number_ - 1;
      if (gap > 0 && gap < 1000000) {
        ctx.counters().dropped_frames.fetch_add(static_cast<uint64_t>(gap),
                                                std::memory_order_relaxed);
      }
    }
    // Backwards: server restart or playback loop; numbering starts over.
  }
  have_frame_number_ = true;
  last_frame_number_ = f.frame_number;

  if (f.models_changed() && now - last_defs_request_ns_ > 100 * kMs) {
    send(ctx, encode_request_model_def());
    last_defs_request_ns_ = now;
  }
  if (!connected_) {
    connected_ = true;
    ctx.set_state(SH_SOURCE_CONNECTED);
  }

  using T = NatNetOptions::Target;
  if (!target_resolved_ && opt_.target == T::FirstRigidBody && !f.rigid_bodies.empty() &&
      !have_defs_) {
    target_resolved_ = true;  // no descriptions (yet): take the frame's first rigid body
    resolved_id_ = f.rigid_bodies.front().id;
  }
  if (!target_resolved_) return;

  PositionSample s;
  s.time_ns = clock_.align(f.mid_exposure_ticks, f.transmit_ticks, info_.clock_hz, now);
  // The server's own time of the frame: mid-exposure ticks, or its frame time stamp.
  s.device_time_ns = info_.clock_hz > 0 && f.mid_exposure_ticks > 0
                         ? OpticalClock::ticks_to_ns(f.mid_exposure_ticks, info_.clock_hz)
                         : static_cast<int64_t>(f.timestamp_s * 1e9);
  if (s.time_ns < last_sample_ns_) s.time_ns = last_sample_ns_;
  last_sample_ns_ = s.time_ns;
  s.arrival_ns = now;
  s.device_sequence = static_cast<uint64_t>(static_cast<uint32_t>(f.frame_number)) + 1;
  s.tracked = false;
  s.position_m = last_position_;
  Eigen::Vector3f p = last_position_;
  bool found = false;
  if (opt_.target == T::Marker) {
    for (const LabeledMarker& m : f.labeled_markers) {
      if (m.id == resolved_id_) {
        found = true;
        s.tracked = !m.occluded();
        p = Eigen::Vector3f(m.position_m.x, m.position_m.y, m.position_m.z);
        break;
      }
    }
  } else {
    for (const RigidBody& b : f.rigid_bodies) {
      if (b.id == resolved_id_) {
        found = true;
        s.tracked = b.tracking_valid();
        p = Eigen::Vector3f(b.position_m.x, b.position_m.y, b.position_m.z);
        Eigen::Quaternionf q(b.orientation.w, b.orientation.x, b.orientation.y, b.orientation.z);
        if (opt_.z_up) q = Eigen::Quaternionf(q.w(), q.x(), q.z(), -q.y());
        if (s.tracked && q.norm() > 0.5f) {
          s.has_orientation = true;
          s.orientation = q.normalized();
        }
        break;
      }
    }
  }
  if (found && opt_.z_up) p = Eigen::Vector3f(p.x(), p.z(), -p.y());
  if (found && s.tracked && p.allFinite()) {
    s.position_m = p;
    last_position_ = p;
  } else {
    s.tracked = false;
    s.has_orientation = false;
  }
  ctx.push_position(channel_, s);
}

void NatNetDriver::handle(SourceContext& ctx, const uint8_t* data, size_t size, int64_t now) {
  ctx.counters().packets.fetch_add(1, std::memory_order_relaxed);
  ParseResult r = parse_message(data, size, version_, msg_);
  if (!r) {
    malformed(ctx, r.error, now);
    uint16_t id = 0xffff;
    if (size >= 2) std::memcpy(&id, data, 2);
    if (id == kFrameOfData && have_info_ && now - last_info_request_ns_ >= kConnectRetryNs) {
      // Frames are not self-describing: one that does not decode may mean the server now
      // speaks another NatNet version (restarted as another Motive, which a multicast client
      // does not notice when the restart is shorter than timeout_s). Ask for the server info
      // again (at most every 0.5 s); a new version there switches the parser.
      send(ctx, encode_connect(default_connect_request()));
      last_info_request_ns_ = now;
    }
    return;
  }
  switch (msg_.id) {
    case kServerInfo: {
      const ServerInfo& si = msg_.server_info;
      const bool changed = have_info_ && si.natnet_version != version_;
      info_ = si;
      have_info_ = true;
      version_ = si.natnet_version;
      if (changed) {
        require_supported_version();
        ctx.log(SH_LOG_WARNING,
                "natnet: server now speaks NatNet " + si.natnet_version.to_string() +
                    "; decoding its frames as such, model definitions requested again");
        ctx.set_identity(si.app_name + " " + si.app_version.to_string(),
                         "NatNet " + si.natnet_version.to_string());
        // Descriptions are encoded per version too; IDs may have changed with the server.
        have_defs_ = false;
        send(ctx, encode_request_model_def());
        last_defs_request_ns_ = now;
      }
      break;
    }
    case kModelDef:
      have_defs_ = true;
      resolve_target(ctx);
      break;
    case kFrameOfData:
      if (have_info_) handle_frame(ctx, msg_.frame, now);
      break;
    case kMessageString: ctx.log(SH_LOG_INFO, "natnet: server says: " + msg_.text); break;
    default: break;  // responses, echo, unrecognized: nothing to do
  }
}

Outcome NatNetDriver::session(SourceContext& ctx, uint32_t server_be) {
  const bool loopback_server = (reinterpret_cast<const uint8_t*>(&server_be))[0] == 127;
  const uint32_t iface =
      opt_.interface_be ? *opt_.interface_be : (loopback_server ? ipv4_be(127, 0, 0, 1) : 0);
  server_ = Endpoint{server_be, opt_.command_port};
  have_info_ = false;
  have_defs_ = false;
  target_resolved_ = false;
  warned_missing_.clear();
  have_frame_number_ = false;
  connected_ = false;
  clock_.reset();
  data_.close();
  cmd_.open();
  cmd_.set_receive_buffer(kReceiveBuffer);
  cmd_.bind(iface, 0);

  Outcome o = await_server_info(ctx);
  if (o != Outcome::Connected) return o;
  require_supported_version();
  ctx.set_identity(info_.app_name + " " + info_.app_version.to_string(),
                   "NatNet " + info_.natnet_version.to_string());
  if (ever_established_) ctx.counters().reconnects.fetch_add(1, std::memory_order_relaxed);
  ever_established_ = true;

  std::string route = open_data_path(iface);
  ctx.log(SH_LOG_INFO, "natnet: " + info_.app_name + " " + info_.app_version.to_string() +
                           " (NatNet " + info_.natnet_version.to_string() + ") at " +
                           server_.to_string() + ", " + route);
  return receive_frames(ctx);
}

Outcome NatNetDriver::await_server_info(SourceContext& ctx) {
  const int64_t t0 = monotonic_ns();
  int64_t last_connect = 0;
  const std::vector<uint8_t> connect = encode_connect(default_connect_request());
  while (!have_info_) {
    if (ctx.stop_requested()) return Outcome::Stopped;
    int64_t now = monotonic_ns();
    if (now - t0 > static_cast<int64_t>(opt_.timeout_s * 1e9)) return Outcome::NoServer;
    if (now - last_connect >= kConnectRetryNs) {
      send(ctx, connect);
      last_connect = now;
    }
    bool ready[1];
    const UdpSocket* socks[1] = {&cmd_};
    if (wait_readable(socks, 1, kPollMs, ready) == 0) continue;
    for (int i = 0; i < 64; ++i) {
      Endpoint from;
      long n = cmd_.receive(buf_.data(), buf_.size(), &from);
      if (n == -1) break;
      if (n < 0) continue;  // ICMP errors (server port closed) and oversize: keep waiting
      uint16_t id = 0xffff;
      if (n >= 2) std::memcpy(&id, buf_.data(), 2);
      if (id != kServerInfo) continue;  // stray frames of an earlier session
      handle(ctx, buf_.data(), static_cast<size_t>(n), monotonic_ns());
      if (have_info_) break;
    }
  }
  return Outcome::Connected;
}

std::string NatNetDriver::open_data_path(uint32_t iface) {
  using M = NatNetOptions::Mode;
  multicast_ = opt_.mode == M::Multicast || (opt_.mode == M::Auto && info_.multicast);
  std::string route = "unicast";
  if (multicast_) {
    uint16_t port =
        opt_.data_port ? *opt_.data_port : (info_.data_port ? info_.data_port : kDefaultDataPort);
    uint32_t group = 0;
    if (opt_.group_be) {
      group = *opt_.group_be;
    } else if (info_.has_connection_info &&
               is_multicast(ipv4_be(info_.multicast_group[0], info_.multicast_group[1],
                                    info_.multicast_group[2], info_.multicast_group[3]))) {
      group = ipv4_be(info_.multicast_group[0], info_.multicast_group[1], info_.multicast_group[2],
                      info_.multicast_group[3]);
    } else {
      group = ipv4_be(kDefaultGroup[0], kDefaultGroup[1], kDefaultGroup[2], kDefaultGroup[3]);
    }
    data_.open();
    data_.set_reuse_address(true);
    data_.set_receive_buffer(kReceiveBuffer);
    data_.bind(0, port);  // INADDR_ANY: binding the NIC address receives nothing on Linux
    data_.join_multicast(group, iface);
    route = "multicast " + ipv4_to_string(group) + ":" + std::to_string(port) + " on " +
            (iface ? ipv4_to_string(iface) : std::string("the default interface"));
  }
  return route;
}

Outcome NatNetDriver::receive_frames(SourceContext& ctx) {
  send(ctx, encode_request_model_def());
  int64_t now = monotonic_ns();
  last_defs_request_ns_ = now;
  last_frame_ns_ = now;
  int64_t last_keep_alive = now;
  const int64_t timeout_ns = static_cast<int64_t>(opt_.timeout_s * 1e9);
  while (!ctx.stop_requested()) {
    bool ready[2] = {false, false};
    const UdpSocket* socks[2] = {&cmd_, &data_};
    wait_readable(socks, data_.is_open() ? 2 : 1, kPollMs, ready);
    for (int s = 0; s < 2; ++s) {
      if (!ready[s]) continue;
      UdpSocket& sock = s == 0 ? cmd_ : data_;
      for (int i = 0; i < 256; ++i) {
        Endpoint from;
        int err = 0;
        long n = sock.receive(buf_.data(), buf_.size(), &from, &err);
        if (n == -1) break;
        now = monotonic_ns();
        if (n == -3) {
          malformed(ctx, "datagram larger than 64 KiB", now);
          continue;
        }
        if (n == -2) {
          if (err == ECONNREFUSED) continue;  // ICMP port unreachable: server may be gone
          ctx.set_error(std::string("natnet: receive failed: ") + net::error_text(err), true);
          break;
        }
        handle(ctx, buf_.data(), static_cast<size_t>(n), now);
      }
    }
    now = monotonic_ns();
    if (!multicast_ && now - last_keep_alive >= kKeepAliveNs) {
      send(ctx, encode_keep_alive());
      last_keep_alive = now;
    }
    if ((!have_defs_ || !target_resolved_) && now - last_defs_request_ns_ >= kModelRetryNs &&
        opt_.target != NatNetOptions::Target::RigidBodyId &&
        opt_.target != NatNetOptions::Target::Marker) {
      send(ctx, encode_request_model_def());
      last_defs_request_ns_ = now;
    }
    if (now - last_frame_ns_ > timeout_ns) return Outcome::Lost;
  }
  if (!multicast_) send(ctx, encode_disconnect());
  return Outcome::Stopped;
}

void NatNetDriver::run(SourceContext& ctx) {
  ReconnectBackoff backoff(0.25, 2.0);
  while (!ctx.stop_requested()) {
    ctx.set_state(SH_SOURCE_CONNECTING);
    Outcome o;
    std::string reason;
    try {
      uint32_t server_be = resolve_ipv4(opt_.host);
      o = session(ctx, server_be);
      if (o == Outcome::NoServer) {
        reason = "natnet: no reply from " + server_.to_string() + " within " +
                 std::to_string(opt_.timeout_s).substr(0, 4) + " s";
      } else if (o == Outcome::Lost) {
        reason = "natnet: no frames from " + server_.to_string() + " for " +
                 std::to_string(opt_.timeout_s).substr(0, 4) + " s";
        backoff.reset();  // it was working: retry promptly
      }
    } catch (const Error&) {
      cmd_.close();
      data_.close();
      throw;
    } catch (const std::exception& e) {
      o = Outcome::NoServer;
      reason = std::string("natnet: ") + e.what();
    }
    cmd_.close();
    data_.close();
    if (o == Outcome::Stopped) break;
    connected_ = false;
    // Counted as an error; set_state records it as last_error and logs it, once.
    ctx.counters().errors.fetch_add(1, std::memory_order_relaxed);
    ctx.set_state(SH_SOURCE_DISCONNECTED, reason);
    ctx.log(SH_LOG_INFO,
            "natnet: retrying in " + std::to_string(backoff.delay_s()).substr(0, 4) + " s");
    if (backoff.wait(ctx)) break;
  }
}

}  // namespace

NatNetOptions parse_natnet_options(const Uri& uri) {
  NatNetOptions o;
  if (!uri.has_authority || uri.host.empty()) {
    uri_fail(uri, "expected natnet://SERVER[:PORT] (the Motive host, e.g. natnet://127.0.0.1)");
  }
  if (!uri.path.empty() && uri.path != "/") uri_fail(uri, "unexpected path '" + uri.path + "'");
  o.host = uri.host;
  if (uri.port) o.command_port = *uri.port;
  UriOptions q(uri);
  o.mode =
      static_cast<NatNetOptions::Mode>(q.get_choice("mode", 0, {"auto", "unicast", "multicast"}));
  if (q.has("group")) {
    std::string g = q.get_string("group", "");
    uint32_t be = 0;
    if (!parse_ipv4(g, be) || !is_multicast(be)) {
      uri_fail(uri, "key 'group': '" + g + "' is not an IPv4 multicast address (224.0.0.0/4)");
    }
    o.group_be = be;
  }
  if (q.has("data_port"))
    o.data_port = static_cast<uint16_t>(q.get_int("data_port", 1511, 1, 65535));
  if (q.has("interface")) {
    std::string i = q.get_string("interface", "");
    uint32_t be = 0;
    if (!parse_ipv4(i, be)) {
      uri_fail(uri,
               "key 'interface': '" + i + "' is not an IPv4 address (the local NIC facing Motive)");
    }
    o.interface_be = be;
  }
  const bool has_rb = q.has("rigid_body");
  const bool has_marker = q.has("marker");
  if (has_rb && has_marker) uri_fail(uri, "keys 'rigid_body' and 'marker' exclude each other");
  if (has_rb) {
    std::string v = q.get_string("rigid_body", "");
    if (v.empty()) uri_fail(uri, "key 'rigid_body': empty (give a name or a streaming id)");
    if (all_digits(v)) {
      long long id = std::strtoll(v.c_str(), nullptr, 10);
      if (v.size() > 10 || id > 0x7fffffffLL)
        uri_fail(uri, "key 'rigid_body': id " + v + " out of range");
      o.target = NatNetOptions::Target::RigidBodyId;
      o.target_id = static_cast<int32_t>(id);
    } else {
      o.target = NatNetOptions::Target::RigidBodyName;
      o.target_name = v;
    }
  }
  if (has_marker) {
    std::string v = q.get_string("marker", "");
    errno = 0;
    char* end = nullptr;
    long long id = std::strtoll(v.c_str(), &end, 0);
    if (v.empty() || *end != '\0' || errno != 0 || id < 0 || id > 0xffffffffLL) {
      uri_fail(uri,
               "key 'marker': '" + v + "' is not a marker id (decimal or 0x hex, e.g. 0x00010001)");
    }
    o.target = NatNetOptions::Target::Marker;
    o.target_id = static_cast<int32_t>(static_cast<uint32_t>(id));
  }
  o.hand = q.get_choice("hand", 1, {"left", "right"}) == 0 ? SH_HAND_LEFT : SH_HAND_RIGHT;
  std::vector<double> off = q.get_doubles("offset", {0, 0, 0}, 3);
  for (double d : off) {
    if (!(d >= -1.0 && d <= 1.0))
      uri_fail(uri, "key 'offset': each component must be within [-1, 1] m");
  }
  o.offset_m = Eigen::Vector3f(static_cast<float>(off[0]), static_cast<float>(off[1]),
                               static_cast<float>(off[2]));
  o.z_up = q.get_choice("up", 0, {"y", "z"}) == 1;
  o.timeout_s = q.get_double("timeout_s", 2.0, 0.2, 60.0);
  q.finish();
  return o;
}

std::unique_ptr<Driver> make_natnet_driver(const Uri& uri) {
  return std::make_unique<NatNetDriver>(parse_natnet_options(uri));
}

}  // namespace steadyhand::natnet
