// The pose store. The writer side (refresh, after every new input and every change of what a
// pose depends on) gathers a hand's skeleton input from its bound channels (orientations
// through their mountings and the heading alignment, the optical wrist position matched to the
// palm sample's time), solves it once and publishes the hand. The reads copy that snapshot and
// judge its staleness on their own clock; a channel's state is read from its own snapshot.
// Every read is wait-free and may run on any thread, as often as a frame loop likes.
#pragma once

#include <array>
#include <mutex>

#include "base/seqlock.hpp"
#include "core/channel_latency.hpp"
#include "core/channel_registry.hpp"
#include "core/flex_state.hpp"
#include "core/hand_snapshot.hpp"
#include "core/tracker_config.hpp"
#include "skeleton/hand_model.hpp"
#include "steadyhand/steadyhand.h"

namespace steadyhand {

/// Which orientation of each IMU channel a solve reads.
enum class PoseSource {
  Filtered,  ///< the channel's own filter (the tracker's mode)
  Truth,     ///< the simulator's ground truth
  Off,       ///< mode OFF, run alongside
  Paper,     ///< mode PAPER, run alongside (SH_TRACKER_COMPARE_MODES)
  Improved,  ///< mode IMPROVED, run alongside (SH_TRACKER_COMPARE_MODES)
};

class PoseReader {
 public:
  /// Publishes both hands as they are now (no channel bound: no data).
  PoseReader(const ChannelRegistry& registry, const TrackerConfig& config, const FlexState& flex,
             sh_convention convention);

  /// The writer side: solves the hand from its channels' latest snapshots and publishes it.
  /// Any thread; writers of one hand are serialised, and each solves from inputs at least as
  /// new as the one before it. Returns the index flexion of the solve (rad).
  /// `times` (may be null) gains the time spent solving and publishing.
  double refresh(sh_hand hand, SampleTimes* times = nullptr);
  void refresh_all() {
    refresh(SH_HAND_LEFT);
    refresh(SH_HAND_RIGHT);
  }

  /// Cannot fail: a copy of the last solve (all segments from one solve), STALE and
  /// POSITION_TRACKED judged now on each input's source clock. A snapshot still being rewritten
  /// after the seqlock's bounded retries reads as no data. `truth`: the simulator's ground
  /// truth instead, solved by the read from the channels' truths (diagnostics, not a copy).
  void hand_pose(sh_hand hand, sh_hand_pose& out, bool truth = false) const;
  void segment_pose(sh_hand hand, sh_segment segment, sh_pose& out, bool truth = false) const;
  /// The hand solved now from the channels' orientations of `source` (not Truth), judged like
  /// hand_pose (STALE, position lost; the flex state is the tracker's). Not wait-free: a solve.
  void hand_pose_from(sh_hand hand, PoseSource source, sh_hand_pose& out) const;
  /// `slot` holds channel `channel` of kind `kind` (read under the registry's lock by the
  /// caller). Throws Error(SH_ERROR_INTERNAL) if the snapshot stays busy.
  void channel_state(int slot, sh_channel_id channel, sh_channel_kind kind,
                     sh_channel_state& out) const;
  sh_convention convention() const { return convention_; }

 private:
  /// `times`: a measured solve (no input stale, the position tracked), the inputs' sources and
  /// times recorded there; null: the truth solve.
  void build_input(sh_hand hand, skeleton::HandInput& in, HandSnapshot* times,
                   PoseSource source) const;
  /// Solves the hand from `source` into a snapshot (times and staleness inputs recorded).
  void solve(sh_hand hand, PoseSource source, HandSnapshot& snap) const;
  /// The snapshot as a read hands it out: staleness judged now, the flex state added.
  void judged(const HandSnapshot& s, sh_hand hand, sh_hand_pose& out) const;
  /// The inputs among `wanted` that are stale now, and whether the position is lost; "now" on
  /// each input's source clock, the host's read once, coarse (a tick's error, a few ms, against
  /// time-outs of 0.25 s and 2 s by default).
  uint32_t stale_now(const HandSnapshot::Input* inputs, const HandSnapshot::Timeouts& timeouts,
                     uint32_t wanted, bool* position_lost) const;

  const ChannelRegistry& registry_;
  const TrackerConfig& config_;
  const FlexState& flex_;
  const sh_convention convention_;
  std::array<std::mutex, SH_HAND_COUNT> solve_mu_;
  std::array<LatestValue<HandSnapshot>, SH_HAND_COUNT> hands_;
  sh_hand_pose no_data_[SH_HAND_COUNT] = {};  ///< the solve of no input, per hand
};

}  // namespace steadyhand
