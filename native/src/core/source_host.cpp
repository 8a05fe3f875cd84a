#include "core/source_host.hpp"

#include <cstring>

#include "base/clock.hpp"
#include "base/error.hpp"
#include "base/thread_name.hpp"

namespace steadyhand {

SourceHost::SourceHost(const SourceParts& parts, int index, sh_source_id id, const std::string& uri,
                       std::unique_ptr<Driver> driver)
    : parts_(parts), index_(index), id_(id), uri_(uri), driver_(std::move(driver)) {}

SourceHost::~SourceHost() { stop(); }

void SourceHost::declare() { driver_->declare(*this); }

void SourceHost::start() {
  if (thread_.joinable()) return;
  stop_.store(false, std::memory_order_release);
  {
    std::lock_guard<std::mutex> lock(status_mu_);
    state_ = SH_SOURCE_CONNECTING;
  }
  if (driver_->stepped()) return;  // the consumer runs it (step)
  thread_ = std::thread([this] { thread_main(); });
  // Named (before start returns) so that users and tests can tell steadyhand's threads
  // apart: "sh-src<id>".
  std::string name = "sh-src" + std::to_string(id_);
  set_thread_name(thread_, name);
}

void SourceHost::stop() {
  {
    std::lock_guard<std::mutex> lock(wait_mu_);
    stop_.store(true, std::memory_order_release);
  }
  wait_cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  std::lock_guard<std::mutex> lock(status_mu_);
  if (state_ != SH_SOURCE_FINISHED && state_ != SH_SOURCE_FAILED) state_ = SH_SOURCE_STOPPED;
}

void SourceHost::thread_main() {
  try {
    driver_->run(*this);
    end_frame();  // a frame the driver left open
    if (!stop_requested()) {
      std::unique_lock<std::mutex> lock(status_mu_);
      bool done = state_ != SH_SOURCE_FAILED && state_ != SH_SOURCE_FINISHED;
      lock.unlock();
      if (done) set_state(SH_SOURCE_FINISHED, {});
    }
  } catch (const Error& e) {
    set_state(SH_SOURCE_FAILED, e.what());
  } catch (const std::exception& e) {
    set_state(SH_SOURCE_FAILED, std::string("internal error: ") + e.what());
  } catch (...) {
    set_state(SH_SOURCE_FAILED, "internal error: unknown exception");
  }
}

uint32_t SourceHost::step(uint32_t max_samples) {
  {
    std::lock_guard<std::mutex> lock(status_mu_);
    if (state_ == SH_SOURCE_FINISHED || state_ == SH_SOURCE_FAILED) return 0;
  }
  try {
    const uint32_t n = driver_->step(*this, max_samples);
    end_frame();
    return n;
  } catch (const Error& e) {
    set_state(SH_SOURCE_FAILED, e.what());
    throw;
  } catch (const std::exception& e) {
    set_state(SH_SOURCE_FAILED, std::string("internal error: ") + e.what());
    throw Error(SH_ERROR_INTERNAL, std::string("internal error: ") + e.what());
  }
}

bool SourceHost::wait_for_stop(std::chrono::nanoseconds d) {
  std::unique_lock<std::mutex> lock(wait_mu_);
  wait_cv_.wait_for(lock, d, [this] { return stop_.load(std::memory_order_acquire); });
  return stop_.load(std::memory_order_acquire);
}

int SourceHost::add_channel(const ChannelDesc& desc) {
  const size_t n = slot_count_.load(std::memory_order_relaxed);
  int slot = parts_.owner.add_channel(index_, desc);  // throws SH_ERROR_LIMIT when full
  slots_[n].store(slot, std::memory_order_relaxed);
  slot_count_.store(n + 1, std::memory_order_release);
  return static_cast<int>(n);
}

std::vector<int> SourceHost::slots() const {
  std::vector<int> out(slot_count_.load(std::memory_order_acquire));
  for (size_t i = 0; i < out.size(); ++i) out[i] = slots_[i].load(std::memory_order_relaxed);
  return out;
}

int SourceHost::slot_of(int channel) const {
  if (channel < 0 || static_cast<size_t>(channel) >= slot_count_.load(std::memory_order_acquire)) {
    throw Error(SH_ERROR_INTERNAL, "driver used an undeclared channel index");
  }
  return slots_[static_cast<size_t>(channel)].load(std::memory_order_relaxed);
}

void SourceHost::set_channel_serial(int channel, const std::string& serial) {
  parts_.owner.set_channel_serial(slot_of(channel), serial);
}

void SourceHost::count_sample(int64_t t_ns) {
  last_sample_ns_.store(t_ns, std::memory_order_relaxed);
  if (rate_window_count_ == 0) rate_window_start_ns_ = t_ns;
  ++rate_window_count_;
  int64_t span = t_ns - rate_window_start_ns_;
  if (span >= 1'000'000'000) {
    size_t channels = std::max<size_t>(1, slot_count_.load(std::memory_order_relaxed));
    double rate = static_cast<double>(rate_window_count_ - 1) / ns_to_seconds(span) /
                  static_cast<double>(channels);
    rate_hz_.store(rate, std::memory_order_relaxed);
    rate_window_count_ = 1;
    rate_window_start_ns_ = t_ns;
  }
}

void SourceHost::push_imu(int channel, const ImuSample& sample) {
  parts_.pipeline.push_imu(index_, slot_of(channel), sample, counters_,
                           in_frame_ ? frame_.get() : nullptr);
  count_sample(sample.time_ns);
}

void SourceHost::push_position(int channel, const PositionSample& sample) {
  parts_.pipeline.push_position(index_, slot_of(channel), sample,
                                in_frame_ ? frame_.get() : nullptr);
  count_sample(sample.time_ns);
}

void SourceHost::end_frame() {
  if (!in_frame_) return;
  in_frame_ = false;
  parts_.pipeline.end_frame(index_, *frame_);
}

void SourceHost::set_state(sh_source_state state, std::string_view error) {
  sh_source_state previous;
  {
    std::lock_guard<std::mutex> lock(status_mu_);
    previous = state_;
    state_ = state;
    if (!error.empty()) last_error_ = std::string(error);
  }
  if (previous == state) return;
  sh_event e = make_event(SH_EVENT_NONE, monotonic_ns(), SH_HAND_COUNT, id_);
  switch (state) {
    case SH_SOURCE_CONNECTED: e.type = SH_EVENT_SOURCE_CONNECTED; break;
    case SH_SOURCE_DISCONNECTED: e.type = SH_EVENT_SOURCE_DISCONNECTED; break;
    case SH_SOURCE_FINISHED: e.type = SH_EVENT_SOURCE_FINISHED; break;
    case SH_SOURCE_FAILED:
      e.type = SH_EVENT_SOURCE_ERROR;
      e.result = SH_ERROR_DEVICE;
      break;
    default: return;
  }
  parts_.events.push(e);
  if (!error.empty()) log(state == SH_SOURCE_FAILED ? SH_LOG_ERROR : SH_LOG_WARNING, error);
}

void SourceHost::set_identity(std::string_view device, std::string_view firmware) {
  {
    std::lock_guard<std::mutex> lock(status_mu_);
    device_ = std::string(device);
    firmware_ = std::string(firmware);
  }
  parts_.owner.source_changed(*this);
}

void SourceHost::identity(std::string& device, std::string& firmware) const {
  std::lock_guard<std::mutex> lock(status_mu_);
  device = device_;
  firmware = firmware_;
}

void SourceHost::set_channel_mounting(int channel, const double q_xyzw[4]) {
  parts_.calibration.apply_recorded_mounting(slot_of(channel), q_xyzw);
}

void SourceHost::set_heading_alignment(double yaw_rad) {
  parts_.calibration.apply_recorded_heading(yaw_rad);
}

void SourceHost::set_error(std::string_view message, bool count) {
  {
    std::lock_guard<std::mutex> lock(status_mu_);
    last_error_ = std::string(message);
  }
  if (count) counters_.errors.fetch_add(1, std::memory_order_relaxed);
  log(SH_LOG_WARNING, message);
}

void SourceHost::log(sh_log_level level, std::string_view message) {
  if (!parts_.logger.enabled(level)) return;
  parts_.logger.log(level, uri_ + ": " + std::string(message));
}

void SourceHost::set_source_time(int64_t now_ns) {
  parts_.registry.set_source_time(index_, now_ns);
}

namespace {
void copy_string(char* dst, size_t cap, const std::string& src) {
  size_t n = std::min(cap - 1, src.size());
  std::memcpy(dst, src.data(), n);
  dst[n] = '\0';
}
}  // namespace

void SourceHost::fill_status(sh_source_status& s) const {
  s.id = id_;
  {
    std::lock_guard<std::mutex> lock(status_mu_);
    s.state = state_;
    copy_string(s.device, sizeof(s.device), device_);
    copy_string(s.firmware, sizeof(s.firmware), firmware_);
    copy_string(s.last_error, sizeof(s.last_error), last_error_);
  }
  copy_string(s.uri, sizeof(s.uri), uri_);
  s.sample_rate_hz = rate_hz_.load(std::memory_order_relaxed);
  s.packets = counters_.packets.load(std::memory_order_relaxed);
  s.errors = counters_.errors.load(std::memory_order_relaxed);
  s.checksum_errors = counters_.checksum_errors.load(std::memory_order_relaxed);
  s.resyncs = counters_.resyncs.load(std::memory_order_relaxed);
  s.dropped_bytes = counters_.dropped_bytes.load(std::memory_order_relaxed);
  s.dropped_frames = counters_.dropped_frames.load(std::memory_order_relaxed);
  s.malformed_packets = counters_.malformed_packets.load(std::memory_order_relaxed);
  s.reconnects = counters_.reconnects.load(std::memory_order_relaxed);
  s.last_sample_ns = last_sample_ns_.load(std::memory_order_relaxed);
}

}  // namespace steadyhand
