// The sample pipeline: what happens on a source's driver thread to each sample it pushes.
// The taps see it raw; an IMU sample runs both filters (the tracker's mode and mode OFF), a
// position sample keeps the last two tracked frames; the channel's snapshot is published, the
// hand it drives is solved and published (core/pose_reader.hpp), the taps see the sample's
// result, and a new pose of the index finger may raise a flex event. Each published sample's
// stages (core/channel_latency.hpp) go to its channel's latency statistics. A driver that
// pushes a frame of several channels at one instant (the simulator) has the hands solved once
// for the frame instead of once per sample.
#pragma once

#include <array>

#include "base/driver.hpp"
#include "core/channel_registry.hpp"
#include "core/events.hpp"
#include "core/flex_state.hpp"
#include "core/pose_reader.hpp"
#include "core/tap_set.hpp"

namespace steadyhand {

class SamplePipeline {
 public:
  struct Pending {
    int slot = -1;
    int64_t sample_ns = 0, arrival_ns = 0;
    uint64_t device_sequence = 0;
    SampleTimes times;
  };
  /// One frame of a source (Driver: SourceContext::begin_frame .. end_frame): its samples are
  /// published one by one, the hands they drive solved once at its end. Owned by the source.
  struct Frame {
    std::array<Pending, SH_MAX_CHANNELS> pending;
    int count = 0;
    uint64_t slots = 0;       ///< the slots in `pending`
    uint32_t hands = 0;       ///< bit per hand to solve
    uint32_t flex_hands = 0;  ///< hands whose index finger had a sample (flex events)
    int64_t flex_time_ns[SH_HAND_COUNT] = {};
    bool holds(int slot) const { return (slots >> slot) & 1u; }
  };
  static_assert(SH_MAX_CHANNELS <= 64, "Frame::slots is a 64-bit mask");

  SamplePipeline(ChannelRegistry& registry, PoseReader& poses, FlexState& flex, EventQueue& events,
                 const TapSet& taps)
      : registry_(registry), poses_(poses), flex_(flex), events_(events), taps_(taps) {}

  /// The driver thread of source `source_index`, for a channel of its own in `slot`. A sample
  /// with non-finite values is counted as malformed and dropped; one whose time does not
  /// advance is counted as an error and dropped. Never throws. `frame`: null, the hands are
  /// solved now; else the sample joins the source's open frame (a second sample of a channel
  /// in it ends the frame first).
  void push_imu(int source_index, int slot, const ImuSample& sample, SourceCounters& counters,
                Frame* frame = nullptr);
  void push_position(int source_index, int slot, const PositionSample& sample,
                     Frame* frame = nullptr);
  /// Solves the hands the frame's samples drive, then finishes its samples; empties it.
  void end_frame(int source_index, Frame& frame);

 private:
  bool publish_imu(ChannelSlot& s, const ImuSample& x, SourceCounters& counters,
                   SampleTimes& times);
  void publish_position(ChannelSlot& s, const PositionSample& x, SampleTimes& times);
  /// After a channel's publication: the hands now, or at the frame's end.
  void finish(int source_index, Pending& p, Frame* frame);
  /// Its latency statistics, then the taps: the sample and the hands it drives are readable.
  void published(int source_index, Pending& p);
  /// The segment of `hand` the channel in `slot` is bound to (wrist: position), or -1.
  int bound_segment(sh_hand hand, int slot) const;
  static bool is_flex_input(int segment);
  /// Solves and publishes the hand; a flex event if the index finger had a new sample.
  void solve(sh_hand hand, bool flex_input, int64_t t_ns, SampleTimes& times);

  ChannelRegistry& registry_;
  PoseReader& poses_;
  FlexState& flex_;
  EventQueue& events_;
  const TapSet& taps_;
};

}  // namespace steadyhand
