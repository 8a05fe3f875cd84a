// The emulator's own encoder and command interpreter. Deliberately independent of
// native/src/drivers/yost (the driver's codec): written from the fact sheet, sections 3-8, 13.
#include "yost_emulator.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <sys/eventfd.h>
#include <termios.h>
#include <unistd.h>

#include <time.h>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <random>
#include <stdexcept>

namespace steadyhand::yost_emu {
namespace {

int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

constexpr double kGravityPerG = 9.80665;
constexpr int64_t kNever = INT64_MAX;

// ---- big-endian writer (the emulator's own) --------------------------------------------------
struct Out {
  std::vector<uint8_t> b;
  void u8(uint32_t v) { b.push_back(static_cast<uint8_t>(v & 0xFF)); }
  void u32(uint32_t v) {
    for (int sh = 24; sh >= 0; sh -= 8) b.push_back(static_cast<uint8_t>((v >> sh) & 0xFF));
  }
  void f32(double v) {
    float f = static_cast<float>(v);
    uint32_t u;
    std::memcpy(&u, &f, 4);
    u32(u);
  }
  void vec(const Eigen::Vector3d& v) {
    f32(v.x());
    f32(v.y());
    f32(v.z());
  }
  void text(const std::string& s, size_t n) {
    for (size_t i = 0; i < n; ++i) b.push_back(i < s.size() ? static_cast<uint8_t>(s[i]) : ' ');
  }
};

uint32_t be32(const uint8_t* p) {
  return (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | uint32_t{p[3]};
}
float bef(const uint8_t* p) {
  uint32_t u = be32(p);
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

/// Argument bytes of each host command (fact sheet section 7; 0x6A/0x75 older variant).
size_t arg_bytes(uint8_t c) {
  // One line per group of commands, as the fact sheet lists them.
  // clang-format off
  switch (c) {
    case 0x10: case 0x69: case 0x6A: case 0x6B: case 0x6C: case 0x6D: case 0x74: case 0x79:
    case 0x7B: case 0x7C: case 0x7D: case 0x7E: case 0xA9: case 0xC4: case 0xE3: case 0xE9:
      return 1;
    case 0x5F: case 0x63: case 0x65: case 0x67: case 0x75: case 0xDD: case 0xE7: return 4;
    case 0x50: case 0x64: case 0x66: return 8;
    case 0x30: case 0x31: case 0x32: case 0x52: case 0x76: case 0x77: case 0xEE: return 12;
    case 0x15: case 0x61: return 16;
    case 0x62: return 36;
    case 0xA0: case 0xA1: case 0xA6: return 48;
    default: return 0;
  }
  // clang-format on
}

bool streamable(uint8_t c) {
  return c <= 0x0C || (c >= 0x20 && c <= 0x23) || (c >= 0x25 && c <= 0x29) ||
         (c >= 0x2B && c <= 0x2D) || (c >= 0x40 && c <= 0x43) || c == 0xFA;
}

struct Settings {
  uint32_t header = 0;
  std::array<uint8_t, 8> slots{{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}};
  uint32_t interval = 10000, duration = 0xFFFFFFFFu, delay = 0;
  uint8_t filter_mode = 1, axis = 0;
  Eigen::Quaterniond tare = Eigen::Quaterniond::Identity();
  uint8_t accel_range = 0, gyro_range = 2, compass_range = 1;
  uint8_t gyro_on = 1, accel_on = 1, compass_on = 1;
  uint8_t led_mode = 0;
  std::array<float, 3> led{{0, 0, 1}};
  uint32_t baud = 115200;
};

}  // namespace

struct Emulator::Sensor {
  int index = 0;
  uint32_t serial = 0;
  int master = -1, slave_keep = -1;
  std::string slave;
  bool plugged = false;
  Settings set, committed;
  bool streaming = false, stream_header = false;
  int64_t period_ns = 10000000, next_packet = kNever, stream_end = kNever;
  int64_t clock_epoch = 0;
  uint32_t clock_base = 0;
  int64_t silent_until = 0;
  int64_t next_stall = kNever, stall_until = 0;
  bool frozen = false;
  bool paused = false;
  Eigen::Quaterniond frozen_q = Eigen::Quaterniond::Identity();
  std::vector<uint8_t> rx;
  std::string text_line;
  struct Pending {
    int64_t due;
    std::vector<uint8_t> bytes;
  };
  std::deque<Pending> pending;
  std::vector<uint8_t> tx;
  Faults faults;
  uint64_t fault_count = 0, fault_cycle = 0;
  std::vector<int64_t> write_times;  // index = Stats::packets - 1
  std::mt19937 rng;
  Stats st;
};

Emulator::Emulator(Config config) : cfg_(std::move(config)) {
  if (cfg_.sensors < 1 || cfg_.sensors > 32) throw std::runtime_error("sensors must be 1..32");
  model_ = std::make_unique<sim::GloveModel>(cfg_.glove);
  for (int i = 0; i < cfg_.sensors; ++i) {
    auto s = std::make_unique<Sensor>();
    s->index = i;
    s->serial = cfg_.first_serial + static_cast<uint32_t>(i);
    s->faults = cfg_.faults;
    s->rng.seed(static_cast<uint32_t>(cfg_.glove.seed * 7919u + static_cast<uint64_t>(i)));
    sensors_.push_back(std::move(s));
  }
}

Emulator::~Emulator() { stop(); }

void Emulator::start() {
  std::lock_guard<std::mutex> lk(mu_);
  if (running_) return;
  wake_fd_ = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (wake_fd_ < 0) throw std::runtime_error("eventfd failed");
  epoch_ns_ = now_ns();
  for (auto& s : sensors_) {
    open_pty(*s);
    power_on(*s, epoch_ns_);
    s->clock_base = cfg_.clock_start_us;
    if (s->faults.stream_at_open) {
      // A previous host left it streaming, headerless, all corrected data at 100 Hz.
      s->set.slots = {{0x25, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}};
      s->streaming = true;
      s->stream_header = false;
      s->period_ns = 10000000;
      s->next_packet = epoch_ns_;
      // A pre-filled backlog: half a second of stale packets already queued.
      for (int k = 0; k < 50 && !s->faults.mute; ++k) {
        bool ok = true;
        auto d = command_data(*s, 0x25, epoch_ns_, &ok);
        s->tx.insert(s->tx.end(), d.begin(), d.end());
      }
    }
  }
  running_ = true;
  thread_ = std::thread([this] { thread_main(); });
  pthread_setname_np(thread_.native_handle(), "sh-yost-emu");
}

void Emulator::stop() {
  {
    std::lock_guard<std::mutex> lk(mu_);
    if (!running_) return;
    running_ = false;
  }
  wake();
  if (thread_.joinable()) thread_.join();
  std::lock_guard<std::mutex> lk(mu_);
  for (auto& s : sensors_) {
    close_pty(*s);
    if (!cfg_.link_dir.empty()) ::unlink(link_path(s->index).c_str());
  }
  if (wake_fd_ >= 0) ::close(wake_fd_);
  wake_fd_ = -1;
}

void Emulator::wake() {
  if (wake_fd_ >= 0) {
    uint64_t one = 1;
    ssize_t r = ::write(wake_fd_, &one, sizeof one);
    (void)r;
  }
}

std::string Emulator::slave_path(int i) const {
  std::lock_guard<std::mutex> lk(mu_);
  return sensors_.at(static_cast<size_t>(i))->slave;
}

std::string Emulator::link_path(int i) const {
  if (cfg_.link_dir.empty()) return {};
  return cfg_.link_dir + "/imu" + std::to_string(i);
}

void Emulator::open_pty(Sensor& s) {
  int m = posix_openpt(O_RDWR | O_NOCTTY);
  if (m < 0 || grantpt(m) != 0 || unlockpt(m) != 0) {
    if (m >= 0) ::close(m);
    throw std::runtime_error(std::string("posix_openpt failed: ") + std::strerror(errno));
  }
  char name[128];
  if (ptsname_r(m, name, sizeof name) != 0) {
    ::close(m);
    throw std::runtime_error("ptsname failed");
  }
  // Keep one slave descriptor open so the master never sees EIO while no host has the port
  // open, and make the line raw: float data are full of bytes a cooked tty would eat.
  int sl = ::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (sl < 0) {
    ::close(m);
    throw std::runtime_error(std::string("cannot open pty slave: ") + std::strerror(errno));
  }
  termios t{};
  tcgetattr(sl, &t);
  cfmakeraw(&t);
  tcsetattr(sl, TCSANOW, &t);
  int fl = fcntl(m, F_GETFL);
  fcntl(m, F_SETFL, fl | O_NONBLOCK);
  fcntl(m, F_SETFD, FD_CLOEXEC);
  s.master = m;
  s.slave_keep = sl;
  s.slave = name;
  s.plugged = true;
  s.st.plugged = true;
  if (!cfg_.link_dir.empty()) {
    std::string link = link_path(s.index);
    std::string tmp = link + ".tmp";
    ::unlink(tmp.c_str());
    if (::symlink(name, tmp.c_str()) != 0 || ::rename(tmp.c_str(), link.c_str()) != 0) {
      throw std::runtime_error("cannot create symlink " + link + ": " + std::strerror(errno));
    }
  }
}

void Emulator::close_pty(Sensor& s) {
  if (s.master >= 0) ::close(s.master);
  if (s.slave_keep >= 0) ::close(s.slave_keep);
  s.master = s.slave_keep = -1;
  s.slave.clear();
  s.plugged = false;
  s.st.plugged = false;
}

void Emulator::power_on(Sensor& s, int64_t now) {
  s.set = s.committed;
  s.streaming = false;
  s.st.streaming = false;
  s.next_packet = s.stream_end = kNever;
  s.clock_epoch = now;
  s.clock_base = 0;
  s.rx.clear();
  s.tx.clear();
  s.pending.clear();
  s.text_line.clear();
  s.frozen = false;
  s.next_stall =
      s.faults.stall_every_ms ? now + int64_t{s.faults.stall_every_ms} * 1000000 : kNever;
}

void Emulator::unplug(int i) {
  {
    std::lock_guard<std::mutex> lk(mu_);
    Sensor& s = *sensors_.at(static_cast<size_t>(i));
    close_pty(s);
    s.streaming = false;
    s.st.streaming = false;
    if (!cfg_.link_dir.empty()) ::unlink(link_path(i).c_str());
  }
  wake();
}

void Emulator::replug(int i) {
  {
    std::lock_guard<std::mutex> lk(mu_);
    Sensor& s = *sensors_.at(static_cast<size_t>(i));
    if (s.plugged) return;
    open_pty(s);
    power_on(s, now_ns());
  }
  wake();
}

void Emulator::set_faults(int i, const Faults& f) {
  {
    std::lock_guard<std::mutex> lk(mu_);
    Sensor& s = *sensors_.at(static_cast<size_t>(i));
    s.faults = f;
    s.fault_count = 0;
    int64_t now = now_ns();
    s.next_stall = f.stall_every_ms ? now + int64_t{f.stall_every_ms} * 1000000 : kNever;
  }
  wake();
}

void Emulator::pause_stream(int i, bool paused) {
  {
    std::lock_guard<std::mutex> lk(mu_);
    sensors_.at(static_cast<size_t>(i))->paused = paused;
  }
  wake();
}

void Emulator::record_writes(bool on) {
  std::lock_guard<std::mutex> lk(mu_);
  record_writes_ = on;
}

int64_t Emulator::write_time_ns(int i, uint64_t n) const {
  std::lock_guard<std::mutex> lk(mu_);
  const auto& w = sensors_.at(static_cast<size_t>(i))->write_times;
  return n >= 1 && n <= w.size() ? w[n - 1] : 0;
}

Stats Emulator::stats(int i) const {
  std::lock_guard<std::mutex> lk(mu_);
  return sensors_.at(static_cast<size_t>(i))->st;
}

double Emulator::model_time_s(int64_t host_ns) const {
  return static_cast<double>(host_ns - epoch_ns_) * 1e-9;
}

sim::GloveTruth Emulator::truth_at_host_ns(int64_t host_ns) const {
  double t = model_time_s(host_ns);
  return model_->truth_at(t < 0 ? 0 : t);
}

uint32_t Emulator::clock_us(const Sensor& s, int64_t at_ns) const {
  int64_t us = (at_ns - s.clock_epoch) / 1000;
  return s.clock_base + static_cast<uint32_t>(static_cast<uint64_t>(us) & 0xFFFFFFFFu);
}

// ---- data model ----------------------------------------------------------------------------

namespace {

/// Right-handed model frame -> Yost natural frame (left-handed: z mirrored), then the axis
/// byte (permutation in the low 3 bits, negations 0x20 X, 0x10 Y, 0x08 Z).
Eigen::Vector3d to_device(const Eigen::Vector3d& v_rh, uint8_t axis) {
  Eigen::Vector3d n(v_rh.x(), v_rh.y(), -v_rh.z());  // right, up, forward
  Eigen::Vector3d d;
  switch (axis & 0x07) {
    case 1: d = Eigen::Vector3d(n.x(), n.z(), n.y()); break;  // XZY
    case 2: d = Eigen::Vector3d(n.y(), n.x(), n.z()); break;  // YXZ
    case 3: d = Eigen::Vector3d(n.z(), n.x(), n.y()); break;  // YZX
    case 4: d = Eigen::Vector3d(n.y(), n.z(), n.x()); break;  // ZXY
    case 5: d = Eigen::Vector3d(n.z(), n.y(), n.x()); break;  // ZYX
    default: d = n; break;
  }
  if (axis & 0x20) d.x() = -d.x();
  if (axis & 0x10) d.y() = -d.y();
  if (axis & 0x08) d.z() = -d.z();
  return d;
}

}  // namespace

std::vector<uint8_t> Emulator::command_data(Sensor& s, uint8_t c, int64_t at_ns, bool* ok) {
  *ok = true;
  Out o;
  const int imu = imu_of(s.index);
  double t = model_time_s(at_ns);
  if (t < 0) t = 0;
  auto reading = [&]() { return model_->measure(imu, t); };
  auto orientation = [&]() {
    Eigen::Quaterniond q = model_->truth_at(t).sensor_to_enu[static_cast<size_t>(imu)];
    // Mirror into the left-handed device frame: (x, y, z, w) -> (-x, -y, z, w).
    Eigen::Quaterniond d(q.w(), -q.x(), -q.y(), q.z());
    if (s.set.filter_mode == 0) {
      if (!s.frozen) {
        s.frozen = true;
        s.frozen_q = d;
      }
      return s.frozen_q;
    }
    s.frozen = false;
    return d;
  };
  auto quat = [&](const Eigen::Quaterniond& q) {
    o.f32(q.x());
    o.f32(q.y());
    o.f32(q.z());
    o.f32(q.w());
  };
  const uint8_t ax = s.set.axis;
  auto gyro = [&](const sim::GloveReading& r) { return to_device(r.gyro_rad_s, ax); };
  auto accel = [&](const sim::GloveReading& r) {
    return to_device(r.accel_m_s2 * (cfg_.accel_sign / kGravityPerG), ax);
  };
  auto mag = [&](const sim::GloveReading& r) { return to_device(r.mag_uT / 100.0, ax); };
  switch (c) {
    case 0x00: quat(s.set.tare.conjugate() * orientation()); break;
    case 0x06: quat(orientation()); break;
    case 0x20: {
      auto r = reading();
      o.vec(gyro(r));
      o.vec(accel(r).normalized());
      o.vec(mag(r).normalized());
      break;
    }
    case 0x21:
    case 0x26: o.vec(gyro(reading())); break;
    case 0x22: o.vec(accel(reading()).normalized()); break;
    case 0x23: o.vec(mag(reading()).normalized()); break;
    case 0x25: {
      auto r = reading();
      o.vec(gyro(r));
      o.vec(accel(r));
      o.vec(mag(r));
      break;
    }
    case 0x27: o.vec(accel(reading())); break;
    case 0x28: o.vec(mag(reading())); break;
    case 0x29: {
      auto tr = model_->truth_at(t);
      Eigen::Vector3d f = tr.sensor_to_enu[static_cast<size_t>(imu)] *
                          tr.specific_force_body_m_s2[static_cast<size_t>(imu)];
      Eigen::Vector3d lin = (f - Eigen::Vector3d(0, 0, cfg_.glove.gravity_m_s2)) / kGravityPerG;
      o.vec(to_device(lin, ax));
      break;
    }
    case 0x2B: o.f32(30.0); break;
    case 0x2C: o.f32(86.0); break;
    case 0x2D: {
      double w = model_->truth_at(t).rate_body_rad_s[static_cast<size_t>(imu)].norm();
      o.f32(1.0 / (1.0 + 5.0 * w));
      break;
    }
    case 0x40: {
      auto r = reading();
      o.vec(gyro(r) * kRawPerRadS);
      o.vec(accel(r) * kRawPerG);
      o.vec(mag(r) * kRawPerGauss);
      break;
    }
    case 0x41: o.vec(gyro(reading()) * kRawPerRadS); break;
    case 0x42: o.vec(accel(reading()) * kRawPerG); break;
    case 0x43: o.vec(mag(reading()) * kRawPerGauss); break;
    case 0xFA: o.u8(0); break;
    default: *ok = false; break;
  }
  return o.b;
}

// ---- output ---------------------------------------------------------------------------------

void Emulator::reply(Sensor& s, std::vector<uint8_t> bytes, int64_t now) {
  int64_t due = now + int64_t{s.faults.reply_delay_ms} * 1000000;
  s.pending.push_back({due, std::move(bytes)});
}

void Emulator::flush_tx(Sensor& s) {
  while (!s.tx.empty() && s.master >= 0) {
    ssize_t w = ::write(s.master, s.tx.data(), s.tx.size());
    if (w <= 0) break;
    s.tx.erase(s.tx.begin(), s.tx.begin() + w);
  }
}

void Emulator::emit_due(Sensor& s, int64_t now) {
  if (!s.plugged) return;
  if (s.faults.mute) s.pending.clear();  // a mute sensor never answers
  // Replies that are due go out between packets (packets are atomic).
  while (!s.pending.empty() && s.pending.front().due <= now) {
    s.tx.insert(s.tx.end(), s.pending.front().bytes.begin(), s.pending.front().bytes.end());
    s.pending.pop_front();
  }
  if (s.next_stall != kNever && now >= s.next_stall) {
    s.stall_until = s.next_stall + int64_t{s.faults.stall_ms} * 1000000;
    s.next_stall += int64_t{s.faults.stall_every_ms} * 1000000;
    ++s.st.stalls;
  }
  while (s.streaming && s.next_packet <= now) {
    const int64_t at = s.next_packet;
    s.next_packet += s.period_ns;
    if (at >= s.stream_end) {
      s.streaming = false;
      s.st.streaming = false;
      break;
    }
    // The sensor hangs: no samples in a stall, while paused or while mute.
    if (at < s.stall_until || s.paused || s.faults.mute) continue;
    Out data;
    for (uint8_t slot : s.set.slots) {
      if (slot == 0xFF) continue;
      bool ok = true;
      auto d = command_data(s, slot, at, &ok);
      data.b.insert(data.b.end(), d.begin(), d.end());
    }
    std::vector<uint8_t>& d = data.b;
    uint32_t sum = 0;
    for (uint8_t b : d) sum += b;
    Out pkt;
    if (s.stream_header) {
      const uint32_t h = s.set.header;
      if (h & 0x01) pkt.u8(0);
      if (h & 0x02) pkt.u32(clock_us(s, at));
      if (h & 0x04) pkt.u8(0xFF);
      if (h & 0x08) pkt.u8(sum);
      if (h & 0x10) pkt.u8(0xFE);
      if (h & 0x20) pkt.u32(s.serial);
      if (h & 0x40) pkt.u8(static_cast<uint32_t>(d.size()));
    }
    ++s.st.session_packets;
    // Faults on every fault_every-th packet of a session, cycling through the kinds.
    std::vector<uint8_t> garbage;
    const Faults& f = s.faults;
    if (f.fault_every && s.st.session_packets % f.fault_every == 0 &&
        (f.fault_limit == 0 || s.fault_count < f.fault_limit) && !d.empty()) {
      int kinds[3];
      int nk = 0;
      if (f.garbage) kinds[nk++] = 0;
      if (f.checksum) kinds[nk++] = 1;
      if (f.drop) kinds[nk++] = 2;
      if (nk > 0) {
        int kind = kinds[s.fault_cycle++ % static_cast<uint64_t>(nk)];
        if (kind == 0) {
          size_t n = 1 + s.rng() % (f.garbage_max ? f.garbage_max : 1);
          for (size_t k = 0; k < n; ++k) garbage.push_back(static_cast<uint8_t>(s.rng() & 0xFF));
        } else if (kind == 1) {
          size_t at_byte = s.rng() % d.size();
          d[at_byte] = static_cast<uint8_t>(d[at_byte] ^ (1u << (s.rng() % 8)));
        } else {
          // Leave out one non-zero byte (a lost 0x00 cannot be seen by a byte sum).
          std::vector<size_t> nz;
          for (size_t k = 0; k < d.size(); ++k) {
            if (d[k] != 0) nz.push_back(k);
          }
          if (!nz.empty())
            d.erase(d.begin() + static_cast<std::ptrdiff_t>(nz[s.rng() % nz.size()]));
        }
        ++s.fault_count;
        // Counted below once the packet is really handed to the pty.
        kinds[0] = kind;
        nk = -1 - kind;
      }
      pkt.b.insert(pkt.b.end(), d.begin(), d.end());
      pkt.b.insert(pkt.b.end(), garbage.begin(), garbage.end());
      if (s.tx.size() > 16384) {
        ++s.st.overflow_drops;
        continue;
      }
      if (nk == -1) {
        ++s.st.garbage_bursts;
        s.st.garbage_bytes += garbage.size();
      }
      if (nk == -2) ++s.st.checksum_faults;
      if (nk == -3) ++s.st.drop_faults;
    } else {
      pkt.b.insert(pkt.b.end(), d.begin(), d.end());
      if (s.tx.size() > 16384) {
        ++s.st.overflow_drops;
        continue;
      }
    }
    s.tx.insert(s.tx.end(), pkt.b.begin(), pkt.b.end());
    ++s.st.packets;
    if (record_writes_ && s.write_times.size() < 2000000) {
      s.write_times.resize(s.st.packets, 0);
      s.write_times[s.st.packets - 1] = now_ns();
    }
  }
  flush_tx(s);
}

// ---- input ----------------------------------------------------------------------------------

void Emulator::on_input(Sensor& s, int64_t now) {
  uint8_t buf[1024];
  for (;;) {
    ssize_t n = ::read(s.master, buf, sizeof buf);
    if (n <= 0) break;
    if (s.faults.mute) {
      s.st.ignored_bytes += static_cast<uint64_t>(n);  // read and thrown away
      s.rx.clear();
      continue;
    }
    if (now < s.silent_until) continue;  // resetting: input is lost
    s.rx.insert(s.rx.end(), buf, buf + n);
  }
  parse(s, now);
}

void Emulator::parse(Sensor& s, int64_t now) {
  size_t i = 0;
  while (i < s.rx.size()) {
    uint8_t b = s.rx[i];
    if (s.faults.v3_firmware && (b == '?' || b == '!')) {
      size_t nl = i;
      while (nl < s.rx.size() && s.rx[nl] != '\n') ++nl;
      if (nl == s.rx.size()) break;  // wait for the end of the line
      std::string line(s.rx.begin() + static_cast<std::ptrdiff_t>(i),
                       s.rx.begin() + static_cast<std::ptrdiff_t>(nl));
      i = nl + 1;
      std::string answer =
          b == '?' ? "0,1,2,3,4,5,6,7,8,9,10,16,17,38,39,40,84,85,86,94,95\r\n" : "0\r\n";
      reply(s, std::vector<uint8_t>(answer.begin(), answer.end()), now);
      continue;
    }
    if (b != 0xF7 && b != 0xF9) {
      ++i;  // not a start byte: skipped (ASCII is not emulated)
      continue;
    }
    if (i + 1 >= s.rx.size()) break;
    uint8_t c = s.rx[i + 1];
    size_t na = arg_bytes(c);
    if (i + 2 + na >= s.rx.size()) break;  // wait for the rest, however long it takes
    uint32_t sum = c;
    for (size_t k = 0; k < na; ++k) sum += s.rx[i + 2 + k];
    if ((sum & 0xFF) != s.rx[i + 2 + na]) {
      ++s.st.bad_commands;
      ++i;  // drop the start byte, rescan
      continue;
    }
    ++s.st.commands;
    execute(s, b, c, s.rx.data() + i + 2, now);
    i += 3 + na;
    if (now < s.silent_until) {
      i = s.rx.size();
      break;
    }
  }
  s.rx.erase(s.rx.begin(), s.rx.begin() + static_cast<std::ptrdiff_t>(i));
}

/// What a command answers: its data (if it has any) and whether it succeeded; `silent`: the
/// command answers nothing at all (a reset).
struct Emulator::Answer {
  Out data;
  bool ok = true;
  bool has_data = false;
  bool silent = false;
  void with(const Out& o) {
    data = o;
    has_data = true;
  }
};

void Emulator::execute(Sensor& s, uint8_t start, uint8_t c, const uint8_t* a, int64_t now) {
  if (s.faults.v3_firmware) {
    answer_as_v3(s, c, now);
    return;
  }
  Answer ans;
  if (!identity_command(s, c, a, ans) && !streaming_command(s, start, c, a, now, ans) &&
      !configuration_command(s, c, a, now, ans) && !system_command(s, c, a, now, ans)) {
    // Component data and orientation on demand; anything else is unknown (0xE5 included:
    // the bootloader is never emulated).
    auto d = command_data(s, c, now, &ans.ok);
    if (ans.ok) {
      ans.data.b = std::move(d);
      ans.has_data = true;
    }
  }
  if (!ans.silent) respond(s, start, c, ans, now);
}

void Emulator::answer_as_v3(Sensor& s, uint8_t c, int64_t now) {
  // A 3.0 device: little-endian, u64 serial, text-ish strings. Enough to be refused.
  Out o;
  if (c == 0xED) {
    uint64_t ser = (uint64_t{0x1A} << 56) | s.serial;
    for (int k = 0; k < 8; ++k) o.u8(static_cast<uint32_t>((ser >> (8 * k)) & 0xFF));
  } else if (c == 0xDF) {
    std::string v = "3.0.5 2024";
    o.b.assign(v.begin(), v.end());
    o.b.push_back(0);
  } else if (c == 0xE6) {
    std::string v = "TSS-3.0-USB";
    o.b.assign(v.begin(), v.end());
    o.b.push_back(0);
  }
  if (!o.b.empty()) reply(s, o.b, now);
}

bool Emulator::identity_command(Sensor& s, uint8_t c, const uint8_t* a, Answer& out) {
  Settings& st = s.set;
  Out d;
  switch (c) {
    case 0xED: d.u32(s.serial); break;
    case 0xDF: d.text(cfg_.firmware, 12); break;
    case 0xE6: d.text(cfg_.hardware, 32); break;
    case 0xDD: st.header = be32(a) & 0x7F; return true;  // the response header
    case 0xDE: d.u32(st.header); break;
    default: return false;
  }
  out.with(d);
  return true;
}

bool Emulator::streaming_command(Sensor& s, uint8_t start, uint8_t c, const uint8_t* a, int64_t now,
                                 Answer& out) {
  Settings& st = s.set;
  Out d;
  switch (c) {
    case 0x50: {  // the slots: all valid and at most 255 bytes together, or none
      size_t total = 0;
      bool ok = true;
      for (int k = 0; k < 8; ++k) {
        uint8_t sl = a[k];
        if (sl == 0xFF) continue;
        bool dok = true;
        if (!streamable(sl)) {
          ok = false;
          break;
        }
        total += command_data(s, sl, now, &dok).size();
        if (!dok) ok = false;
      }
      if (total > 255) ok = false;
      if (ok) {
        for (int k = 0; k < 8; ++k) st.slots[static_cast<size_t>(k)] = a[k];
      } else {
        st.slots.fill(0xFF);
      }
      out.ok = ok;
      return true;
    }
    case 0x51:
      for (uint8_t sl : st.slots) d.u8(sl);
      break;
    case 0x52:
      st.interval = be32(a);
      st.duration = be32(a + 4);
      st.delay = be32(a + 8);
      return true;
    case 0x53:
      d.u32(st.interval);
      d.u32(st.duration);
      d.u32(st.delay);
      break;
    case 0x54:
      for (uint8_t sl : st.slots) {
        if (sl == 0xFF) continue;
        bool dok = true;
        auto v = command_data(s, sl, now, &dok);
        d.b.insert(d.b.end(), v.begin(), v.end());
      }
      break;
    case 0x55: {
      s.streaming = true;
      s.st.streaming = true;
      s.stream_header = start == 0xF9;
      ++s.st.starts;
      s.st.session_packets = 0;
      uint32_t iv = st.interval;
      if (iv == 0) {
        s.period_ns = st.filter_mode == 0 ? 1250000 : 4000000;  // 800 Hz IMU / 250 Hz Kalman
      } else {
        s.period_ns = int64_t{iv < 1000 ? 1000u : iv} * 1000;
      }
      s.next_packet = now + int64_t{st.delay} * 1000;
      s.stream_end =
          st.duration == 0xFFFFFFFFu ? kNever : s.next_packet + int64_t{st.duration} * 1000;
      return true;
    }
    case 0x56:
      s.streaming = false;
      s.st.streaming = false;
      s.next_packet = kNever;
      return true;
    case 0x5F:
      s.clock_base = be32(a);
      s.clock_epoch = now;
      return true;
    default: return false;
  }
  out.with(d);
  return true;
}

bool Emulator::configuration_command(Sensor& s, uint8_t c, const uint8_t* a, int64_t now,
                                     Answer& out) {
  Settings& st = s.set;
  Out d;
  // A setting within its range is taken; one outside fails the command.
  auto ranged = [&](uint8_t& field, uint8_t max) {
    if (a[0] <= max)
      field = a[0];
    else
      out.ok = false;
  };
  switch (c) {
    case 0x60: {  // tare with the current orientation
      Eigen::Quaterniond q = model_->truth_at(model_time_s(now) < 0 ? 0 : model_time_s(now))
                                 .sensor_to_enu[static_cast<size_t>(imu_of(s.index))];
      st.tare = Eigen::Quaterniond(q.w(), -q.x(), -q.y(), q.z());
      return true;
    }
    case 0x61:
      st.tare = Eigen::Quaterniond(bef(a + 12), bef(a), bef(a + 4), bef(a + 8)).normalized();
      return true;
    case 0x80:
      d.f32(st.tare.x());
      d.f32(st.tare.y());
      d.f32(st.tare.z());
      d.f32(st.tare.w());
      break;
    case 0x74: st.axis = a[0]; return true;
    case 0x8F: d.u8(st.axis); break;
    case 0x78: return true;  // reset the Kalman filter: nothing to do
    case 0x7B: ranged(st.filter_mode, 5); return true;
    case 0x98: d.u8(st.filter_mode); break;
    case 0x79: ranged(st.accel_range, 2); return true;
    case 0x94: d.u8(st.accel_range); break;
    case 0x7D: ranged(st.gyro_range, 2); return true;
    case 0x9A: d.u8(st.gyro_range); break;
    case 0x7E: ranged(st.compass_range, 7); return true;
    case 0x9B: d.u8(st.compass_range); break;
    case 0x6B: st.gyro_on = a[0] ? 1 : 0; return true;
    case 0x6C: st.accel_on = a[0] ? 1 : 0; return true;
    case 0x6D: st.compass_on = a[0] ? 1 : 0; return true;
    case 0x8C: d.u8(st.gyro_on); break;
    case 0x8D: d.u8(st.accel_on); break;
    case 0x8E: d.u8(st.compass_on); break;
    case 0x84: d.u32(st.filter_mode == 0 ? 1250 : 4000); break;
    case 0xA5: return true;  // gyro auto-calibration: acknowledged
    case 0xC4: st.led_mode = a[0]; return true;
    case 0xC8: d.u8(st.led_mode); break;
    case 0xEE: st.led = {{bef(a), bef(a + 4), bef(a + 8)}}; return true;
    case 0xEF:
      for (float v : st.led) d.f32(v);
      break;
    default: return false;
  }
  out.with(d);
  return true;
}

bool Emulator::system_command(Sensor& s, uint8_t c, const uint8_t* a, int64_t now, Answer& out) {
  Settings& st = s.set;
  Out d;
  switch (c) {
    case 0xE0: st = Settings{}; return true;
    case 0xE1: s.committed = st; return true;
    case 0xE2:  // reset: silent while it "reboots"
      power_on(s, now);
      s.silent_until = now + int64_t{cfg_.reset_silence_ms} * 1000000;
      out.silent = true;
      return true;
    case 0xE7: st.baud = be32(a); return true;
    case 0xE8: d.u32(st.baud); break;
    default: return false;
  }
  out.with(d);
  return true;
}

void Emulator::respond(Sensor& s, uint8_t start, uint8_t c, Answer& ans, int64_t now) {
  Settings& st = s.set;
  if (start == 0xF7) {
    if (ans.ok && ans.has_data) reply(s, ans.data.b, now);
    return;
  }
  // F9: the configured header fields in bit order, then the data.
  if (!ans.ok) ans.data.b.clear();
  uint32_t sum = 0;
  for (uint8_t b : ans.data.b) sum += b;
  Out r;
  const uint32_t h = st.header;
  if (h & 0x01) r.u8(ans.ok ? 0 : 1);
  if (h & 0x02) r.u32(clock_us(s, now));
  if (h & 0x04) r.u8(c);
  if (h & 0x08) r.u8(sum);
  if (h & 0x10) r.u8(0xFE);
  if (h & 0x20) r.u32(s.serial);
  if (h & 0x40) r.u8(static_cast<uint32_t>(ans.data.b.size()));
  r.b.insert(r.b.end(), ans.data.b.begin(), ans.data.b.end());
  if (!r.b.empty()) reply(s, r.b, now);
}

// ---- the thread -------------------------------------------------------------------------------

void Emulator::thread_main() {
  std::vector<pollfd> fds;
  std::vector<Sensor*> who;
  for (;;) {
    int64_t deadline = kNever;
    fds.clear();
    who.clear();
    {
      std::lock_guard<std::mutex> lk(mu_);
      if (!running_) return;
      int64_t now = now_ns();
      fds.push_back({wake_fd_, POLLIN, 0});
      who.push_back(nullptr);
      for (auto& sp : sensors_) {
        Sensor& s = *sp;
        if (!s.plugged) continue;
        emit_due(s, now);
        if (s.streaming) deadline = std::min(deadline, std::max(s.next_packet, s.stall_until));
        if (!s.pending.empty()) deadline = std::min(deadline, s.pending.front().due);
        if (s.next_stall != kNever) deadline = std::min(deadline, s.next_stall);
        short ev = POLLIN;
        if (!s.tx.empty()) ev = static_cast<short>(ev | POLLOUT);
        fds.push_back({s.master, ev, 0});
        who.push_back(&s);
      }
      int64_t wait = deadline == kNever ? 100000000 : deadline - now;
      if (wait < 0) wait = 0;
      if (wait > 100000000) wait = 100000000;
      deadline = wait;
    }
    timespec ts{static_cast<time_t>(deadline / 1000000000),
                static_cast<long>(deadline % 1000000000)};
    int n = ppoll(fds.data(), fds.size(), &ts, nullptr);
    if (n <= 0) continue;
    std::lock_guard<std::mutex> lk(mu_);
    if (fds[0].revents & POLLIN) {
      uint64_t v;
      ssize_t r = ::read(wake_fd_, &v, sizeof v);
      (void)r;
    }
    int64_t now = now_ns();
    for (size_t k = 1; k < fds.size(); ++k) {
      Sensor* s = who[k];
      if (!s->plugged || s->master != fds[k].fd) continue;  // unplugged meanwhile
      if (fds[k].revents & POLLIN) on_input(*s, now);
      if (fds[k].revents & POLLOUT) flush_tx(*s);
    }
  }
}

}  // namespace steadyhand::yost_emu
