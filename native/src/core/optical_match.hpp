// Matching an optical marker's position to an IMU sample's time: a pure function of the last
// two tracked optical frames, so that it can be tested alone.
#pragma once

#include <cstdint>

#include <Eigen/Core>

namespace steadyhand {

/// The furthest a position is extrapolated past the last frame.
constexpr int64_t kMaxAheadNs = 30'000'000;

/// The last two tracked frames of a marker (tracking frame, metres; the source's clock).
struct OpticalTrack {
  Eigen::Vector3d last_m = Eigen::Vector3d::Zero();
  int64_t last_ns = 0;
  Eigen::Vector3d prev_m = Eigen::Vector3d::Zero();
  int64_t prev_ns = 0;    ///< 0: there is no frame before the last
  bool occluded = false;  ///< the marker is not seen in the newest frame
};

struct OpticalMatch {
  Eigen::Vector3d position_m;
  bool matched = false;  ///< position_m describes the instant asked for
};

/// The marker's position at t_ns: interpolated between the last two tracked frames, or
/// extrapolated from them by at most two frame intervals (capped at kMaxAheadNs: optical
/// frames arrive a few ms after their exposure) when t_ns is newer than the last frame. A t_ns
/// at or before the earlier frame gets that frame's position, unmatched; beyond the
/// extrapolation limit, with fewer than two frames or while occluded, the last position is held,
/// unmatched.
OpticalMatch match_optical(const OpticalTrack& track, int64_t t_ns);

}  // namespace steadyhand
