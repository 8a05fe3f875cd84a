// The channel registry: the tracker's channel slots (ids, descriptions, per-channel state),
// the bindings of channels to hand segments, and the sources' indices and clocks, under one
// lock. Reads on the pose path (bindings, snapshots, configs, clocks) are wait-free; what
// changes the registry takes the lock.
#pragma once

#include <array>
#include <atomic>
#include <memory>
#include <mutex>
#include <vector>

#include <Eigen/Geometry>

#include "base/channel_snapshot.hpp"
#include "base/driver.hpp"
#include "base/sample_tap.hpp"
#include "base/seqlock.hpp"
#include "core/channel_latency.hpp"
#include "filter/orientation_filter.hpp"
#include "steadyhand/steadyhand.h"

namespace steadyhand {

/// Per-channel values readers need besides the snapshot; changed by configuration calls.
struct ChannelConfig {
  double mount[4] = {0, 0, 0, 1};         ///< segment -> sensor
  double marker_to_wrist[3] = {0, 0, 0};  ///< position channels, wrist frame
};

struct ChannelSlot {
  std::atomic<bool> in_use{false};
  std::atomic<int> source_index{-1};
  LatestValue<ChannelSnapshot> value;  ///< written by the pipeline, read by anyone
  LatestValue<ChannelConfig> config;   ///< written under the lock, read by anyone
  ChannelLatency latency;              ///< recorded by the pipeline, read by anyone
  // Registry data, under the lock.
  sh_channel_id id = SH_INVALID_ID;
  ChannelDesc desc;
  sh_hand hand = SH_HAND_COUNT;
  sh_segment segment = SH_SEGMENT_NONE;
  // The pipeline's state: only the channel's driver thread touches it, except
  // set_filter_defaults_locked (stopped tracker).
  std::unique_ptr<OrientationFilter> filter, filter_off;
  /// Modes PAPER and IMPROVED alongside, with `filter`'s other parameters (only when the
  /// tracker compares modes, SH_TRACKER_COMPARE_MODES).
  std::unique_ptr<OrientationFilter> filter_compare[2];
  sh_filter_params filter_abi{};  ///< the parameters `filter` was made from (recordings)
  int64_t last_time_ns = 0;
  bool has_last = false;
  ChannelSnapshot snap;
};

class ChannelRegistry {
 public:
  using Lock = std::unique_lock<std::mutex>;

  ChannelRegistry();
  ChannelRegistry(const ChannelRegistry&) = delete;
  ChannelRegistry& operator=(const ChannelRegistry&) = delete;

  /// The registry's lock: every `_locked` function needs it held.
  Lock lock() const { return Lock(mu_); }

  // --- sources ---
  /// A free source index for source `id`; throws Error(SH_ERROR_LIMIT).
  int add_source_locked(sh_source_id id, bool own_clock);
  /// Frees the source's index and its channels' slots (unbinding them).
  void remove_source_locked(int index, const std::vector<int>& slots);
  /// SH_INVALID_ID if no source has that index.
  sh_source_id source_id_locked(int index) const;
  /// The source's clock: its own time if it has one, else the host's (any thread).
  int64_t source_now_ns(int index) const;
  /// The source's clock for a staleness judgement: its own time, or the host's coarse clock
  /// (base/clock.hpp), read at most once per `host_now` (0: not read yet). Any thread.
  int64_t source_now_coarse_ns(int index, int64_t& host_now) const;
  /// True if the source stamps its samples on its own clock, not the host's (any thread).
  bool has_own_clock(int index) const;
  /// The source's driver thread: its clock now.
  void set_source_time(int index, int64_t now_ns);

  // --- channels ---
  /// A new slot for a channel of source `index`, its filters made from the desc's parameters
  /// or `defaults`; throws Error(SH_ERROR_LIMIT) when all are in use. Not bound yet.
  int add_channel_locked(int source_index, const ChannelDesc& desc,
                         const sh_filter_params& defaults);
  /// The slot of a live channel, -1 if none.
  int find_locked(sh_channel_id id) const;
  /// The slot of a live channel; throws Error(SH_ERROR_NOT_FOUND).
  int slot_of_locked(sh_channel_id id) const;
  /// Binds the slot (SH_SEGMENT_NONE unbinds). Returns the slot that lost the binding to it,
  /// or -1. Throws Error(SH_ERROR_INVALID_ARGUMENT) for bindings the channel's kind cannot take.
  int bind_locked(int slot, sh_hand hand, sh_segment segment);
  /// Every IMU channel added from now on also runs modes PAPER and IMPROVED (set before the
  /// first channel, at the tracker's creation).
  void set_compare_modes(bool on) { compare_modes_ = on; }
  bool compare_modes() const { return compare_modes_; }
  /// The new default filter parameters for the IMU channels without parameters of their own.
  void set_filter_defaults_locked(const sh_filter_params& params);

  /// Wait-free: the slot bound to a segment / a hand's wrist position, -1 if none.
  int imu_slot(sh_hand hand, int segment) const {
    return imu_binding_[hand][segment].load(std::memory_order_acquire);
  }
  int position_slot(sh_hand hand) const {
    return position_binding_[hand].load(std::memory_order_acquire);
  }
  ChannelSlot& slot(int i) { return slots_[static_cast<size_t>(i)]; }
  const ChannelSlot& slot(int i) const { return slots_[static_cast<size_t>(i)]; }

  /// Wait-free: a channel's configuration.
  ChannelConfig config(int slot) const;
  void set_mount_locked(int slot, const Eigen::Quaterniond& segment_to_sensor);

  // --- views ---
  std::vector<sh_channel_info> infos_locked() const;  ///< by id
  TapChannel tap_channel_locked(int slot) const;
  TapCalibration tap_calibration_locked(double heading_rad) const;

 private:
  void unbind_locked(int slot);
  /// Filters of the modes PAPER and IMPROVED with `p`'s other parameters.
  static void make_compare_filters(ChannelSlot& s, sh_filter_params p);

  bool compare_modes_ = false;

  struct SourceClock {
    std::atomic<bool> own{false};
    std::atomic<int64_t> now_ns{0};
  };

  mutable std::mutex mu_;
  sh_channel_id next_channel_id_ = 1;
  std::array<ChannelSlot, SH_MAX_CHANNELS> slots_;
  std::array<SourceClock, SH_MAX_SOURCES> clocks_;
  std::array<sh_source_id, SH_MAX_SOURCES> source_ids_{};  ///< SH_INVALID_ID: free index
  /// Bindings read by the pose reads: IMU slot per segment, position slot per hand.
  std::array<std::array<std::atomic<int>, SH_SEGMENT_COUNT>, SH_HAND_COUNT> imu_binding_;
  std::array<std::atomic<int>, SH_HAND_COUNT> position_binding_;
};

}  // namespace steadyhand
