// One source: its driver, its thread and its status. Implements the SourceContext drivers
// see: samples go to the pipeline, the source's clock to the registry, recorded calibration to
// the calibration, channels and identity to the owning tracker (SourceOwner). Created by
// Tracker::add_source; the thread runs between start() and stop().
#pragma once

#include <array>
#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "base/driver.hpp"
#include "base/log.hpp"
#include "core/calibration.hpp"
#include "core/channel_registry.hpp"
#include "core/events.hpp"
#include "core/sample_pipeline.hpp"

namespace steadyhand {

class SourceHost;

/// What a source asks of the tracker that owns it.
class SourceOwner {
 public:
  /// A new channel of the source with that index (registered, bound, described); its slot.
  virtual int add_channel(int source_index, const ChannelDesc& desc) = 0;
  virtual void set_channel_serial(int slot, const std::string& serial) = 0;
  /// The source's identity changed (the taps are told).
  virtual void source_changed(const SourceHost& host) = 0;

 protected:
  ~SourceOwner() = default;
};

/// The parts of the tracker a source feeds.
struct SourceParts {
  SourceOwner& owner;
  ChannelRegistry& registry;
  SamplePipeline& pipeline;
  Calibration& calibration;
  EventQueue& events;
  const Logger& logger;
};

class SourceHost final : public SourceContext {
 public:
  SourceHost(const SourceParts& parts, int index, sh_source_id id, const std::string& uri,
             std::unique_ptr<Driver> driver);
  ~SourceHost() override;

  sh_source_id id() const { return id_; }
  int index() const { return index_; }
  const std::string& uri() const { return uri_; }
  /// Slot indices of this source's channels, in the driver's channel order (any thread).
  std::vector<int> slots() const;

  void declare();
  void start();  ///< starts the driver's thread (none for a stepped source)
  void stop();   ///< joins the thread; idempotent
  bool stepped() const { return driver_->stepped(); }
  /// A stepped source, started: pushes up to max_samples samples on the calling thread
  /// (Driver::step); returns how many. A driver failure sets SH_SOURCE_FAILED and rethrows.
  uint32_t step(uint32_t max_samples);
  void fill_status(sh_source_status& out) const;

  // SourceContext
  int add_channel(const ChannelDesc& desc) override;
  void set_channel_serial(int channel, const std::string& serial) override;
  void push_imu(int channel, const ImuSample& sample) override;
  void push_position(int channel, const PositionSample& sample) override;
  void begin_frame() override { in_frame_ = true; }
  void end_frame() override;
  void set_state(sh_source_state state, std::string_view error) override;
  void set_identity(std::string_view device, std::string_view firmware) override;
  void set_error(std::string_view message, bool count) override;
  SourceCounters& counters() override { return counters_; }
  void log(sh_log_level level, std::string_view message) override;
  bool stop_requested() const override { return stop_.load(std::memory_order_acquire); }
  bool wait_for_stop(std::chrono::nanoseconds d) override;
  void set_source_time(int64_t now_ns) override;
  void set_channel_mounting(int channel, const double segment_to_sensor_xyzw[4]) override;
  void set_heading_alignment(double yaw_rad) override;

  bool has_own_clock() const { return driver_->has_own_clock(); }
  void identity(std::string& device, std::string& firmware) const;

 private:
  void thread_main();
  void count_sample(int64_t t_ns);
  int slot_of(int channel) const;

  SourceParts parts_;
  const int index_;
  const sh_source_id id_;
  const std::string uri_;
  std::unique_ptr<Driver> driver_;
  // Channel index -> registry slot: appended by the one thread that declares channels (declare,
  // then the driver thread), read wait-free on every sample.
  std::array<std::atomic<int>, SH_MAX_CHANNELS> slots_{};
  std::atomic<size_t> slot_count_{0};
  // The driver thread's open frame (begin_frame .. end_frame).
  bool in_frame_ = false;
  std::unique_ptr<SamplePipeline::Frame> frame_ = std::make_unique<SamplePipeline::Frame>();

  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::mutex wait_mu_;
  std::condition_variable wait_cv_;

  SourceCounters counters_;
  mutable std::mutex status_mu_;
  sh_source_state state_ = SH_SOURCE_STOPPED;
  std::string device_, firmware_, last_error_;
  // Rate over the last second of sample time (driver thread writes, readers load).
  std::atomic<double> rate_hz_{0};
  std::atomic<int64_t> last_sample_ns_{0};
  int64_t rate_window_start_ns_ = 0;
  uint64_t rate_window_count_ = 0;
};

}  // namespace steadyhand
