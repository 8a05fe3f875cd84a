// The tracker on the simulated glove, end to end: flexion events for the paper's cube task,
// the wrist marker placing the hand, events and status.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "common/api_helpers.hpp"

using namespace steadyhand::testing;

TEST(TrackerSim, IndexFlexionGivesOneBeginAndEndPerFlex) {
  sh_tracker* t = make_tracker();
  sh_source_id src;
  // Four flex cycles (one every 4 s after the 2 s lead-in), faster than real time.
  ASSERT_EQ(
      sh_tracker_add_source(t, "sim:?motion=flex&realtime=0&duration_s=18.5&rate_hz=200", &src),
      SH_OK);
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  ASSERT_TRUE(wait_for_state(t, src, SH_SOURCE_FINISHED));
  int begins = 0, ends = 0;
  std::vector<int64_t> begin_times;
  sh_event e;
  while (sh_tracker_poll_event(t, &e) == SH_OK) {
    if (e.type == SH_EVENT_FLEX_BEGIN) {
      ++begins;
      begin_times.push_back(e.timestamp_ns);
      EXPECT_EQ(e.hand, SH_HAND_RIGHT);
      EXPECT_GT(e.value, 1.0f);
    }
    if (e.type == SH_EVENT_FLEX_END) {
      ++ends;
      EXPECT_LT(e.value, 0.7f);
    }
  }
  std::printf("flex begins %d, ends %d\n", begins, ends);
  EXPECT_EQ(begins, 4);
  EXPECT_EQ(ends, 4);
  for (size_t i = 1; i < begin_times.size(); ++i) {
    EXPECT_NEAR(static_cast<double>(begin_times[i] - begin_times[i - 1]) * 1e-9, 4.0,
                0.05);  // the script's period
  }
  sh_hand_pose hp;
  ASSERT_EQ(sh_tracker_get_hand_pose(t, SH_HAND_RIGHT, &hp), SH_OK);
  EXPECT_FALSE(hp.flags & SH_HAND_INDEX_FLEXED);  // ends straight
  sh_tracker_destroy(t);
}

TEST(TrackerSim, WristMarkerPlacesTheHand) {
  sh_tracker* t = make_tracker();
  sh_source_id src;
  ASSERT_EQ(sh_tracker_add_source(t, "sim:?motion=reach&realtime=0&duration_s=7.7", &src), SH_OK);
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  ASSERT_TRUE(wait_for_state(t, src, SH_SOURCE_FINISHED));
  sh_pose wrist, truth, tip, tip_truth;
  ASSERT_EQ(sh_tracker_get_segment_pose(t, SH_HAND_RIGHT, SH_SEGMENT_WRIST, &wrist), SH_OK);
  ASSERT_EQ(sh_tracker_get_segment_truth(t, SH_HAND_RIGHT, SH_SEGMENT_WRIST, &truth), SH_OK);
  ASSERT_EQ(sh_tracker_get_segment_pose(t, SH_HAND_RIGHT, SH_SEGMENT_INDEX_TIP, &tip), SH_OK);
  ASSERT_EQ(sh_tracker_get_segment_truth(t, SH_HAND_RIGHT, SH_SEGMENT_INDEX_TIP, &tip_truth),
            SH_OK);
  auto dist = [](const sh_vec3& a, const sh_vec3& b) {
    return std::sqrt(double(a.x - b.x) * (a.x - b.x) + double(a.y - b.y) * (a.y - b.y) +
                     double(a.z - b.z) * (a.z - b.z));
  };
  std::printf("wrist %.1f mm from truth, index tip %.1f mm; wrist moved %.0f mm from rest\n",
              1000 * dist(wrist.position_m, truth.position_m),
              1000 * dist(tip.position_m, tip_truth.position_m),
              1000 * dist(wrist.position_m, sh_vec3{0, 1.0f, -0.3f}));
  EXPECT_TRUE(wrist.flags & SH_POSE_POSITION_TRACKED);
  EXPECT_LT(dist(wrist.position_m, truth.position_m), 1e-4);
  EXPECT_LT(dist(tip.position_m, tip_truth.position_m), 0.01);
  EXPECT_GT(dist(wrist.position_m, sh_vec3{0, 1.0f, -0.3f}), 0.1);  // mid-reach, not at rest
  sh_tracker_destroy(t);
}

TEST(TrackerSim, ModesRunSideBySideAndOffDrifts) {
  // In one tracker, the channel state carries the tracker's mode and OFF run alongside.
  sh_tracker* t = make_tracker(SH_CONVENTION_RIGHT_HANDED_Y_UP, SH_FILTER_MODE_IMPROVED);
  sh_source_id src;
  ASSERT_EQ(sh_tracker_add_source(
                t, "sim:?motion=slow_rotation&realtime=0&duration_s=60&bias_dps=2", &src),
            SH_OK);
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  ASSERT_TRUE(wait_for_state(t, src, SH_SOURCE_FINISHED));
  uint32_t n = 0;
  sh_channel_info ch[4] = {};
  ASSERT_EQ(sh_tracker_enumerate_channels(t, 4, &n, ch), SH_OK);
  for (int i = 0; i < 3; ++i) {
    sh_channel_state s{};
    s.struct_size = sizeof(s);
    ASSERT_EQ(sh_tracker_get_channel_state(t, ch[i].id, &s), SH_OK);
    double on = quat_angle_deg(s.orientation, s.orientation_truth);
    double off = quat_angle_deg(s.orientation_uncorrected, s.orientation_truth);
    std::printf("%s: IMPROVED %.2f deg, OFF %.1f deg after 60 s\n", ch[i].name, on, off);
    EXPECT_LT(on, 3.0);
    EXPECT_GT(off, 30.0);
    EXPECT_TRUE(s.flags & SH_CHANNEL_HAS_TRUTH);
    EXPECT_EQ(s.samples, 6001u);
  }
  sh_tracker_destroy(t);
}
