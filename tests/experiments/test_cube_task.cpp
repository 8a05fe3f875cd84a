// The cube-task state machine of docs/cube-task.md, fed synthetic poses and flex events
// exactly as a front end feeds it, and Table 1's statistics.
#include <cmath>

#include <gtest/gtest.h>

#include "steadyhand_experiments/cube_task.hpp"

using namespace steadyhand::experiments;

namespace {

sh_hand_pose pose_at(double x, double y, double z, bool flexed = false, double t_s = 0) {
  sh_hand_pose p{};
  p.segments[kTouchSegment].timestamp_ns = static_cast<int64_t>(std::llround(t_s * 1e9));
  p.flags = static_cast<uint32_t>(SH_HAND_ACTIVE) |
            (flexed ? static_cast<uint32_t>(SH_HAND_INDEX_FLEXED) : 0u);
  sh_pose& k = p.segments[kTouchSegment];
  k.flags = SH_POSE_POSITION_VALID | SH_POSE_ORIENTATION_VALID;
  k.position_m = {static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)};
  return p;
}

sh_event flex_at(double t_s, sh_hand hand = SH_HAND_RIGHT) {
  sh_event e{};
  e.type = SH_EVENT_FLEX_BEGIN;
  e.hand = hand;
  e.timestamp_ns = static_cast<int64_t>(std::llround(t_s * 1e9));
  return e;
}

const double kO[3] = {0.1, 1.0, -0.4};  // where the hand starts

}  // namespace

TEST(CubeTask, OriginIsTheFirstValidKnucklePositionAndCubesSitAt25cm) {
  CubeTask task({"S1", 1, SH_HAND_RIGHT, SH_CONVENTION_RIGHT_HANDED_Y_UP});
  EXPECT_EQ(task.phase(), CubePhase::WaitingForHand);
  sh_hand_pose none{};
  task.on_pose(none);  // no valid position yet: still waiting
  EXPECT_EQ(task.phase(), CubePhase::WaitingForHand);
  task.on_pose(pose_at(kO[0], kO[1], kO[2]));
  EXPECT_EQ(task.phase(), CubePhase::Blue);
  EXPECT_TRUE(task.touching());
  EXPECT_NEAR(task.origin().x, kO[0], 1e-6);
  // Front is -Z in the Y-up frame, +Z in Unity's.
  EXPECT_DOUBLE_EQ(red_cube_offset(0, SH_CONVENTION_RIGHT_HANDED_Y_UP).z, -0.25);
  EXPECT_DOUBLE_EQ(red_cube_offset(0, SH_CONVENTION_UNITY).z, 0.25);
  EXPECT_DOUBLE_EQ(red_cube_offset(3, SH_CONVENTION_ENU).z, 0.25);                 // up
  EXPECT_DOUBLE_EQ(red_cube_offset(1, SH_CONVENTION_RIGHT_HANDED_Y_UP).x, -0.25);  // left
}

TEST(CubeTask, AFullTrialNeedsTouchAndFlexAndTimesComeFromEventStamps) {
  CubeTask task({"S1", 1, SH_HAND_RIGHT, SH_CONVENTION_RIGHT_HANDED_Y_UP});
  task.on_pose(pose_at(kO[0], kO[1], kO[2]));
  task.on_event(flex_at(10.0));  // acquires the blue cube
  ASSERT_EQ(task.phase(), CubePhase::Red);
  EXPECT_EQ(task.current_red(), 0);
  double t = 10.0;
  const double times[5] = {2.5, 3.0, 1.75, 4.0, 2.25};
  for (int i = 0; i < 5; ++i) {
    Vec3 off = red_cube_offset(i, SH_CONVENTION_RIGHT_HANDED_Y_UP);
    // A flex away from the cube does nothing.
    task.on_pose(pose_at(kO[0] + off.x * 0.5, kO[1] + off.y * 0.5, kO[2] + off.z * 0.5));
    EXPECT_FALSE(task.touching());
    task.on_event(flex_at(t + 0.5));
    EXPECT_EQ(task.current_red(), i);
    // The other hand's flex inside the cube does nothing either.
    task.on_pose(pose_at(kO[0] + off.x + 0.04, kO[1] + off.y - 0.04,
                         kO[2] + off.z));  // inside, near an edge
    EXPECT_TRUE(task.touching());
    task.on_event(flex_at(t + 0.7, SH_HAND_LEFT));
    EXPECT_EQ(task.current_red(), i);
    t += times[i];
    task.on_event(flex_at(t));
  }
  ASSERT_EQ(task.phase(), CubePhase::Done);
  ASSERT_EQ(task.results().size(), 1u);
  const TrialResult& r = task.results()[0];
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(r.time_s[static_cast<size_t>(i)], times[i], 1e-6) << i;
  EXPECT_NEAR(r.total_s, 13.5, 1e-6);
  EXPECT_EQ(task.acquisitions(), 6);
  EXPECT_EQ(task.flex_events(), 11);  // the left hand's are not counted
}

TEST(CubeTask, JustOutsideTheCubeIsNotATouch) {
  CubeTask task({"S1", 2, SH_HAND_RIGHT, SH_CONVENTION_RIGHT_HANDED_Y_UP});
  task.on_pose(pose_at(kO[0], kO[1], kO[2]));
  task.on_pose(pose_at(kO[0] + 0.0501, kO[1], kO[2]));
  EXPECT_FALSE(task.touching());
  task.on_event(flex_at(1.0));
  EXPECT_EQ(task.phase(), CubePhase::Blue);
  EXPECT_EQ(task.acquisitions(), 0);
}

TEST(Table1, HandCheckedStatistics) {
  // Values chosen so that everything is exact in decimal: 2, 4, 6 -> mean 4, SD 2.
  Stat s = describe({2.0, 4.0, 6.0});
  EXPECT_EQ(s.n, 3);
  EXPECT_DOUBLE_EQ(s.mean, 4.0);
  EXPECT_DOUBLE_EQ(s.sd, 2.0);
  EXPECT_DOUBLE_EQ(s.min, 2.0);
  EXPECT_DOUBLE_EQ(s.max, 6.0);
  Stat one = describe({3.5});
  EXPECT_EQ(one.sd, 0.0);
  EXPECT_EQ(describe({}).n, 0);
}

TEST(CubeTask, AFrameThatLagsTheFlexStillUsesThePoseAtTheFlex) {
  CubeTask task({"S1", 1, SH_HAND_RIGHT, SH_CONVENTION_RIGHT_HANDED_Y_UP});
  task.on_pose(pose_at(kO[0], kO[1], kO[2], false, 0.9));
  task.on_pose(pose_at(kO[0], kO[1], kO[2], false, 1.0));        // inside when the flex began...
  task.on_pose(pose_at(kO[0] + 0.2, kO[1], kO[2], false, 1.3));  // ...outside in the next frame
  EXPECT_FALSE(task.touching());
  task.on_event(flex_at(1.1));
  EXPECT_EQ(task.phase(), CubePhase::Red) << "the pose sampled before the flex was inside";
  // Outside before the flex and after it: no acquisition.
  Vec3 off = red_cube_offset(0, SH_CONVENTION_RIGHT_HANDED_Y_UP);
  task.on_pose(pose_at(kO[0] + off.x, kO[1] + off.y + 0.2, kO[2] + off.z, false, 2.0));
  task.on_event(flex_at(2.1));
  EXPECT_EQ(task.current_red(), 0);
  EXPECT_EQ(task.acquisitions(), 1);
}
