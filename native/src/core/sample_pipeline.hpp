// The sample pipeline: what happens on a source's driver thread to each sample it pushes.
// The taps see it raw; an IMU sample runs both filters (the tracker's mode and mode OFF), a
// position sample keeps the last two tracked frames; the channel's snapshot is published, the
// hand it drives is solved and published (core/pose_reader.hpp), the taps see the sample's
// result, and a new pose of the index finger may raise a flex event. Each published sample's
// stages (core/channel_latency.hpp) go to its channel's latency statistics.
#pragma once

#include "base/driver.hpp"
#include "core/channel_registry.hpp"
#include "core/events.hpp"
#include "core/flex_state.hpp"
#include "core/pose_reader.hpp"
#include "core/tap_set.hpp"

namespace steadyhand {

class SamplePipeline {
 public:
  SamplePipeline(ChannelRegistry& registry, PoseReader& poses, FlexState& flex, EventQueue& events,
                 const TapSet& taps)
      : registry_(registry), poses_(poses), flex_(flex), events_(events), taps_(taps) {}

  /// The driver thread of source `source_index`, for a channel of its own in `slot`. A sample
  /// with non-finite values is counted as malformed and dropped; one whose time does not
  /// advance is counted as an error and dropped. Never throws.
  void push_imu(int source_index, int slot, const ImuSample& sample, SourceCounters& counters);
  void push_position(int source_index, int slot, const PositionSample& sample);

 private:
  bool publish_imu(ChannelSlot& s, const ImuSample& x, SourceCounters& counters,
                   SampleTimes& times);
  void publish_position(ChannelSlot& s, const PositionSample& x, SampleTimes& times);
  /// Solves the hands the channel in `slot` drives again; flexion events for the index finger.
  void refresh_hands(int slot, int64_t t_ns, SampleTimes& times);
  /// Records the sample's stages in the channel's latency statistics.
  void measured(int source_index, ChannelSlot& s, int64_t sample_ns, int64_t arrival_ns,
                uint64_t device_sequence, SampleTimes& times);

  ChannelRegistry& registry_;
  PoseReader& poses_;
  FlexState& flex_;
  EventQueue& events_;
  const TapSet& taps_;
};

}  // namespace steadyhand
