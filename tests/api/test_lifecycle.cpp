// The tracker through the shared library: create, sources, start, reads, stop, destroy.
#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "common/api_helpers.hpp"

using namespace steadyhand::testing;

TEST(Version, RuntimeMatchesHeader) {
  EXPECT_EQ(sh_get_api_version(), SH_API_VERSION);
  EXPECT_STREQ(sh_get_version_string(), SH_VERSION_STRING);
}

TEST(Lifecycle, SimGloveDeliversAWholeHand) {
  int threads_before = thread_count();
  sh_tracker* t = make_tracker();
  sh_source_id src = SH_INVALID_ID;
  ASSERT_EQ(sh_tracker_add_source(t, "sim:?motion=flex&rate_hz=200", &src), SH_OK)
      << sh_get_last_error_message();
  // Channels known up front: three IMUs and the wrist marker, bound as the paper's glove.
  uint32_t n = 0;
  EXPECT_EQ(sh_tracker_enumerate_channels(t, 0, &n, nullptr), SH_ERROR_SIZE_INSUFFICIENT);
  ASSERT_EQ(n, 4u);
  sh_channel_info ch[4] = {};
  ASSERT_EQ(sh_tracker_enumerate_channels(t, 4, &n, ch), SH_OK);
  EXPECT_EQ(ch[0].segment, SH_SEGMENT_PALM);
  EXPECT_EQ(ch[1].segment, SH_SEGMENT_INDEX_PROXIMAL);
  EXPECT_EQ(ch[2].segment, SH_SEGMENT_INDEX_INTERMEDIATE);
  EXPECT_EQ(ch[3].kind, SH_CHANNEL_POSITION);
  EXPECT_EQ(ch[3].segment, SH_SEGMENT_WRIST);
  EXPECT_EQ(ch[0].hand, SH_HAND_RIGHT);
  EXPECT_STRNE(ch[0].serial, "");

  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  EXPECT_EQ(sh_tracker_is_running(t), 1);
  EXPECT_EQ(thread_count(), threads_before + 1);  // one driver thread for the one source
  ASSERT_TRUE(wait_until([&] {
    sh_pose p;
    return sh_tracker_get_segment_pose(t, SH_HAND_RIGHT, SH_SEGMENT_INDEX_DISTAL, &p) == SH_OK &&
           (p.flags & SH_POSE_ORIENTATION_VALID);
  }));
  sh_hand_pose hp;
  ASSERT_EQ(sh_tracker_get_hand_pose(t, SH_HAND_RIGHT, &hp), SH_OK);
  EXPECT_TRUE(hp.flags & SH_HAND_ACTIVE);
  for (int s = 0; s < SH_SEGMENT_COUNT; ++s) {
    const sh_pose& p = hp.segments[s];
    EXPECT_TRUE(p.flags & SH_POSE_ORIENTATION_VALID) << s;
    EXPECT_TRUE(p.flags & SH_POSE_POSITION_TRACKED) << s;
    double norm = std::sqrt(p.orientation.x * p.orientation.x + p.orientation.y * p.orientation.y +
                            p.orientation.z * p.orientation.z + p.orientation.w * p.orientation.w);
    EXPECT_NEAR(norm, 1.0, 1e-5);
    EXPECT_GT(p.timestamp_ns, 0);
  }
  EXPECT_TRUE(hp.segments[SH_SEGMENT_INDEX_PROXIMAL].flags & SH_POSE_ORIENTATION_TRACKED);
  EXPECT_TRUE(hp.segments[SH_SEGMENT_INDEX_DISTAL].flags & SH_POSE_INFERRED);
  EXPECT_TRUE(hp.segments[SH_SEGMENT_MIDDLE_PROXIMAL].flags & SH_POSE_INFERRED);
  // The left hand has nothing bound.
  sh_pose left;
  ASSERT_EQ(sh_tracker_get_segment_pose(t, SH_HAND_LEFT, SH_SEGMENT_PALM, &left), SH_OK);
  EXPECT_EQ(left.flags, 0u);

  // Status and events.
  sh_source_status st = status_of(t, src);
  EXPECT_EQ(st.state, SH_SOURCE_CONNECTED);
  EXPECT_EQ(st.channel_count, 4u);
  EXPECT_STREQ(st.uri, "sim:?motion=flex&rate_hz=200");
  bool connected = false, added = false;
  sh_event e;
  sh_result r;
  uint64_t last_seq = 0;
  while ((r = sh_tracker_poll_event(t, &e)) == SH_OK) {
    connected |= e.type == SH_EVENT_SOURCE_CONNECTED && e.source == src;
    added |= e.type == SH_EVENT_CHANNEL_ADDED;
    EXPECT_GT(e.sequence, last_seq);
    last_seq = e.sequence;
  }
  EXPECT_EQ(r, SH_EVENT_UNAVAILABLE);
  EXPECT_EQ(e.type, SH_EVENT_NONE);
  EXPECT_TRUE(connected);
  EXPECT_TRUE(added);
  ASSERT_TRUE(
      wait_until([&] { return status_of(t, src).sample_rate_hz > 0; }, std::chrono::seconds(5)));
  st = status_of(t, src);
  std::printf("sim measured rate %.1f Hz (nominal 200)\n", st.sample_rate_hz);
  EXPECT_NEAR(st.sample_rate_hz, 200.0, 10.0);

  // Stop keeps the last values, flagged stale once the timeout passes.
  ASSERT_EQ(sh_tracker_stop(t), SH_OK);
  EXPECT_EQ(sh_tracker_is_running(t), 0);
  EXPECT_EQ(thread_count(), threads_before);
  ASSERT_EQ(sh_tracker_set_timeouts(t, 0.05, 0.1), SH_OK);
  std::this_thread::sleep_for(std::chrono::milliseconds(120));
  sh_pose held;
  ASSERT_EQ(sh_tracker_get_segment_pose(t, SH_HAND_RIGHT, SH_SEGMENT_PALM, &held), SH_OK);
  EXPECT_TRUE(held.flags & SH_POSE_ORIENTATION_VALID);
  EXPECT_TRUE(held.flags & SH_POSE_STALE);
  EXPECT_FALSE(held.flags & SH_POSE_POSITION_TRACKED);  // lost after 0.1 s: held, not tracked
  EXPECT_TRUE(held.flags & SH_POSE_POSITION_VALID);
  EXPECT_GT(std::abs(held.position_m.y), 0.5f);  // held where it was, not at the origin

  // Restart, then destroy while running: every thread is joined.
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  sh_tracker_destroy(t);
  EXPECT_EQ(thread_count(), threads_before);
}

TEST(Lifecycle, SourcesCanBeAddedAndRemovedWhileRunning) {
  int threads_before = thread_count();
  sh_tracker* t = make_tracker();
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  sh_source_id a, b;
  ASSERT_EQ(sh_tracker_add_source(t, "sim:?hand=left", &a), SH_OK);
  ASSERT_EQ(sh_tracker_add_source(t, "sim:?hand=right&seed=2", &b), SH_OK);
  ASSERT_TRUE(wait_until([&] {
    sh_pose l, r;
    sh_tracker_get_segment_pose(t, SH_HAND_LEFT, SH_SEGMENT_PALM, &l);
    sh_tracker_get_segment_pose(t, SH_HAND_RIGHT, SH_SEGMENT_PALM, &r);
    return (l.flags & SH_POSE_ORIENTATION_VALID) && (r.flags & SH_POSE_ORIENTATION_VALID);
  }));
  EXPECT_EQ(thread_count(), threads_before + 2);
  ASSERT_EQ(sh_tracker_remove_source(t, a), SH_OK);
  EXPECT_EQ(thread_count(), threads_before + 1);
  sh_pose l;
  ASSERT_EQ(sh_tracker_get_segment_pose(t, SH_HAND_LEFT, SH_SEGMENT_PALM, &l), SH_OK);
  EXPECT_EQ(l.flags, 0u);
  EXPECT_EQ(sh_tracker_remove_source(t, a), SH_ERROR_NOT_FOUND);
  uint32_t n = 0;
  ASSERT_EQ(sh_tracker_enumerate_channels(t, 0, &n, nullptr), SH_ERROR_SIZE_INSUFFICIENT);
  EXPECT_EQ(n, 4u);
  sh_tracker_destroy(t);
  EXPECT_EQ(thread_count(), threads_before);
}

TEST(Lifecycle, FiniteSimFinishesAndSaysSo) {
  sh_tracker* t = make_tracker();
  sh_source_id src;
  ASSERT_EQ(sh_tracker_add_source(t, "sim:?realtime=0&duration_s=2", &src), SH_OK);
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  ASSERT_TRUE(wait_for_state(t, src, SH_SOURCE_FINISHED));
  bool finished = false;
  sh_event e;
  while (sh_tracker_poll_event(t, &e) == SH_OK) finished |= e.type == SH_EVENT_SOURCE_FINISHED;
  EXPECT_TRUE(finished);
  sh_pose p;
  ASSERT_EQ(sh_tracker_get_segment_pose(t, SH_HAND_RIGHT, SH_SEGMENT_PALM, &p), SH_OK);
  // Simulated time: the last sample was at 1 s + 2 s; the pose carries that stamp.
  EXPECT_EQ(p.timestamp_ns, 3'000'000'000LL);
  sh_tracker_destroy(t);
}

TEST(Conventions, UnityAndGodotSeeTheSamePoseMirrored) {
  // Two trackers on the same seeded simulation, faster than real time, read at the same end.
  sh_tracker* yup = make_tracker(SH_CONVENTION_RIGHT_HANDED_Y_UP);
  sh_tracker* unity = make_tracker(SH_CONVENTION_UNITY);
  const char* uri = "sim:?motion=slow_rotation&realtime=0&duration_s=6&heading_deg=40";
  sh_source_id a, b;
  ASSERT_EQ(sh_tracker_add_source(yup, uri, &a), SH_OK);
  ASSERT_EQ(sh_tracker_add_source(unity, uri, &b), SH_OK);
  ASSERT_EQ(sh_tracker_start(yup), SH_OK);
  ASSERT_EQ(sh_tracker_start(unity), SH_OK);
  ASSERT_TRUE(wait_for_state(yup, a, SH_SOURCE_FINISHED));
  ASSERT_TRUE(wait_for_state(unity, b, SH_SOURCE_FINISHED));
  sh_hand_pose py, pu;
  ASSERT_EQ(sh_tracker_get_hand_pose(yup, SH_HAND_RIGHT, &py), SH_OK);
  ASSERT_EQ(sh_tracker_get_hand_pose(unity, SH_HAND_RIGHT, &pu), SH_OK);
  for (int s = 0; s < SH_SEGMENT_COUNT; ++s) {
    const sh_pose& y = py.segments[s];
    const sh_pose& u = pu.segments[s];
    EXPECT_FLOAT_EQ(u.position_m.x, y.position_m.x);
    EXPECT_FLOAT_EQ(u.position_m.y, y.position_m.y);
    EXPECT_FLOAT_EQ(u.position_m.z, -y.position_m.z);
    EXPECT_FLOAT_EQ(u.orientation.x, -y.orientation.x);
    EXPECT_FLOAT_EQ(u.orientation.y, -y.orientation.y);
    EXPECT_FLOAT_EQ(u.orientation.z, y.orientation.z);
    EXPECT_FLOAT_EQ(u.orientation.w, y.orientation.w);
  }
  sh_tracker_destroy(yup);
  sh_tracker_destroy(unity);
}

TEST(Truth, SegmentTruthMatchesTheEstimateOnTheSimulator) {
  sh_tracker* t = make_tracker();
  sh_source_id src;
  ASSERT_EQ(sh_tracker_add_source(t, "sim:?motion=flex&realtime=0&duration_s=8", &src), SH_OK);
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  ASSERT_TRUE(wait_for_state(t, src, SH_SOURCE_FINISHED));
  for (sh_segment s : {SH_SEGMENT_PALM, SH_SEGMENT_INDEX_PROXIMAL, SH_SEGMENT_INDEX_INTERMEDIATE,
                       SH_SEGMENT_INDEX_DISTAL, SH_SEGMENT_INDEX_TIP}) {
    sh_pose est, truth;
    ASSERT_EQ(sh_tracker_get_segment_pose(t, SH_HAND_RIGHT, s, &est), SH_OK);
    ASSERT_EQ(sh_tracker_get_segment_truth(t, SH_HAND_RIGHT, s, &truth), SH_OK);
    double err = quat_angle_deg(est.orientation, truth.orientation);
    double dx = est.position_m.x - truth.position_m.x, dy = est.position_m.y - truth.position_m.y,
           dz = est.position_m.z - truth.position_m.z;
    double perr = std::sqrt(dx * dx + dy * dy + dz * dz);
    std::printf("%-20s orientation error %.4f deg, position error %.2f mm\n", sh_segment_name(s),
                err, perr * 1000);
    EXPECT_LT(err, 2.0);
    EXPECT_LT(perr, 0.005);
  }
  sh_pose none;
  EXPECT_EQ(sh_tracker_get_segment_truth(t, SH_HAND_LEFT, SH_SEGMENT_PALM, &none),
            SH_ERROR_NOT_READY);
  sh_tracker_destroy(t);
}

TEST(Truth, HandTruthIsEverySegmentsTruthFromOneSolve) {
  sh_tracker* t = make_tracker();
  sh_source_id src;
  ASSERT_EQ(sh_tracker_add_source(t, "sim:?motion=flex&realtime=0&duration_s=4", &src), SH_OK);
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  ASSERT_TRUE(wait_for_state(t, src, SH_SOURCE_FINISHED));  // the truth holds still from here
  sh_hand_pose hand;
  ASSERT_EQ(sh_tracker_get_hand_truth(t, SH_HAND_RIGHT, &hand), SH_OK);
  int with_truth = 0;
  for (int s = 0; s < SH_SEGMENT_COUNT; ++s) {
    sh_pose one;
    ASSERT_EQ(sh_tracker_get_segment_truth(t, SH_HAND_RIGHT, static_cast<sh_segment>(s), &one),
              SH_OK)
        << sh_segment_name(static_cast<sh_segment>(s));
    EXPECT_EQ(std::memcmp(&one, &hand.segments[s], sizeof one), 0)
        << sh_segment_name(static_cast<sh_segment>(s));
    if (hand.segments[s].flags & SH_POSE_ORIENTATION_VALID) ++with_truth;
  }
  EXPECT_EQ(with_truth, SH_SEGMENT_COUNT);
  EXPECT_GT(hand.timestamp_ns, 0);
  // No truth on the other hand: an error, and nothing in the pose.
  sh_hand_pose none;
  std::memset(&none, 0xAB, sizeof none);
  EXPECT_EQ(sh_tracker_get_hand_truth(t, SH_HAND_LEFT, &none), SH_ERROR_NOT_READY);
  for (const sh_pose& p : none.segments) EXPECT_EQ(p.flags, 0u);
  sh_tracker_destroy(t);
}
