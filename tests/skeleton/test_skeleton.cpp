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

/// Binds segment `s` of `in` with orientation q (Y-up).
void measure(HandInput& in, int s, const Quaterniond& q) {
  in.segments[s].valid = true;
  in.segments[s].orientation = q;
  in.segments[s].timestamp_ns = 100;
  in.segments[s].sequence = 1;
}

double angle_between(const Quaterniond& a, const Quaterniond& b) {
  return rotation_angle(a.conjugate() * b);
}

struct Finger {
  int proximal, intermediate, distal;
};
constexpr Finger kFingers[] = {
    {SH_SEGMENT_INDEX_PROXIMAL, SH_SEGMENT_INDEX_INTERMEDIATE, SH_SEGMENT_INDEX_DISTAL},
    {SH_SEGMENT_MIDDLE_PROXIMAL, SH_SEGMENT_MIDDLE_INTERMEDIATE, SH_SEGMENT_MIDDLE_DISTAL},
    {SH_SEGMENT_RING_PROXIMAL, SH_SEGMENT_RING_INTERMEDIATE, SH_SEGMENT_RING_DISTAL},
    {SH_SEGMENT_LITTLE_PROXIMAL, SH_SEGMENT_LITTLE_INTERMEDIATE, SH_SEGMENT_LITTLE_DISTAL}};

constexpr uint32_t kTrackedFlag = SH_POSE_ORIENTATION_TRACKED;
constexpr uint32_t kInferredFlag = SH_POSE_INFERRED;

/// A turned palm and, on every finger, a flexed proximal and intermediate (and a little
/// twist, as a real sensor would see).
HandInput turned_hand_with_flexed_fingers(sh_hand hand) {
  HandInput in = flat_hand(hand);
  Quaterniond palm(Eigen::AngleAxisd(0.6, Vector3d(0.3, 1.0, -0.2).normalized()));
  measure(in, SH_SEGMENT_PALM, palm);
  double k = 0;
  for (const Finger& f : kFingers) {
    Quaterniond prox = palm * flexion_rotation(0.3 + 0.1 * k);
    Quaterniond inter = prox * flexion_rotation(0.8 - 0.1 * k) *
                        Quaterniond(Eigen::AngleAxisd(0.05, Vector3d::UnitZ()));
    measure(in, f.proximal, prox);
    measure(in, f.intermediate, inter);
    k += 1;
  }
  return in;
}

}  // namespace

TEST(Skeleton, AMeasuredDistalIsTakenAsMeasured) {
  for (sh_hand hand : {SH_HAND_RIGHT, SH_HAND_LEFT}) {
    HandInput in = turned_hand_with_flexed_fingers(hand);
    for (const Finger& f : kFingers) {
      // Flexed by 0.3 from its intermediate, not 2/3 of the PIP, and a little turned.
      Quaterniond distal = in.segments[f.intermediate].orientation * flexion_rotation(0.3) *
                           Quaterniond(Eigen::AngleAxisd(0.04, Vector3d::UnitY()));
      measure(in, f.distal, distal);
    }
    HandOutput out;
    solve_hand(in, out);
    for (const Finger& f : kFingers) {
      const JointPose& d = out.joints[f.distal];
      EXPECT_LT(angle_between(d.orientation, in.segments[f.distal].orientation), 1e-9) << f.distal;
      EXPECT_TRUE(d.flags & kTrackedFlag) << f.distal;
      EXPECT_FALSE(d.flags & kInferredFlag) << f.distal;
      // The tip continues the measured distal.
      EXPECT_LT(angle_between(out.joints[f.distal + 1].orientation, d.orientation), 1e-9);
    }
  }
}

TEST(Skeleton, ADistalWithoutAChannelBendsTwoThirdsOfItsMeasuredIntermediate) {
  HandInput in = turned_hand_with_flexed_fingers(SH_HAND_RIGHT);
  HandOutput out;
  solve_hand(in, out);
  for (const Finger& f : kFingers) {
    const Quaterniond& prox = in.segments[f.proximal].orientation;
    const Quaterniond& inter = in.segments[f.intermediate].orientation;
    Quaterniond expected = inter * flexion_rotation(kDistalCoupling * flexion_angle(prox, inter));
    const JointPose& d = out.joints[f.distal];
    EXPECT_LT(angle_between(d.orientation, expected), 1e-9) << f.distal;
    EXPECT_TRUE(d.flags & kInferredFlag) << f.distal;
    EXPECT_FALSE(d.flags & kTrackedFlag) << f.distal;
  }
  // Without a measured intermediate there is nothing to couple: the distal rests straight.
  in.segments[SH_SEGMENT_MIDDLE_INTERMEDIATE] = SegmentInput{};
  solve_hand(in, out);
  EXPECT_LT(angle_between(out.joints[SH_SEGMENT_MIDDLE_DISTAL].orientation,
                          in.segments[SH_SEGMENT_MIDDLE_PROXIMAL].orientation),
            1e-9);
  EXPECT_TRUE(out.joints[SH_SEGMENT_MIDDLE_DISTAL].flags & kInferredFlag);
  EXPECT_TRUE(out.joints[SH_SEGMENT_MIDDLE_INTERMEDIATE].flags & kInferredFlag);
}

TEST(Skeleton, TheThumbMetacarpalIsMeasuredWhenBound) {
  for (sh_hand hand : {SH_HAND_RIGHT, SH_HAND_LEFT}) {
    HandInput in = turned_hand_with_flexed_fingers(hand);
    const Quaterniond& palm = in.segments[SH_SEGMENT_PALM].orientation;
    HandOutput out;
    solve_hand(in, out);
    const JointPose* mc = &out.joints[SH_SEGMENT_THUMB_METACARPAL];
    EXPECT_LT(angle_between(mc->orientation,
                            palm * rest_relative_to_palm(hand, SH_SEGMENT_THUMB_METACARPAL)),
              1e-9);
    EXPECT_TRUE(mc->flags & kInferredFlag);
    // Bound: the thumb's three segments take their channels.
    Quaterniond q_mc = palm * rest_relative_to_palm(hand, SH_SEGMENT_THUMB_METACARPAL) *
                       flexion_rotation(0.4) *
                       Quaterniond(Eigen::AngleAxisd(0.2, Vector3d::UnitZ()));
    Quaterniond q_prox = q_mc * flexion_rotation(0.3);
    Quaterniond q_distal = q_prox * flexion_rotation(0.5);
    measure(in, SH_SEGMENT_THUMB_METACARPAL, q_mc);
    measure(in, SH_SEGMENT_THUMB_PROXIMAL, q_prox);
    measure(in, SH_SEGMENT_THUMB_DISTAL, q_distal);
    solve_hand(in, out);
    for (int s :
         {SH_SEGMENT_THUMB_METACARPAL, SH_SEGMENT_THUMB_PROXIMAL, SH_SEGMENT_THUMB_DISTAL}) {
      EXPECT_LT(angle_between(out.joints[s].orientation, in.segments[s].orientation), 1e-9) << s;
      EXPECT_TRUE(out.joints[s].flags & kTrackedFlag) << s;
      EXPECT_FALSE(out.joints[s].flags & kInferredFlag) << s;
    }
    EXPECT_LT(angle_between(out.joints[SH_SEGMENT_THUMB_TIP].orientation, q_distal), 1e-9);
  }
}

TEST(Skeleton, FingerMetacarpalsFollowThePalm) {
  HandInput in = turned_hand_with_flexed_fingers(SH_HAND_LEFT);
  const Quaterniond& palm = in.segments[SH_SEGMENT_PALM].orientation;
  HandOutput out;
  solve_hand(in, out);
  for (int s : {SH_SEGMENT_INDEX_METACARPAL, SH_SEGMENT_MIDDLE_METACARPAL,
                SH_SEGMENT_RING_METACARPAL, SH_SEGMENT_LITTLE_METACARPAL}) {
    EXPECT_LT(angle_between(out.joints[s].orientation, palm), 1e-9) << s;
    EXPECT_TRUE(out.joints[s].flags & kTrackedFlag) << s;  // as tracked as the palm
    EXPECT_FALSE(out.joints[s].flags & kInferredFlag) << s;
  }
  // An untracked palm: the metacarpals are no more tracked than it is.
  in.segments[SH_SEGMENT_PALM] = SegmentInput{};
  solve_hand(in, out);
  EXPECT_FALSE(out.joints[SH_SEGMENT_MIDDLE_METACARPAL].flags & kTrackedFlag);
}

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
