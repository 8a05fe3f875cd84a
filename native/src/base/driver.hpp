// The internal driver interface. A driver turns one source (device, socket, file, simulator)
// into samples on one or more channels. The core owns the thread that runs it, filters IMU
// samples, publishes the results to the pose store, keeps the status and the events.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include <Eigen/Geometry>

#include "base/uri.hpp"
#include "steadyhand/steadyhand.h"

namespace steadyhand {

/// One IMU sample in a right-handed sensor frame, in ABI units (DESIGN.md §4).
struct ImuSample {
  int64_t time_ns = 0;         ///< sample time on the source's clock
  int64_t device_time_ns = 0;  ///< the device's own time stamp, if it has one (else 0)
  /// Host monotonic time at which the driver's read() returned the sample's bytes (0: not
  /// known; the pipeline then measures from its own entry).
  int64_t arrival_ns = 0;
  /// The device's own sample number, if it numbers its samples (from 1; else 0): a skipped
  /// number counts as a sequence gap.
  uint64_t device_sequence = 0;
  Eigen::Vector3f gyro_rad_s = Eigen::Vector3f::Zero();
  Eigen::Vector3f accel_m_s2 = Eigen::Vector3f::Zero();  ///< specific force (+g up at rest)
  Eigen::Vector3f mag_uT = Eigen::Vector3f::Zero();
  bool has_mag = true;
  // Ground truth, simulator only.
  bool has_truth = false;
  Eigen::Quaternionf truth = Eigen::Quaternionf::Identity();          ///< sensor -> ENU
  Eigen::Quaternionf truth_segment = Eigen::Quaternionf::Identity();  ///< segment -> ENU
  Eigen::Vector3f bias_truth_rad_s = Eigen::Vector3f::Zero();
};

/// One optical frame for a position or rigid-body channel, in the tracking frame
/// (right-handed, Y up, metres, as Motive streams).
struct PositionSample {
  int64_t time_ns = 0;
  int64_t device_time_ns = 0;    ///< the server's own frame time stamp, if known (else 0)
  int64_t arrival_ns = 0;        ///< as ImuSample::arrival_ns
  uint64_t device_sequence = 0;  ///< the server's frame number (from 1; else 0)
  bool tracked = true;           ///< false: occluded in this frame (the value is not used)
  Eigen::Vector3f position_m = Eigen::Vector3f::Zero();
  bool has_orientation = false;
  Eigen::Quaternionf orientation = Eigen::Quaternionf::Identity();
  bool has_truth = false;
  Eigen::Vector3f position_truth_m = Eigen::Vector3f::Zero();
};

struct ChannelDesc {
  sh_channel_kind kind = SH_CHANNEL_IMU;
  std::string name;              ///< "imu0", a rigid body's name
  std::string serial;            ///< calibration key, "" if unknown
  sh_hand hand = SH_HAND_COUNT;  ///< default binding (SH_HAND_COUNT = none)
  sh_segment segment = SH_SEGMENT_NONE;
  /// Position channels: the wrist joint relative to the marker, in the wrist (palm) segment
  /// frame, metres. The core applies it with the hand's current orientation.
  Eigen::Vector3f marker_to_wrist_m = Eigen::Vector3f::Zero();
  /// Replay: the recorded filter parameters of this IMU channel (else the tracker's).
  bool has_filter_params = false;
  sh_filter_params filter_params{};
  /// Replay: the recorded mounting (segment -> sensor, x y z w), applied at registration.
  bool has_mounting = false;
  double mounting_xyzw[4] = {0, 0, 0, 1};
};

/// Counters a driver increments; the core copies them into sh_source_status.
struct SourceCounters {
  std::atomic<uint64_t> packets{0};
  std::atomic<uint64_t> errors{0};
  std::atomic<uint64_t> checksum_errors{0};
  std::atomic<uint64_t> resyncs{0};
  std::atomic<uint64_t> dropped_bytes{0};
  std::atomic<uint64_t> dropped_frames{0};
  std::atomic<uint64_t> malformed_packets{0};
  std::atomic<uint64_t> reconnects{0};
};

/// What the core offers a driver. Every call is made from the driver's own thread (or from
/// the configuring thread in Driver::declare).
class SourceContext {
 public:
  virtual ~SourceContext() = default;
  /// Declares a channel; returns its index within this source (0, 1, ...).
  /// Throws Error(SH_ERROR_LIMIT) when the tracker is full.
  virtual int add_channel(const ChannelDesc& desc) = 0;
  /// Updates a channel's serial number (known after the device is identified).
  virtual void set_channel_serial(int channel, const std::string& serial) = 0;
  virtual void push_imu(int channel, const ImuSample& sample) = 0;
  virtual void push_position(int channel, const PositionSample& sample) = 0;
  /// The samples pushed from begin_frame to end_frame are one frame of the device (its
  /// channels at one instant): each is published as it comes, the hands they drive are solved
  /// once, at end_frame, instead of after every sample. Without them, every sample is solved.
  virtual void begin_frame() {}
  virtual void end_frame() {}
  /// State changes emit the matching events (connected, disconnected, finished, error).
  virtual void set_state(sh_source_state state, std::string_view error = {}) = 0;
  virtual void set_identity(std::string_view device, std::string_view firmware) = 0;
  /// Records the last error text (and counts it in `errors` if count is true).
  virtual void set_error(std::string_view message, bool count) = 0;
  virtual SourceCounters& counters() = 0;
  virtual void log(sh_log_level level, std::string_view message) = 0;
  /// True once the core wants the driver to return from run().
  virtual bool stop_requested() const = 0;
  /// Sleeps up to `d`, waking early on stop; returns stop_requested().
  virtual bool wait_for_stop(std::chrono::nanoseconds d) = 0;
  /// Sources with their own time (faster-than-real-time simulation, replay) publish their
  /// current time here; staleness of their channels is judged on it.
  virtual void set_source_time(int64_t now_ns) = 0;
  /// Replay: applies recorded calibration changes (mounting of one of this source's
  /// channels, x y z w; the tracker's heading alignment).
  virtual void set_channel_mounting(int channel, const double segment_to_sensor_xyzw[4]) {
    (void)channel;
    (void)segment_to_sensor_xyzw;
  }
  virtual void set_heading_alignment(double yaw_rad) { (void)yaw_rad; }
};

/// The wait between reconnect attempts: starts at initial_s and doubles after every failed
/// attempt up to max_s; reset() after a success (the one back-off of every driver).
class ReconnectBackoff {
 public:
  ReconnectBackoff(double initial_s, double max_s)
      : initial_s_(initial_s), max_s_(max_s), delay_s_(initial_s) {}
  double delay_s() const { return delay_s_; }
  void reset() { delay_s_ = initial_s_; }
  /// Waits the current delay, then doubles it. Returns true if a stop was requested meanwhile.
  bool wait(SourceContext& ctx) {
    bool stop = ctx.wait_for_stop(std::chrono::nanoseconds(static_cast<int64_t>(delay_s_ * 1e9)));
    delay_s_ = std::min(delay_s_ * 2.0, max_s_);
    return stop;
  }

 private:
  double initial_s_, max_s_, delay_s_;
};

class Driver {
 public:
  virtual ~Driver() = default;
  /// Called once when the source is added (configuring thread): declare channels known
  /// up front. Must not open devices.
  virtual void declare(SourceContext& ctx) { (void)ctx; }
  /// The driver thread's body: open, stream, reconnect... Returns when ctx.stop_requested()
  /// (check it at least every 100 ms; never block longer) or when a finite source ends.
  /// Exceptions are caught by the core and reported as SH_SOURCE_FAILED.
  virtual void run(SourceContext& ctx) = 0;
  /// True if the driver calls set_source_time (its clock is not the host monotonic clock).
  virtual bool has_own_clock() const { return false; }

  /// A stepped source (replay with speed=step): the core starts no thread for it; the
  /// consumer advances it with Tracker::step_source, which calls step() on its own thread.
  virtual bool stepped() const { return false; }
  /// Stepped sources only: pushes up to `max_samples` samples (and the records between them),
  /// then returns how many it pushed; fewer than asked only at the source's end. The first
  /// call opens the source. Exceptions as for run().
  virtual uint32_t step(SourceContext& ctx, uint32_t max_samples) {
    (void)ctx;
    (void)max_samples;
    return 0;
  }
};

/// Creates the driver for a parsed URI. Validates every option (UriOptions::finish) and
/// throws Error(SH_ERROR_URI) / Error(SH_ERROR_UNSUPPORTED) naming the problem.
using DriverFactory = std::unique_ptr<Driver> (*)(const Uri& uri);

}  // namespace steadyhand
