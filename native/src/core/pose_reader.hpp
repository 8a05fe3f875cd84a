// The pose reads: a hand's skeleton input gathered from its bound channels (orientations
// through their mountings and the heading alignment, the optical wrist position matched to the
// palm sample's time), the solved hand, and a channel's state, in the tracker's convention.
// Every read is wait-free and may run on any thread, as often as a frame loop likes.
#pragma once

#include "core/channel_registry.hpp"
#include "core/flex_state.hpp"
#include "core/tracker_config.hpp"
#include "skeleton/hand_model.hpp"
#include "steadyhand/steadyhand.h"

namespace steadyhand {

class PoseReader {
 public:
  PoseReader(const ChannelRegistry& registry, const TrackerConfig& config, const FlexState& flex,
             sh_convention convention)
      : registry_(registry), config_(config), flex_(flex), convention_(convention) {}

  /// Cannot fail: a channel whose snapshot is still being rewritten after the seqlock's bounded
  /// retries counts as no data for this read. `truth`: the simulator's ground truth instead.
  void hand_pose(sh_hand hand, sh_hand_pose& out, bool truth = false) const;
  void segment_pose(sh_hand hand, sh_segment segment, sh_pose& out, bool truth = false) const;
  /// `slot` holds channel `channel` of kind `kind` (read under the registry's lock by the
  /// caller). Throws Error(SH_ERROR_INTERNAL) if the snapshot stays busy.
  void channel_state(int slot, sh_channel_id channel, sh_channel_kind kind,
                     sh_channel_state& out) const;
  sh_convention convention() const { return convention_; }

 private:
  void build_input(sh_hand hand, skeleton::HandInput& in, bool truth) const;

  const ChannelRegistry& registry_;
  const TrackerConfig& config_;
  const FlexState& flex_;
  const sh_convention convention_;
};

}  // namespace steadyhand
