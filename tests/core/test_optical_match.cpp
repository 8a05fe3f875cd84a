// Matching the optical wrist position to an IMU sample's time (core/optical_match.hpp): a
// pure function of the marker's last two tracked frames.
#include <gtest/gtest.h>

#include "core/optical_match.hpp"

using namespace steadyhand;
using Eigen::Vector3d;

namespace {

constexpr int64_t kMs = 1'000'000;

/// Frames 10 ms apart: at 100 ms at (0, 0, 0), at 110 ms at (1, 2, -1) cm.
OpticalTrack two_frames() {
  OpticalTrack t;
  t.prev_m = Vector3d(0, 0, 0);
  t.prev_ns = 100 * kMs;
  t.last_m = Vector3d(0.01, 0.02, -0.01);
  t.last_ns = 110 * kMs;
  return t;
}

}  // namespace

TEST(OpticalMatch, InterpolatesBetweenTheLastTwoFrames) {
  OpticalMatch m = match_optical(two_frames(), 104 * kMs);
  EXPECT_TRUE(m.matched);
  EXPECT_NEAR((m.position_m - Vector3d(0.004, 0.008, -0.004)).norm(), 0.0, 1e-12);
  m = match_optical(two_frames(), 110 * kMs);
  EXPECT_TRUE(m.matched);
  EXPECT_NEAR((m.position_m - two_frames().last_m).norm(), 0.0, 1e-12);
}

TEST(OpticalMatch, ExtrapolatesUpToTwoFrameIntervals) {
  OpticalMatch m = match_optical(two_frames(), 130 * kMs);  // two intervals past the last
  EXPECT_TRUE(m.matched);
  EXPECT_NEAR((m.position_m - Vector3d(0.03, 0.06, -0.03)).norm(), 0.0, 1e-12);
  m = match_optical(two_frames(), 131 * kMs);  // beyond: the last position, held
  EXPECT_FALSE(m.matched);
  EXPECT_EQ(m.position_m, two_frames().last_m);
}

TEST(OpticalMatch, ExtrapolationIsCappedForSlowFrames) {
  OpticalTrack t = two_frames();
  t.last_ns = t.prev_ns + 40 * kMs;  // 25 Hz: two intervals would be 80 ms
  EXPECT_TRUE(match_optical(t, t.last_ns + kMaxAheadNs).matched);
  EXPECT_FALSE(match_optical(t, t.last_ns + kMaxAheadNs + 1).matched);
}

TEST(OpticalMatch, ASampleAtOrBeforeTheEarlierFrameGetsThatFrame) {
  for (int64_t t_ns : {100 * kMs, 50 * kMs}) {
    OpticalMatch m = match_optical(two_frames(), t_ns);
    EXPECT_FALSE(m.matched);
    EXPECT_EQ(m.position_m, two_frames().prev_m);
  }
}

TEST(OpticalMatch, OneFrameOrAnOccludedMarkerHoldsTheLastPosition) {
  OpticalTrack one = two_frames();
  one.prev_ns = 0;
  OpticalTrack occluded = two_frames();
  occluded.occluded = true;
  for (const OpticalTrack& t : {one, occluded}) {
    OpticalMatch m = match_optical(t, 105 * kMs);
    EXPECT_FALSE(m.matched);
    EXPECT_EQ(m.position_m, t.last_m);
  }
}
