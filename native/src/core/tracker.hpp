// The tracker: sources and their threads, the channel registry, the lock-free pose store,
// calibration, events. The C shims in src/api call it; it never sees C callers directly.
#pragma once

#include <array>
#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "base/driver.hpp"
#include "core/events.hpp"
#include "base/log.hpp"
#include "base/seqlock.hpp"
#include "filter/orientation_filter.hpp"
#include "record/recorder.hpp"
#include "skeleton/flexion.hpp"
#include "skeleton/hand_model.hpp"
#include "steadyhand/steadyhand.h"

namespace steadyhand {

class SourceHost;

/// What a driver thread publishes per channel, per sample. Plain data (seqlock payload).
struct ChannelSnapshot {
  uint32_t flags = 0;  ///< sh_channel_state_flags
  int64_t timestamp_ns = 0;
  uint64_t samples = 0;
  double q[4] = {0, 0, 0, 1};        ///< sensor -> ENU, tracker mode (x y z w)
  double q_off[4] = {0, 0, 0, 1};    ///< sensor -> ENU, mode OFF
  double q_truth[4] = {0, 0, 0, 1};  ///< sensor -> ENU, truth
  double q_truth_seg[4] = {0, 0, 0, 1};  ///< segment -> ENU, truth
  double position[3] = {0, 0, 0};    ///< tracking frame (Y-up): last tracked marker position
  double position_truth[3] = {0, 0, 0};
  double rb_q[4] = {0, 0, 0, 1};     ///< rigid body orientation, tracking frame
  int64_t last_tracked_ns = 0;       ///< position channels: time the marker was last seen
  double prev_position[3] = {0, 0, 0};  ///< the tracked sample before (for time matching)
  int64_t prev_tracked_ns = 0;          ///< its time; 0 = none
  float bias[3] = {0, 0, 0};
  float bias_truth[3] = {0, 0, 0};
  float gyro[3] = {0, 0, 0}, accel[3] = {0, 0, 0}, mag[3] = {0, 0, 0};
  float alpha = 0, corr_a = 0, corr_m = 0;
};

/// Per-channel values readers need besides the snapshot; changed by configuration calls.
struct ChannelConfig {
  double mount[4] = {0, 0, 0, 1};         ///< segment -> sensor
  double marker_to_wrist[3] = {0, 0, 0};  ///< position channels, wrist frame
};

struct HandConfig {
  double bone_length_m[SH_SEGMENT_COUNT] = {};
  double anchor_yup[3] = {0, 0, 0};
};

struct GlobalConfig {
  double heading_rad = 0;  ///< IMU earth frame -> tracking frame, about up
  int64_t stale_ns = 250'000'000;
  int64_t lost_ns = 2'000'000'000;
};

class Tracker {
 public:
  explicit Tracker(const sh_tracker_desc& desc);
  ~Tracker();
  Tracker(const Tracker&) = delete;
  Tracker& operator=(const Tracker&) = delete;

  // --- configuration (one configuring thread at a time) ---
  sh_source_id add_source(const std::string& uri);
  void remove_source(sh_source_id id);
  void start();
  void stop();
  bool running() const { return running_.load(std::memory_order_acquire); }
  /// Steps a stepped source (replay speed=step) by up to max_samples samples on the calling
  /// thread; returns how many were pushed (0 once it has finished). Running tracker only.
  uint32_t step_source(sh_source_id id, uint32_t max_samples);
  void bind_channel(sh_channel_id channel, sh_hand hand, sh_segment segment);
  void calibrate_flat_hand(sh_hand hand, bool set_heading);
  void align_heading_to_rigid_body(sh_hand hand);
  void reset_calibration(sh_hand hand);
  void set_mounting(sh_channel_id channel, const Eigen::Quaterniond& segment_to_sensor);
  Eigen::Quaterniond mounting(sh_channel_id channel) const;
  void set_heading(double yaw_rad);
  double heading() const;
  void save_calibration(const std::string& path) const;
  void load_calibration(const std::string& path);
  void set_bone_length(sh_hand hand, sh_segment segment, double length_m);
  double bone_length(sh_hand hand, sh_segment segment) const;
  void set_anchor(sh_hand hand, const Eigen::Vector3d& position_in_convention);
  void set_flex_thresholds(double begin_rad, double end_rad);
  void set_timeouts(double stale_s, double lost_s);
  /// Filter parameters of every IMU channel without recorded ones (stopped tracker only).
  void set_filter_params(const sh_filter_params& params);
  sh_filter_params filter_params() const;

  // --- recording (core/tracker_record.cpp; docs/recording.md) ---
  void start_recording(const std::string& path, const std::string& metadata_json);
  void stop_recording();
  void recording_status(sh_recording_status& out) const { recorder_.status(out); }
  uint64_t recorded_samples(sh_source_id source) const;

  // --- reads (any thread) ---
  /// Wait-free and cannot fail: a channel whose snapshot is still being rewritten after the
  /// seqlock's bounded retries counts as no data for this read.
  void hand_pose(sh_hand hand, sh_hand_pose& out, bool truth = false) const;
  void segment_pose(sh_hand hand, sh_segment segment, sh_pose& out, bool truth = false) const;
  void channel_state(sh_channel_id channel, sh_channel_state& out) const;
  std::vector<sh_channel_info> channels() const;
  void source_status(sh_source_id source, sh_source_status& out) const;
  bool poll_event(sh_event& out) { return events_.pop(out); }
  sh_convention convention() const { return convention_; }
  const Logger& logger() const { return logger_; }

  // --- used by SourceHost (driver threads) ---
  int register_channel(int source_index, const ChannelDesc& desc);  ///< -> slot index
  void set_channel_serial(int slot, const std::string& serial);
  void publish_imu(int slot, const ImuSample& sample, SourceCounters& counters);
  void publish_position(int slot, const PositionSample& sample);
  void emit(sh_event event) { events_.push(event); }
  int64_t source_now_ns(int source_index) const;

  /// Test hook: called on the driver thread after every published IMU or position sample,
  /// with the channel id and the snapshot just published. Set it while stopped.
  using SampleObserver = std::function<void(sh_channel_id, const ChannelSnapshot&)>;
  void set_sample_observer(SampleObserver fn) { observer_ = std::move(fn); }

  // --- recording hooks (driver threads and configuration calls) ---
  void record_imu(int source_index, int slot, const ImuSample& sample);
  void record_position(int source_index, int slot, const PositionSample& sample);
  void record_source(const SourceHost& host);  ///< no lock needed
  /// Replay: a recorded mounting / heading change, applied from the replay thread.
  void apply_recorded_mounting(int slot, const double q_xyzw[4]);
  void apply_recorded_heading(double yaw_rad);

 private:
  struct ChannelSlot {
    std::atomic<bool> in_use{false};
    std::atomic<int> source_index{-1};
    LatestValue<ChannelSnapshot> value;
    LatestValue<ChannelConfig> config;
    // Registry data, under registry_mu_.
    sh_channel_id id = SH_INVALID_ID;
    ChannelDesc desc;
    sh_hand hand = SH_HAND_COUNT;
    sh_segment segment = SH_SEGMENT_NONE;
    // Driver-thread state.
    std::unique_ptr<OrientationFilter> filter, filter_off;
    sh_filter_params filter_abi{};  ///< the parameters `filter` was made from (recordings)
    int64_t last_time_ns = 0;
    bool has_last = false;
    ChannelSnapshot snap;
  };
  struct SourceClock {
    std::atomic<bool> own{false};
    std::atomic<int64_t> now_ns{0};
  };
  friend class SourceHost;

  int find_slot(sh_channel_id id) const;  ///< under registry_mu_; -1 if none
  SourceHost* find_source(sh_source_id id) const;
  void build_input(sh_hand hand, skeleton::HandInput& in, bool truth) const;
  void update_flexion(sh_hand hand, int64_t t_ns);
  void emit_calibration_done(sh_hand hand);
  void apply_pending_calibration(int slot);
  void unbind_slot_locked(int slot);
  // Recording (core/tracker_record.cpp).
  std::string session_json() const;
  std::string channel_json_locked(int slot) const;
  std::string source_json_locked(const SourceHost& host) const;
  std::string calibration_json_locked() const;
  void record_channel_locked(int slot);  ///< registry_mu_ held
  void record_calibration();             ///< takes registry_mu_
  void record_calibration_locked();      ///< registry_mu_ held

  const sh_convention convention_;
  sh_filter_params filter_params_;  // configuration; read under registry_mu_
  Logger logger_;
  EventQueue events_;
  std::atomic<bool> running_{false};

  mutable std::mutex registry_mu_;  // sources_, slot registry data, bindings writes
  std::vector<std::unique_ptr<SourceHost>> sources_;
  sh_source_id next_source_id_ = 1;
  sh_channel_id next_channel_id_ = 1;
  std::array<ChannelSlot, SH_MAX_CHANNELS> slots_;
  std::array<SourceClock, SH_MAX_SOURCES> clocks_;
  std::array<bool, SH_MAX_SOURCES> clock_used_{};
  /// Bindings read by the pose reads: IMU slot per segment, position slot per hand.
  std::array<std::array<std::atomic<int>, SH_SEGMENT_COUNT>, SH_HAND_COUNT> imu_binding_;
  std::array<std::atomic<int>, SH_HAND_COUNT> position_binding_;
  std::array<LatestValue<HandConfig>, SH_HAND_COUNT> hand_config_;
  LatestValue<GlobalConfig> global_;
  std::map<std::string, Eigen::Quaterniond> pending_mounts_;  // serial -> mount (loaded)

  std::mutex flex_mu_;
  std::array<skeleton::FlexDetector, SH_HAND_COUNT> flex_;
  std::atomic<double> flex_begin_rad_{1.0}, flex_end_rad_{0.7};
  std::array<std::atomic<bool>, SH_HAND_COUNT> flexed_{};

  std::mutex global_mu_;  // serialises writers of global_ (configuration and replay threads)
  SampleObserver observer_;
  record::Recorder recorder_;
};

}  // namespace steadyhand
