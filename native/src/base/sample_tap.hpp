// A sample tap: something attached to a tracker that sees every sample a source pushes (raw,
// before the pipeline) and every channel state the pipeline publishes for it, and is told what
// describes the samples (the session, sources, channels, calibration) when that changes. The
// recording (record/recording_tap.hpp) is one; the core calls taps through this interface only,
// so it never includes the record layer. Tests attach their own to watch the pipeline.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "base/channel_snapshot.hpp"
#include "base/driver.hpp"
#include "steadyhand/steadyhand.h"

namespace steadyhand {

/// A source, as a tap sees it.
struct TapSource {
  sh_source_id id = SH_INVALID_ID;
  std::string uri;
  bool own_clock = false;  ///< its samples carry the source's clock, not the host's
  std::string device, firmware;
};

/// A channel, as a tap sees it.
struct TapChannel {
  sh_channel_id id = SH_INVALID_ID;
  sh_source_id source = SH_INVALID_ID;  ///< SH_INVALID_ID if its source is gone
  sh_channel_kind kind = SH_CHANNEL_IMU;
  std::string name, serial;
  sh_hand hand = SH_HAND_COUNT;          ///< bound hand, SH_HAND_COUNT if unbound
  sh_segment segment = SH_SEGMENT_NONE;  ///< bound segment
  double mount_xyzw[4] = {0, 0, 0, 1};   ///< segment -> sensor
  double marker_to_wrist_m[3] = {0, 0, 0};
  bool has_filter = false;  ///< IMU channels: the filter parameters below are theirs
  sh_filter_params filter{};
};

/// The calibration every pose depends on.
struct TapCalibration {
  double heading_rad = 0;
  std::vector<std::pair<sh_channel_id, std::array<double, 4>>> mounts_xyzw;  ///< IMU channels
};

/// What holds for the whole session.
struct TapSession {
  sh_convention convention = SH_CONVENTION_RIGHT_HANDED_Y_UP;
  sh_filter_params filter{};
  double stale_s = 0, lost_s = 0, flex_begin_rad = 0, flex_end_rad = 0;
  struct Hand {
    double bone_length_m[SH_SEGMENT_COUNT] = {};
    double anchor_yup_m[3] = {0, 0, 0};
  };
  Hand hands[SH_HAND_COUNT];
};

/// Everything a tap needs to make sense of the samples that follow, at one instant.
struct TapState {
  TapSession session;
  std::vector<TapSource> sources;
  std::vector<TapChannel> channels;  ///< in slot order
  TapCalibration calibration;
};

/// Every function may be called from driver threads and configuration calls at once (the
/// sample functions from several driver threads), and must not block for long: a tap that
/// writes to disk queues the work. None may throw, or call back into the tracker.
class SampleTap {
 public:
  virtual ~SampleTap() = default;
  /// Whether it wants samples and changes now (wait-free); the tracker skips describing
  /// changes to a tap that does not.
  virtual bool active() const = 0;
  /// A sample as its source pushed it; arrival_ns on the source's clock.
  virtual void imu(int source_index, sh_channel_id channel, int64_t arrival_ns,
                   const ImuSample& sample) = 0;
  virtual void position(int source_index, sh_channel_id channel, int64_t arrival_ns,
                        const PositionSample& sample) = 0;
  /// The channel's state just published for that sample (poses read now include it).
  virtual void published(sh_channel_id channel, const ChannelSnapshot& snapshot) {
    (void)channel;
    (void)snapshot;
  }
  virtual void source_changed(const TapSource& source) { (void)source; }
  virtual void channel_changed(const TapChannel& channel) { (void)channel; }
  virtual void calibration_changed(const TapCalibration& calibration) { (void)calibration; }
};

}  // namespace steadyhand
