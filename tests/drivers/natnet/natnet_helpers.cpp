#include "drivers/natnet/natnet_helpers.hpp"

#include <time.h>
#include <cstdio>
#include <cstdlib>

#include <gtest/gtest.h>

namespace natnet_test {

namespace {
int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}
}  // namespace

int RecordingContext::add_channel(const steadyhand::ChannelDesc& desc) {
  std::lock_guard<std::mutex> lock(mu_);
  channels_.push_back(desc);
  return static_cast<int>(channels_.size() - 1);
}

void RecordingContext::push_position(int channel, const steadyhand::PositionSample& sample) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    samples_.push_back(Sample{channel, sample, now_ns()});
  }
  cv_.notify_all();
}

void RecordingContext::set_state(sh_source_state state, std::string_view error) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    state_ = state;
    states_.push_back(state);
    if (!error.empty()) last_error_ = std::string(error);
  }
  if (verbose)
    std::printf("[ctx] state %d %.*s\n", static_cast<int>(state), static_cast<int>(error.size()),
                error.data());
  cv_.notify_all();
}

void RecordingContext::set_identity(std::string_view device, std::string_view firmware) {
  std::lock_guard<std::mutex> lock(mu_);
  device_ = std::string(device);
  firmware_ = std::string(firmware);
}

void RecordingContext::set_error(std::string_view message, bool count) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    last_error_ = std::string(message);
  }
  if (count) counters_.errors.fetch_add(1);
  cv_.notify_all();
}

void RecordingContext::log(sh_log_level level, std::string_view message) {
  if (verbose || level >= SH_LOG_ERROR) {
    std::printf("[log %d] %.*s\n", static_cast<int>(level), static_cast<int>(message.size()),
                message.data());
  }
}

bool RecordingContext::wait_for_stop(std::chrono::nanoseconds d) {
  std::unique_lock<std::mutex> lock(mu_);
  cv_.wait_for(lock, d, [this] { return stop_.load(); });
  return stop_.load();
}

void RecordingContext::request_stop() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
}

bool RecordingContext::wait_until(const std::function<bool()>& pred, double timeout_s) {
  const int64_t end = now_ns() + static_cast<int64_t>(timeout_s * 1e9);
  while (!pred()) {
    if (now_ns() >= end) return false;
    std::unique_lock<std::mutex> lock(mu_);
    cv_.wait_for(lock, std::chrono::milliseconds(20));
  }
  return true;
}

std::vector<RecordingContext::Sample> RecordingContext::samples() const {
  std::lock_guard<std::mutex> lock(mu_);
  return samples_;
}
size_t RecordingContext::sample_count() const {
  std::lock_guard<std::mutex> lock(mu_);
  return samples_.size();
}
sh_source_state RecordingContext::state() const {
  std::lock_guard<std::mutex> lock(mu_);
  return state_;
}
std::vector<sh_source_state> RecordingContext::states() const {
  std::lock_guard<std::mutex> lock(mu_);
  return states_;
}
std::string RecordingContext::device() const {
  std::lock_guard<std::mutex> lock(mu_);
  return device_;
}
std::string RecordingContext::firmware() const {
  std::lock_guard<std::mutex> lock(mu_);
  return firmware_;
}
std::string RecordingContext::last_error() const {
  std::lock_guard<std::mutex> lock(mu_);
  return last_error_;
}
std::vector<steadyhand::ChannelDesc> RecordingContext::channels() const {
  std::lock_guard<std::mutex> lock(mu_);
  return channels_;
}
void RecordingContext::clear_samples() {
  std::lock_guard<std::mutex> lock(mu_);
  samples_.clear();
}

}  // namespace natnet_test
