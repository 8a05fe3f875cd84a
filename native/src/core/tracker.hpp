// The tracker: a thin façade over its parts (docs/architecture.md "The core's parts"). It owns
// the sources and their hosts, and hands every call to the part whose job it is:
//   ChannelRegistry  the channel slots, ids, bindings and source clocks, under one lock
//   SamplePipeline   each sample on its driver thread: taps, filters, publishing, flex events
//   PoseReader       the pose store: hands solved on the writer side, wait-free reads
//   Calibration      mountings and the heading alignment, and their file
//   TapSet           the sample taps (the recording is one, attached by the C API)
// The C shims in src/api call it; it never sees C callers directly.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "base/log.hpp"
#include "base/sample_tap.hpp"
#include "core/calibration.hpp"
#include "core/channel_registry.hpp"
#include "core/events.hpp"
#include "core/flex_state.hpp"
#include "core/pose_reader.hpp"
#include "core/sample_pipeline.hpp"
#include "core/source_host.hpp"
#include "core/tap_set.hpp"
#include "core/tracker_config.hpp"
#include "steadyhand/steadyhand.h"

namespace steadyhand {

class Tracker final : private SourceOwner {
 public:
  explicit Tracker(const sh_tracker_desc& desc);
  ~Tracker();
  Tracker(const Tracker&) = delete;
  Tracker& operator=(const Tracker&) = delete;

  // --- sources (one configuring thread at a time) ---
  sh_source_id add_source(const std::string& uri);
  void remove_source(sh_source_id id);
  void start();
  void stop();
  /// Joins every source's thread, running or not (the tracker then counts as stopped).
  void stop_sources();
  bool running() const { return running_.load(std::memory_order_acquire); }
  /// Steps a stepped source (replay speed=step) by up to max_samples samples on the calling
  /// thread; returns how many were pushed (0 once it has finished). Running tracker only.
  uint32_t step_source(sh_source_id id, uint32_t max_samples);
  void source_status(sh_source_id source, sh_source_status& out) const;
  /// The source's index (0 .. SH_MAX_SOURCES-1, what taps see); throws SH_ERROR_NOT_FOUND.
  int source_index(sh_source_id source) const;

  // --- channels, calibration and geometry (one configuring thread at a time) ---
  void bind_channel(sh_channel_id channel, sh_hand hand, sh_segment segment);
  std::vector<sh_channel_info> channels() const;
  void calibrate_flat_hand(sh_hand hand, bool set_heading);
  void align_heading_to_rigid_body(sh_hand hand);
  void reset_calibration(sh_hand hand);
  void set_mounting(sh_channel_id channel, const Eigen::Quaterniond& segment_to_sensor);
  Eigen::Quaterniond mounting(sh_channel_id channel) const;
  void set_heading(double yaw_rad) { calibration_.set_heading(yaw_rad); }
  double heading() const { return calibration_.heading(); }
  void save_calibration(const std::string& path) const { calibration_.save(path); }
  void load_calibration(const std::string& path) { calibration_.load(path); }
  void set_bone_length(sh_hand hand, sh_segment segment, double length_m);
  double bone_length(sh_hand hand, sh_segment segment) const;
  void set_anchor(sh_hand hand, const Eigen::Vector3d& position_in_convention);
  void set_flex_thresholds(double begin_rad, double end_rad) {
    flex_.set_thresholds(begin_rad, end_rad);
  }
  void set_timeouts(double stale_s, double lost_s);
  /// Filter parameters of every IMU channel without recorded ones (stopped tracker only).
  void set_filter_params(const sh_filter_params& params);
  sh_filter_params filter_params() const;

  // --- taps ---
  /// Attaches a tap for the tracker's lifetime or until detached (stopped tracker only:
  /// SH_ERROR_INVALID_STATE). The tap must outlive its attachment.
  void attach_tap(SampleTap& tap);
  void detach_tap(SampleTap& tap);
  /// Calls `begin` with the whole state under the registry lock, so that what it starts is
  /// ordered with channel registration: a tap that activates in it sees every channel's
  /// description before the channel's first sample.
  void describe(const std::function<void(const TapState&)>& begin) const;

  // --- reads (any thread) ---
  void hand_pose(sh_hand hand, sh_hand_pose& out, bool truth = false) const {
    poses_.hand_pose(hand, out, truth);
  }
  void segment_pose(sh_hand hand, sh_segment segment, sh_pose& out, bool truth = false) const {
    poses_.segment_pose(hand, segment, out, truth);
  }
  /// The hand as `mode` sees it (sh_tracker_get_hand_pose_in_mode). Throws
  /// Error(SH_ERROR_INVALID_STATE) for a corrected mode other than the tracker's without
  /// SH_TRACKER_COMPARE_MODES.
  void hand_pose_in_mode(sh_hand hand, sh_filter_mode mode, sh_hand_pose& out) const;
  bool compares_modes() const { return registry_.compare_modes(); }
  void channel_state(sh_channel_id channel, sh_channel_state& out) const;
  /// Throws Error(SH_ERROR_NOT_FOUND).
  void channel_statistics(sh_channel_id channel, sh_channel_statistics& out) const;
  /// SH_INVALID_ID: every channel. Throws Error(SH_ERROR_NOT_FOUND).
  void reset_channel_statistics(sh_channel_id channel);
  bool poll_event(sh_event& out) { return events_.pop(out); }
  /// Any thread: queues an event for poll_event.
  void post_event(const sh_event& event) { events_.push(event); }
  sh_convention convention() const { return convention_; }
  const Logger& logger() const { return logger_; }

 private:
  // SourceOwner
  int add_channel(int source_index, const ChannelDesc& desc) override;
  void set_channel_serial(int slot, const std::string& serial) override;
  void source_changed(const SourceHost& host) override;

  SourceHost* find_source_locked(sh_source_id id) const;
  SourceHost& source_locked(sh_source_id id) const;  ///< throws SH_ERROR_NOT_FOUND
  void describe_channel_locked(int slot) const;
  TapSource tap_source(const SourceHost& host) const;

  const sh_convention convention_;
  Logger logger_;
  EventQueue events_;
  std::atomic<bool> running_{false};
  TapSet taps_;
  ChannelRegistry registry_;
  TrackerConfig config_;
  FlexState flex_;
  PoseReader poses_;
  SamplePipeline pipeline_;
  Calibration calibration_;
  sh_filter_params filter_params_;  ///< the defaults of new IMU channels; registry lock
  /// filter_params_.mode, for the reads (hand_pose_in_mode) without the registry lock.
  std::atomic<int> own_mode_{SH_FILTER_MODE_OFF};
  // Under the registry lock.
  std::vector<std::unique_ptr<SourceHost>> sources_;
  sh_source_id next_source_id_ = 1;
};

}  // namespace steadyhand
