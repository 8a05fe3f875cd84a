#include "natnet/natnet_emulator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "base/clock.hpp"
#include "base/udp_socket.hpp"

namespace steadyhand::natnet_emu {

using net::Endpoint;
using net::UdpSocket;

namespace {

int64_t mono_ns() { return monotonic_ns(); }

constexpr double kPi = 3.14159265358979323846;

Ver default_app_version(const Ver& natnet) {
  if (natnet[0] <= 3) return {2, 3, 0, 0};
  if (natnet[1] == 0) return {3, 0, 0, 0};
  if (natnet[1] == 1) return {3, 1, 0, 0};
  return {3, 2, 0, 0};
}

std::array<double, 3> rotate(const std::array<double, 4>& q, const std::array<double, 3>& v) {
  // v' = q v q*, q = (x, y, z, w)
  const double x = q[0], y = q[1], z = q[2], w = q[3];
  const double tx = 2 * (y * v[2] - z * v[1]);
  const double ty = 2 * (z * v[0] - x * v[2]);
  const double tz = 2 * (x * v[1] - y * v[0]);
  return {v[0] + w * tx + (y * tz - z * ty), v[1] + w * ty + (z * tx - x * tz),
          v[2] + w * tz + (x * ty - y * tx)};
}

std::array<float, 3> to_f(const std::array<double, 3>& v) {
  return {static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
}

}  // namespace

const char* fault_name(Fault f) {
  switch (f) {
    case Fault::Truncate: return "truncate";
    case Fault::TruncateConsistent: return "truncate-consistent";
    case Fault::Oversize: return "oversize";
    case Fault::OversizeConsistent: return "oversize-consistent";
    case Fault::WrongVersion: return "wrong-version";
    case Fault::LyingCount: return "lying-count";
    case Fault::NegativeCount: return "negative-count";
    case Fault::BadSectionSize: return "bad-section-size";
    case Fault::UnknownMessage: return "unknown-message";
    case Fault::Garbage: return "garbage";
    case Fault::Empty: return "empty";
  }
  return "?";
}

bool parse_fault(const std::string& name, Fault& out) {
  for (int i = 0; i <= static_cast<int>(Fault::Empty); ++i) {
    if (name == fault_name(static_cast<Fault>(i))) {
      out = static_cast<Fault>(i);
      return true;
    }
  }
  return false;
}

struct Emulator::Client {
  Endpoint endpoint;
  int64_t last_seen_ns = 0;
};

struct Emulator::Sockets {
  UdpSocket command;
  UdpSocket data;
};

Emulator::Emulator(EmulatorConfig config) : config_(std::move(config)) {
  app_version_configured_ = config_.app_version != Ver{0, 0, 0, 0};
  if (!app_version_configured_) config_.app_version = default_app_version(config_.natnet_version);
  if (!(config_.rate_hz > 0 && config_.rate_hz <= 10000))
    throw std::invalid_argument("rate_hz out of range");
  if (config_.markers < 0 || config_.markers > 1000)
    throw std::invalid_argument("markers out of range");
  if (!net::parse_ipv4(config_.bind_address, bind_be_)) {
    throw std::invalid_argument("bind address must be a dotted IPv4 address");
  }
  if (!net::parse_ipv4(config_.group, group_be_) || !net::is_multicast(group_be_)) {
    throw std::invalid_argument("group must be an IPv4 multicast address");
  }
  rigid_body_name_ = config_.rigid_body_name;
  announced_version_ = config_.natnet_version;
  natnet_version_ = config_.natnet_version;
  app_version_ = config_.app_version;
  start_ns_ = mono_ns();
}

Emulator::~Emulator() { stop(); }

void Emulator::open_sockets() {
  auto s = std::make_unique<Sockets>();
  s->command.open();
  s->command.set_reuse_address(true);
  s->command.set_receive_buffer(4 << 20);
  s->command.bind(bind_be_, command_port_.load() ? command_port_.load() : config_.command_port);
  s->data.open();
  s->data.set_reuse_address(true);
  s->data.bind(bind_be_, data_port_.load() ? data_port_.load() : config_.data_port);
  if (config_.multicast) s->data.set_multicast_sender(bind_be_, 1, true);
  command_port_ = s->command.local_endpoint().port;
  data_port_ = s->data.local_endpoint().port;
  sockets_ = std::move(s);
}

void Emulator::close_sockets() { sockets_.reset(); }

void Emulator::start() {
  std::lock_guard<std::mutex> lock(mu_);
  if (running_) return;
  open_sockets();
  stop_ = false;
  running_ = true;
  thread_ = std::thread([this] { run(); });
}

void Emulator::stop() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (!running_) return;
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
  std::lock_guard<std::mutex> lock(mu_);
  close_sockets();
  running_ = false;
}

ScenePose Emulator::truth_at(double t_s) const {
  if (config_.pose) return config_.pose(t_s);
  return ScenePose{};
}

std::array<double, 3> Emulator::marker_truth_at(int k, double t_s) const {
  ScenePose p = truth_at(t_s);
  std::array<double, 3> off{0.0625, 0, 0};
  if (k > 0) {
    double a = 2 * kPi * k / std::max(1, config_.markers);
    off = {0.05 * std::cos(a), 0.02, 0.05 * std::sin(a)};
  }
  auto r = rotate(p.orientation, off);
  return {p.position_m[0] + r[0], p.position_m[1] + r[1], p.position_m[2] + r[2]};
}

uint64_t Emulator::ticks_at(int64_t host_ns) const {
  int64_t d = host_ns - start_ns_;
  if (d < 0) d = 0;
  const uint64_t ud = static_cast<uint64_t>(d);
  const uint64_t sec = ud / 1000000000ULL, rem = ud % 1000000000ULL;
  return sec * config_.clock_hz + rem * config_.clock_hz / 1000000000ULL;
}

SceneDefs Emulator::scene_defs() const {
  std::lock_guard<std::mutex> lock(mu_);
  return scene_defs_locked();
}

ServerInfoOut Emulator::server_info() const {
  std::lock_guard<std::mutex> lock(mu_);
  return server_info_locked();
}

FrameOut Emulator::make_frame(int32_t number, int64_t transmit_ns) const {
  std::lock_guard<std::mutex> lock(mu_);
  return make_frame_locked(number, transmit_ns);
}

SceneDefs Emulator::scene_defs_locked() const {
  SceneDefs d;
  RigidBodyDef rb;
  rb.name = rigid_body_name_;
  rb.id = config_.rigid_body_id;
  MarkerSetDef ms;
  ms.name = rb.name;
  for (int k = 0; k < config_.markers; ++k) {
    MarkerDef m;
    std::array<double, 3> off{0.0625, 0, 0};
    if (k > 0) {
      double a = 2 * kPi * k / config_.markers;
      off = {0.05 * std::cos(a), 0.02, 0.05 * std::sin(a)};
    }
    m.offset = to_f(off);
    m.name = "Marker" + std::to_string(k + 1);
    ms.marker_names.push_back(m.name);
    rb.markers.push_back(m);
  }
  d.rigid_bodies.push_back(rb);
  d.marker_sets.push_back(ms);
  for (int k = 1; k < config_.rigid_bodies; ++k) {
    RigidBodyDef extra;
    extra.name = rigid_body_name_ + " " + std::to_string(k + 1);
    extra.id = config_.rigid_body_id + k;
    d.rigid_bodies.push_back(extra);
  }
  return d;
}

ServerInfoOut Emulator::server_info_locked() const {
  ServerInfoOut s;
  s.app_name = config_.app_name;
  s.app_version = app_version_;
  s.natnet_version = announced_version_;
  s.clock_hz = config_.clock_hz;
  s.data_port = data_port_.load();
  s.multicast = config_.multicast;
  std::memcpy(s.group.data(), &group_be_, 4);
  return s;
}

FrameOut Emulator::make_frame_locked(int32_t number, int64_t transmit_ns) const {
  FrameOut f;
  f.frame_number = number;
  const int64_t mid_ns = transmit_ns - static_cast<int64_t>(config_.exposure_to_transmit_s * 1e9);
  const double t = std::max(0.0, static_cast<double>(mid_ns - start_ns_) * 1e-9);
  ScenePose p = truth_at(t);
  RigidBodyOut rb;
  rb.id = config_.rigid_body_id;
  rb.position = to_f(p.position_m);
  rb.orientation = {static_cast<float>(p.orientation[0]), static_cast<float>(p.orientation[1]),
                    static_cast<float>(p.orientation[2]), static_cast<float>(p.orientation[3])};
  rb.mean_error = static_cast<float>(config_.mean_error_m);
  rb.params = occluded_ ? 0 : 1;
  f.rigid_bodies.push_back(rb);
  for (int k = 1; k < config_.rigid_bodies; ++k) {
    RigidBodyOut extra = rb;
    extra.id = config_.rigid_body_id + k;
    extra.position[0] += 0.2f * static_cast<float>(k);
    f.rigid_bodies.push_back(extra);
  }
  for (int k = 0; k < config_.markers; ++k) {
    LabeledMarkerOut m;
    m.id = static_cast<int32_t>((static_cast<uint32_t>(config_.rigid_body_id) << 16) |
                                static_cast<uint32_t>(k + 1));
    m.position = to_f(marker_truth_at(k, t));
    m.size = 0.015625f;
    m.params = static_cast<int16_t>(0x0A | (occluded_ ? 0x01 : 0));
    m.residual = 0.000244140625f;
    f.labeled_markers.push_back(m);
  }
  f.timestamp = t;
  f.mid_exposure = ticks_at(mid_ns);
  f.data_received = f.mid_exposure + config_.clock_hz / 500;  // +2 ms
  f.transmit = ticks_at(transmit_ns);
  f.params = models_changed_flag_ ? 0x02 : 0;
  return f;
}

void Emulator::set_occluded(bool occluded) {
  std::lock_guard<std::mutex> lock(mu_);
  occluded_ = occluded;
}

void Emulator::set_streaming(bool streaming) {
  std::lock_guard<std::mutex> lock(mu_);
  streaming_ = streaming;
}

void Emulator::inject(Fault fault, int count) {
  std::lock_guard<std::mutex> lock(mu_);
  for (int i = 0; i < count; ++i) pending_faults_.push_back(fault);
}

void Emulator::restart(double down_s) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    restart_down_s_ = std::max(0.0, down_s);
  }
  cv_.notify_all();
}

void Emulator::restart_with_version(double down_s, const Ver& natnet_version) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    restart_down_s_ = std::max(0.0, down_s);
    restart_new_version_ = true;
    restart_version_ = natnet_version;
  }
  cv_.notify_all();
}

void Emulator::set_natnet_version(const Ver& natnet_version) {
  std::lock_guard<std::mutex> lock(mu_);
  apply_version_locked(natnet_version);
}

void Emulator::apply_version_locked(const Ver& v) {
  natnet_version_ = v;
  announced_version_ = v;
  if (!app_version_configured_) app_version_ = default_app_version(v);
}

Ver Emulator::natnet_version() const {
  std::lock_guard<std::mutex> lock(mu_);
  return natnet_version_;
}

void Emulator::change_models(const std::string& new_name) {
  std::lock_guard<std::mutex> lock(mu_);
  if (!new_name.empty()) rigid_body_name_ = new_name;
  models_changed_flag_ = true;
}

void Emulator::set_announced_version(const Ver& v) {
  std::lock_guard<std::mutex> lock(mu_);
  announced_version_ = v;
}

EmulatorStats Emulator::stats() const {
  std::lock_guard<std::mutex> lock(mu_);
  EmulatorStats s = stats_;
  s.clients = clients_.size();
  return s;
}

void Emulator::send_reply(uint32_t addr, uint16_t port, const Bytes& b) {
  if (sockets_) sockets_->command.send_to(Endpoint{addr, port}, b.data(), b.size());
}

void Emulator::handle_command(const uint8_t* data, size_t size, uint32_t addr, uint16_t port) {
  // Called with mu_ held.
  const int64_t now = mono_ns();
  Client* known = nullptr;
  for (auto& c : clients_) {
    if (c->endpoint == Endpoint{addr, port}) known = c.get();
  }
  if (known) known->last_seen_ns = now;
  if (size < 4) return;
  uint16_t id, len;
  std::memcpy(&id, data, 2);
  std::memcpy(&len, data + 2, 2);
  const uint8_t* payload = data + 4;
  const size_t n = std::min<size_t>(len, size - 4);
  switch (id) {
    case kIdConnect: {
      ClientHello hello = decode_connect(payload, n);
      (void)hello;
      ++stats_.connects;
      if (!config_.multicast && !known) {
        auto c = std::make_unique<Client>();
        c->endpoint = Endpoint{addr, port};
        c->last_seen_ns = now;
        clients_.push_back(std::move(c));
      }
      send_reply(addr, port, encode_server_info(server_info_locked()));
      break;
    }
    case kIdDiscovery: {
      send_reply(addr, port, encode_server_info(server_info_locked()));
      break;
    }
    case kIdRequestModelDef: {
      ++stats_.model_def_requests;
      send_reply(addr, port, encode_model_defs(scene_defs_locked(), natnet_version_));
      break;
    }
    case kIdRequestFrame: {
      FrameLayout layout;
      layout.version = natnet_version_;
      layout.end_of_data = config_.end_of_data;
      layout.precision_in_4_0 = config_.precision_in_4_0;
      send_reply(addr, port, encode_frame(make_frame_locked(frame_number_, now), layout));
      break;
    }
    case kIdKeepAlive: ++stats_.keep_alives; break;
    case kIdDisconnect: {
      ++stats_.disconnects;
      clients_.erase(std::remove_if(clients_.begin(), clients_.end(),
                                    [&](const std::unique_ptr<Client>& c) {
                                      return c->endpoint == Endpoint{addr, port};
                                    }),
                     clients_.end());
      break;
    }
    case kIdEchoRequest: {
      uint64_t stamp = 0;
      if (n >= 8) std::memcpy(&stamp, payload, 8);
      send_reply(addr, port, encode_echo_response(stamp, ticks_at(now)));
      break;
    }
    case kIdRequest: {
      ++stats_.requests;
      size_t l = 0;
      while (l < n && payload[l] != 0) ++l;
      std::string cmd(reinterpret_cast<const char*>(payload), l);
      if (cmd == "FrameRate") {
        send_reply(addr, port, encode_response_float(static_cast<float>(config_.rate_hz)));
      } else if (cmd == "UnitsToMillimeters") {
        send_reply(addr, port, encode_response_float(1000.0f));
      } else if (cmd == "UpAxis") {
        send_reply(addr, port, encode_response_int(1));
      } else if (cmd == "Bitstream") {
        const Ver& v = natnet_version_;
        send_reply(addr, port,
                   encode_response_string("Bitstream," + std::to_string(v[0]) + "." +
                                          std::to_string(v[1]) + "." + std::to_string(v[2]) + "." +
                                          std::to_string(v[3])));
      } else if (cmd.rfind("Bitstream,", 0) == 0) {
        send_reply(addr, port, encode_response_int(1));  // switching is not emulated
      } else if (cmd == "TimelinePlay" || cmd == "TimelineStop" || cmd == "LiveMode" ||
                 cmd == "EditMode" || cmd.rfind("SetPlayback", 0) == 0) {
        send_reply(addr, port, encode_response_int(0));
      } else {
        send_reply(addr, port, encode_unrecognized());
      }
      break;
    }
    default: send_reply(addr, port, encode_unrecognized()); break;
  }
}

void Emulator::send_frame(int64_t now_ns) {
  // Called with mu_ held.
  if (!sockets_ || !streaming_) return;
  // Unicast: forget clients that went silent.
  const int64_t timeout = static_cast<int64_t>(config_.client_timeout_s * 1e9);
  clients_.erase(std::remove_if(clients_.begin(), clients_.end(),
                                [&](const std::unique_ptr<Client>& c) {
                                  return now_ns - c->last_seen_ns > timeout;
                                }),
                 clients_.end());
  ++frame_number_;
  FrameOut f = make_frame_locked(frame_number_, now_ns);
  models_changed_flag_ = false;
  FrameLayout layout;
  layout.version = natnet_version_;
  layout.end_of_data = config_.end_of_data;
  layout.precision_in_4_0 = config_.precision_in_4_0;
  Bytes b;
  if (!pending_faults_.empty()) {
    Fault fault = pending_faults_.front();
    pending_faults_.erase(pending_faults_.begin());
    ++stats_.faults_sent;
    auto next_rand = [this] {
      rng_ = rng_ * 1664525u + 1013904223u;
      return static_cast<uint8_t>(rng_ >> 24);
    };
    switch (fault) {
      case Fault::WrongVersion:
        layout.version = ver_at_least(layout.version, 4, 1) ? Ver{3, 1, 0, 0} : Ver{4, 1, 0, 0};
        b = encode_frame(f, layout);
        break;
      case Fault::LyingCount:
        layout.lie_rigid_body_count = 0x7fffffff;
        b = encode_frame(f, layout);
        break;
      case Fault::NegativeCount:
        layout.lie_rigid_body_count = -1;
        b = encode_frame(f, layout);
        break;
      case Fault::BadSectionSize:
        layout.rigid_body_size_error = 7;
        b = encode_frame(f, layout);
        break;
      case Fault::Truncate:
      case Fault::TruncateConsistent: {
        b = encode_frame(f, layout);
        b.resize(b.size() / 2);
        if (fault == Fault::TruncateConsistent) {
          uint16_t n = static_cast<uint16_t>(b.size() - 4);
          std::memcpy(b.data() + 2, &n, 2);
        }
        break;
      }
      case Fault::Oversize:
      case Fault::OversizeConsistent: {
        b = encode_frame(f, layout);
        for (int i = 0; i < 512; ++i) b.push_back(next_rand());
        if (fault == Fault::OversizeConsistent) {
          uint16_t n = static_cast<uint16_t>(b.size() - 4);
          std::memcpy(b.data() + 2, &n, 2);
        }
        break;
      }
      case Fault::UnknownMessage: b = {77, 0, 4, 0, 1, 2, 3, 4}; break;
      case Fault::Garbage:
        b.resize(64);
        for (auto& x : b) x = next_rand();
        break;
      case Fault::Empty: b.clear(); break;
    }
  } else {
    b = encode_frame(f, layout);
  }
  ++stats_.frames_sent;
  stats_.last_frame_number = frame_number_;
  if (config_.multicast) {
    sockets_->data.send_to(Endpoint{group_be_, data_port_.load()}, b.data(), b.size());
  } else {
    for (auto& c : clients_) sockets_->data.send_to(c->endpoint, b.data(), b.size());
  }
}

void Emulator::run() {
  const int64_t period = static_cast<int64_t>(1e9 / config_.rate_hz);
  int64_t next = mono_ns() + period;
  std::vector<uint8_t> buf(65536);
  std::unique_lock<std::mutex> lock(mu_);
  while (!stop_) {
    if (restart_down_s_ >= 0) {
      double down = restart_down_s_;
      restart_down_s_ = -1;
      close_sockets();
      clients_.clear();
      frame_number_ = 0;
      ++stats_.restarts;
      if (restart_new_version_) {
        restart_new_version_ = false;
        apply_version_locked(restart_version_);  // comes back as another server version
      }
      cv_.wait_for(lock, std::chrono::duration<double>(down), [this] { return stop_; });
      if (stop_) break;
      try {
        open_sockets();
      } catch (const std::exception&) {
        restart_down_s_ = 0.1;  // port busy: try again shortly
        continue;
      }
      next = mono_ns() + period;
    }
    int64_t now = mono_ns();
    int timeout_ms = static_cast<int>(std::clamp<int64_t>((next - now + 999999) / 1000000, 0, 20));
    UdpSocket* cmd = sockets_ ? &sockets_->command : nullptr;
    lock.unlock();
    bool ready[1] = {false};
    const UdpSocket* socks[1] = {cmd};
    if (cmd) {
      net::wait_readable(socks, 1, timeout_ms, ready);
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(timeout_ms));
    }
    lock.lock();
    if (stop_) break;
    if (ready[0] && sockets_ && cmd == &sockets_->command) {
      for (int i = 0; i < 64; ++i) {
        Endpoint from;
        long n = sockets_->command.receive(buf.data(), buf.size(), &from);
        if (n < 0) {
          if (n == -1) break;
          continue;
        }
        handle_command(buf.data(), static_cast<size_t>(n), from.addr_be, from.port);
        if (!sockets_) break;
      }
    }
    now = mono_ns();
    if (now >= next) {
      send_frame(now);
      next += period;
      if (next < now) next = now + period;  // fell behind: do not burst
    }
  }
}

}  // namespace steadyhand::natnet_emu
