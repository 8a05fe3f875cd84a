// The hand skeleton: coupling (paper Eq. 1), inference flags, forward kinematics.
#include <gtest/gtest.h>

#include "filter/conventions.hpp"
#include "skeleton/flexion.hpp"
#include "skeleton/hand_model.hpp"

using namespace steadyhand;
using namespace steadyhand::skeleton;
using Eigen::Quaterniond;
using Eigen::Vector3d;

namespace {

HandInput flat_hand(sh_hand hand) {
  HandInput in;
  in.hand = hand;
  in.geometry = default_geometry(hand);
  for (int s : {SH_SEGMENT_PALM, SH_SEGMENT_INDEX_PROXIMAL, SH_SEGMENT_INDEX_INTERMEDIATE}) {
    in.segments[s].valid = true;
    in.segments[s].orientation = Quaterniond::Identity();
    in.segments[s].timestamp_ns = 100;
    in.segments[s].sequence = 1;
  }
  in.position.valid = true;
  in.position.tracked = true;
  in.position.wrist_m = Vector3d(0.1, 1.0, -0.3);
  return in;
}

}  // namespace

TEST(Skeleton, DistalFlexesTwoThirdsOfTheIntermediate) {
  HandInput in = flat_hand(SH_HAND_RIGHT);
  for (double theta : {0.2, 0.7, 1.3}) {
    // Proximal flexed by 0.4, intermediate by theta more, with a small twist about -Z that the
    // swing-twist decomposition must ignore.
    Quaterniond prox = flexion_rotation(0.4);
    Quaterniond inter =
        prox * flexion_rotation(theta) * Quaterniond(Eigen::AngleAxisd(0.1, Vector3d::UnitZ()));
    in.segments[SH_SEGMENT_INDEX_PROXIMAL].orientation = prox;
    in.segments[SH_SEGMENT_INDEX_INTERMEDIATE].orientation = inter;
    HandOutput out;
    solve_hand(in, out);
    const JointPose& distal = out.joints[SH_SEGMENT_INDEX_DISTAL];
    double dip =
        flexion_angle(out.joints[SH_SEGMENT_INDEX_INTERMEDIATE].orientation, distal.orientation);
    double pip = flexion_angle(prox, inter);
    EXPECT_NEAR(pip, theta, 1e-3);
    EXPECT_NEAR(dip, 2.0 / 3.0 * pip, 1e-9) << "theta " << theta;
    EXPECT_TRUE(distal.flags & SH_POSE_INFERRED);
    EXPECT_FALSE(distal.flags & SH_POSE_ORIENTATION_TRACKED);
    EXPECT_NEAR(out.index_flexion_rad, 0.4 + pip, 1e-3);
  }
}

TEST(Skeleton, FlagsSayWhatIsMeasured) {
  HandInput in = flat_hand(SH_HAND_LEFT);
  HandOutput out;
  solve_hand(in, out);
  auto f = [&](int s) { return out.joints[s].flags; };
  EXPECT_TRUE(f(SH_SEGMENT_PALM) & SH_POSE_ORIENTATION_TRACKED);
  EXPECT_TRUE(f(SH_SEGMENT_WRIST) & SH_POSE_ORIENTATION_TRACKED);
  EXPECT_TRUE(f(SH_SEGMENT_INDEX_METACARPAL) & SH_POSE_ORIENTATION_TRACKED);
  EXPECT_TRUE(f(SH_SEGMENT_INDEX_PROXIMAL) & SH_POSE_ORIENTATION_TRACKED);
  EXPECT_TRUE(f(SH_SEGMENT_INDEX_INTERMEDIATE) & SH_POSE_ORIENTATION_TRACKED);
  for (int s : {SH_SEGMENT_MIDDLE_PROXIMAL, SH_SEGMENT_RING_DISTAL, SH_SEGMENT_THUMB_PROXIMAL,
                SH_SEGMENT_LITTLE_TIP}) {
    EXPECT_TRUE(f(s) & SH_POSE_INFERRED) << s;
    EXPECT_FALSE(f(s) & SH_POSE_ORIENTATION_TRACKED) << s;
    EXPECT_TRUE(f(s) & SH_POSE_ORIENTATION_VALID) << s;
  }
  for (int s = 0; s < SH_SEGMENT_COUNT; ++s) {
    EXPECT_TRUE(f(s) & SH_POSE_POSITION_TRACKED) << s;
    EXPECT_FALSE(f(s) & SH_POSE_STALE) << s;
  }
}

TEST(Skeleton, NothingBoundMeansNoFlags) {
  HandInput in;
  in.geometry = default_geometry(SH_HAND_RIGHT);
  HandOutput out;
  solve_hand(in, out);
  for (const auto& j : out.joints) EXPECT_EQ(j.flags, 0u);
  EXPECT_FALSE(out.active);
}

TEST(Skeleton, ForwardKinematicsFollowsBoneLengths) {
  HandInput in = flat_hand(SH_HAND_RIGHT);
  HandOutput out;
  solve_hand(in, out);
  // Flat hand pointing -Z: each joint of the index lies its parent's bone length further in -Z.
  const auto& j = out.joints;
  EXPECT_LT((j[SH_SEGMENT_WRIST].position_m - in.position.wrist_m).norm(), 1e-12);
  double l_prox = in.geometry.bone_length_m[SH_SEGMENT_INDEX_PROXIMAL];
  Vector3d d =
      j[SH_SEGMENT_INDEX_INTERMEDIATE].position_m - j[SH_SEGMENT_INDEX_PROXIMAL].position_m;
  EXPECT_LT((d - Vector3d(0, 0, -l_prox)).norm(), 1e-12);
  // A 90 degree flexion of the proximal phalanx points the rest of the finger down (-Y).
  in.segments[SH_SEGMENT_INDEX_PROXIMAL].orientation = flexion_rotation(M_PI / 2);
  in.segments[SH_SEGMENT_INDEX_INTERMEDIATE].orientation = flexion_rotation(M_PI / 2);
  solve_hand(in, out);
  d = out.joints[SH_SEGMENT_INDEX_INTERMEDIATE].position_m -
      out.joints[SH_SEGMENT_INDEX_PROXIMAL].position_m;
  EXPECT_LT((d - Vector3d(0, -l_prox, 0)).norm(), 1e-9);
  // Right hand: the thumb is on the -X side when the palm faces down.
  EXPECT_LT(out.joints[SH_SEGMENT_THUMB_METACARPAL].position_m.x(), in.position.wrist_m.x());
  HandInput left = flat_hand(SH_HAND_LEFT);
  solve_hand(left, out);
  EXPECT_GT(out.joints[SH_SEGMENT_THUMB_METACARPAL].position_m.x(), left.position.wrist_m.x());
}

TEST(Skeleton, WithoutPositionTheAnchorIsUsedAndNotTracked) {
  HandInput in = flat_hand(SH_HAND_RIGHT);
  in.position = PositionInput{};
  HandOutput out;
  solve_hand(in, out);
  EXPECT_LT((out.joints[SH_SEGMENT_WRIST].position_m - in.geometry.anchor_m).norm(), 1e-12);
  EXPECT_TRUE(out.joints[SH_SEGMENT_WRIST].flags & SH_POSE_POSITION_VALID);
  EXPECT_FALSE(out.joints[SH_SEGMENT_WRIST].flags & SH_POSE_POSITION_TRACKED);
}

TEST(Skeleton, StalePalmMarksTheWholeHandStale) {
  HandInput in = flat_hand(SH_HAND_RIGHT);
  in.segments[SH_SEGMENT_PALM].stale = true;
  HandOutput out;
  solve_hand(in, out);
  EXPECT_TRUE(out.joints[SH_SEGMENT_INDEX_TIP].flags & SH_POSE_STALE);
  EXPECT_TRUE(out.joints[SH_SEGMENT_PALM].flags & SH_POSE_STALE);
}

TEST(Flexion, HysteresisGivesOneBeginAndOneEnd) {
  FlexDetector d;
  int begins = 0, ends = 0;
  // A noisy ramp up and down crossing both thresholds with jitter.
  for (int i = 0; i <= 400; ++i) {
    double x = i < 200 ? i / 100.0 : (400 - i) / 100.0;  // 0 .. 2 .. 0
    double jitter = (i % 2 ? 0.05 : -0.05);
    auto c = d.update(x + jitter, 1.0, 0.7);
    begins += c == FlexDetector::Change::Begin;
    ends += c == FlexDetector::Change::End;
  }
  EXPECT_EQ(begins, 1);
  EXPECT_EQ(ends, 1);
}
