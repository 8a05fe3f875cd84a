// Helpers shared by the NatNet tests: golden files and a recording SourceContext.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "base/driver.hpp"
#include "drivers/natnet/natnet_golden.hpp"

namespace natnet_test {

/// A SourceContext that records everything a driver reports. Thread safe.
class RecordingContext : public steadyhand::SourceContext {
 public:
  struct Sample {
    int channel;
    steadyhand::PositionSample s;
    int64_t pushed_ns;
  };

  int add_channel(const steadyhand::ChannelDesc& desc) override;
  void set_channel_serial(int, const std::string&) override {}
  void push_imu(int, const steadyhand::ImuSample&) override {}
  void push_position(int channel, const steadyhand::PositionSample& sample) override;
  void set_state(sh_source_state state, std::string_view error) override;
  void set_identity(std::string_view device, std::string_view firmware) override;
  void set_error(std::string_view message, bool count) override;
  steadyhand::SourceCounters& counters() override { return counters_; }
  void log(sh_log_level level, std::string_view message) override;
  bool stop_requested() const override { return stop_.load(); }
  bool wait_for_stop(std::chrono::nanoseconds d) override;
  void set_source_time(int64_t) override {}

  void request_stop();
  /// Waits until pred() holds (checked on every report) or the timeout passes.
  bool wait_until(const std::function<bool()>& pred, double timeout_s);

  // Snapshots.
  std::vector<Sample> samples() const;
  size_t sample_count() const;
  sh_source_state state() const;
  std::vector<sh_source_state> states() const;
  std::string device() const;
  std::string firmware() const;
  std::string last_error() const;
  std::vector<steadyhand::ChannelDesc> channels() const;
  void clear_samples();
  bool verbose = false;

 private:
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::atomic<bool> stop_{false};
  steadyhand::SourceCounters counters_;
  std::vector<steadyhand::ChannelDesc> channels_;
  std::vector<Sample> samples_;
  std::vector<sh_source_state> states_;
  sh_source_state state_ = SH_SOURCE_STOPPED;
  std::string device_, firmware_, last_error_;
};

}  // namespace natnet_test
