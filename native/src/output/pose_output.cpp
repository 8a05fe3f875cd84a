#include "output/pose_output.hpp"

#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "base/clock.hpp"
#include "base/error.hpp"
#include "base/thread_name.hpp"

namespace steadyhand::output {
namespace {

int64_t unix_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

template <size_t N>
void copy_string(char (&dst)[N], const std::string& src) {
  size_t n = src.size() < N - 1 ? src.size() : N - 1;
  std::memcpy(dst, src.data(), n);
  dst[n] = '\0';
}

}  // namespace

PoseOutput::PoseOutput(sh_output_id id, OutputConfig config, sh_convention convention,
                       HandReader read, const Logger& logger)
    : id_(id),
      config_(std::move(config)),
      convention_(convention),
      read_(std::move(read)),
      logger_(logger),
      encoder_(config_) {
  try {
    socket_.open();
  } catch (const std::runtime_error& e) {
    throw Error(SH_ERROR_DEVICE, "output '" + config_.uri + "': " + e.what());
  }
  frame_.convention = convention_;
  start_mono_ns_ = monotonic_ns();
  start_unix_ns_ = unix_now_ns();
  thread_ = std::thread([this] { run(); });
  // Every thread of the library is named "sh-..." (tests count them; debuggers show them).
  set_thread_name(thread_, "sh-output-" + std::to_string(id_));
}

PoseOutput::~PoseOutput() {
  {
    std::lock_guard<std::mutex> lock(stop_mu_);
    stop_ = true;
  }
  stop_cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void PoseOutput::run() {
  const double period_ns = 1e9 / config_.rate_hz;
  uint64_t n = 0;
  std::unique_lock<std::mutex> lock(stop_mu_);
  while (!stop_) {
    const int64_t due = start_mono_ns_ + static_cast<int64_t>(std::llround(double(n) * period_ns));
    const int64_t wait_ns = due - monotonic_ns();
    if (wait_ns > 0 &&
        stop_cv_.wait_for(lock, std::chrono::nanoseconds(wait_ns), [this] { return stop_; })) {
      break;
    }
    if (stop_) break;
    lock.unlock();
    const int64_t now = monotonic_ns();
    // Woken a whole period late or more: skip to the current tick rather than burst.
    const auto current = static_cast<uint64_t>(double(now - start_mono_ns_) / period_ns);
    if (current > n) {
      missed_ticks_.fetch_add(current - n, std::memory_order_relaxed);
      n = current;
    }
    tick(n);
    ++n;
    lock.lock();
  }
}

void PoseOutput::tick(uint64_t n) {
  const double period_s = 1.0 / config_.rate_hz;
  const int64_t offset_ns = static_cast<int64_t>(std::llround(double(n) * period_s * 1e9));
  frame_.timetag = osc::timetag_from_unix_ns(start_unix_ns_ + offset_ns);
  frame_.elapsed_s = double(n) * period_s;
  for (int h = 0; h < SH_HAND_COUNT; ++h) {
    if (config_.hands[h]) read_(static_cast<sh_hand>(h), frame_.hands[h]);
  }
  const int count = encoder_.encode(frame_, packets_);
  const net::Endpoint to{config_.addr_be, config_.port};
  for (int i = 0; i < count; ++i) {
    const osc::Writer& p = packets_[i];
    int err = 0;
    if (socket_.send_to(to, p.data(), p.size(), &err)) {
      messages_.fetch_add(p.messages(), std::memory_order_relaxed);
      datagrams_.fetch_add(1, std::memory_order_relaxed);
      bytes_.fetch_add(p.size(), std::memory_order_relaxed);
      last_send_ns_.store(monotonic_ns(), std::memory_order_relaxed);
    } else {
      send_errors_.fetch_add(1, std::memory_order_relaxed);
      record_error("sending " + std::to_string(p.size()) + " bytes to " + to.to_string() +
                   " failed: " + net::error_text(err));
    }
  }
  ticks_.fetch_add(1, std::memory_order_relaxed);
}

void PoseOutput::record_error(const std::string& message) {
  bool first;
  {
    std::lock_guard<std::mutex> lock(error_mu_);
    first = last_error_ != message;
    last_error_ = message;
    last_result_ = SH_ERROR_DEVICE;
  }
  // Logged when it changes, not on every tick of a streak.
  if (first) logger_.log(SH_LOG_WARNING, "output " + std::to_string(id_) + ": " + message);
}

void PoseOutput::status(sh_output_status& out) const {
  out.id = id_;
  out.rate_hz = config_.rate_hz;
  out.ticks = ticks_.load(std::memory_order_relaxed);
  out.missed_ticks = missed_ticks_.load(std::memory_order_relaxed);
  out.messages = messages_.load(std::memory_order_relaxed);
  out.datagrams = datagrams_.load(std::memory_order_relaxed);
  out.bytes = bytes_.load(std::memory_order_relaxed);
  out.send_errors = send_errors_.load(std::memory_order_relaxed);
  out.started_ns = start_mono_ns_;
  out.last_send_ns = last_send_ns_.load(std::memory_order_relaxed);
  copy_string(out.uri, config_.uri);
  std::lock_guard<std::mutex> lock(error_mu_);
  out.last_result = last_result_;
  copy_string(out.last_error, last_error_);
}

}  // namespace steadyhand::output
