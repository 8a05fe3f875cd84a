// The VMC mapping (docs/vmc.md): bone names and order, identity at the T-pose, the axis and
// sign of a finger curl per hand in Unity's frame, local positions, and the same datagrams
// whatever the tracker's convention.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "filter/conventions.hpp"
#include "output/frame_encoder.hpp"
#include "output/vmc_mapping.hpp"
#include "vmc_test_poses.hpp"

using namespace steadyhand;
using namespace steadyhand::output;
using steadyhand::output::testing::tpose_hand;

namespace {

void expect_quat(const Eigen::Quaterniond& q, double x, double y, double z, double w,
                 const std::string& what) {
  EXPECT_NEAR(q.x(), x, 1e-6) << what;
  EXPECT_NEAR(q.y(), y, 1e-6) << what;
  EXPECT_NEAR(q.z(), z, 1e-6) << what;
  EXPECT_NEAR(q.w(), w, 1e-6) << what;
}

const double kS = std::sqrt(0.5);

}  // namespace

TEST(VmcMapping, SixteenUnityBonesPerHandParentsFirst) {
  std::set<std::string> names;
  for (int b = 0; b < kVmcBones; ++b) {
    names.insert(vmc_bone_name(SH_HAND_LEFT, b));
    names.insert(vmc_bone_name(SH_HAND_RIGHT, b));
    const VmcBone& bone = kVmcBoneTable[b];
    if (bone.parent != SH_SEGMENT_NONE) {
      bool parent_before = false;
      for (int p = 0; p < b; ++p) parent_before |= kVmcBoneTable[p].segment == bone.parent;
      EXPECT_TRUE(parent_before) << bone.name;
    }
  }
  EXPECT_EQ(names.size(), 32u);
  for (const char* n : {"LeftHand", "RightHand", "LeftThumbProximal", "RightThumbDistal",
                        "LeftIndexIntermediate", "RightLittleDistal", "RightRingProximal"}) {
    EXPECT_TRUE(names.count(n)) << n;
  }
  EXPECT_EQ(kVmcBoneTable[1].segment, SH_SEGMENT_THUMB_METACARPAL);  // -> ThumbProximal
}

TEST(VmcMapping, TheTPoseIsTheIdentityOnEveryBoneOfBothHands) {
  for (sh_hand hand : {SH_HAND_LEFT, SH_HAND_RIGHT}) {
    std::array<VmcLocalPose, kVmcBones> local;
    vmc_local_poses(hand, tpose_hand(hand), local);
    for (int b = 0; b < kVmcBones; ++b) {
      expect_quat(local[b].rotation, 0, 0, 0, 1, vmc_bone_name(hand, b));
    }
  }
}

TEST(VmcMapping, AFlatHandPointingForwardTurnsOnlyTheHandBone) {
  // Palm identity: our rest hand, fingers toward -Z (forward), back up.
  for (sh_hand hand : {SH_HAND_LEFT, SH_HAND_RIGHT}) {
    sh_hand_pose p = tpose_hand(hand);
    const Eigen::Quaterniond to_forward = vmc_rest_orientation(hand, SH_SEGMENT_PALM).conjugate();
    for (sh_pose& s : p.segments) s.orientation = to_sh(to_forward * from_sh(s.orientation));
    std::array<VmcLocalPose, kVmcBones> local;
    vmc_local_poses(hand, p, local);
    for (int b = 1; b < kVmcBones; ++b) {
      expect_quat(local[b].rotation, 0, 0, 0, 1, vmc_bone_name(hand, b));
    }
    // The right hand turns from +X to forward (+Z in Unity): -90 degrees about Unity's +Y;
    // the left hand from -X: +90 degrees.
    const double sign = hand == SH_HAND_RIGHT ? -1 : 1;
    expect_quat(local[0].rotation, 0, sign * kS, 0, kS, vmc_bone_name(hand, 0));
  }
}

TEST(VmcMapping, AnIndexCurlIsAboutUnityZNegativeForTheRightHandPositiveForTheLeft) {
  for (sh_hand hand : {SH_HAND_LEFT, SH_HAND_RIGHT}) {
    std::array<VmcLocalPose, kVmcBones> local;
    vmc_local_poses(hand, tpose_hand(hand, M_PI / 2), local);
    const double sign = hand == SH_HAND_RIGHT ? -1 : 1;
    for (int b = 0; b < kVmcBones; ++b) {
      const std::string name = vmc_bone_name(hand, b);
      if (kVmcBoneTable[b].segment == SH_SEGMENT_INDEX_PROXIMAL) {
        expect_quat(local[b].rotation, 0, 0, sign * kS, kS, name);
      } else {
        expect_quat(local[b].rotation, 0, 0, 0, 1, name);  // the rest follows, unbent
      }
    }
    // The curled finger's tip side points down: the intermediate joint sits below the
    // proximal one in the world, along the proximal bone in its parent's (rest) frame.
    const double len = skeleton::default_geometry(hand).bone_length_m[SH_SEGMENT_INDEX_PROXIMAL];
    const Eigen::Vector3d& inter = local[5].position_m;  // IndexIntermediate under IndexProximal
    ASSERT_EQ(kVmcBoneTable[5].segment, SH_SEGMENT_INDEX_INTERMEDIATE);
    EXPECT_NEAR(inter.norm(), len, 1e-6);
    EXPECT_NEAR(inter.x(), (hand == SH_HAND_RIGHT ? 1 : -1) * len, 1e-6);
  }
}

TEST(VmcMapping, TheHandBoneSitsAForearmFromTheLowerArm) {
  std::array<VmcLocalPose, kVmcBones> local;
  vmc_local_poses(SH_HAND_RIGHT, tpose_hand(SH_HAND_RIGHT), local);
  EXPECT_NEAR(local[0].position_m.x(), kForearmLength_m, 1e-9);
  vmc_local_poses(SH_HAND_LEFT, tpose_hand(SH_HAND_LEFT), local);
  EXPECT_NEAR(local[0].position_m.x(), -kForearmLength_m, 1e-9);
}

TEST(VmcMapping, TheDatagramsDoNotDependOnTheTrackersConvention) {
  OutputConfig config;
  FrameEncoder yup_encoder(config), other_encoder(config);
  OutputFrame yup;
  yup.hands[SH_HAND_LEFT] = tpose_hand(SH_HAND_LEFT, 0.3);
  yup.hands[SH_HAND_RIGHT] = tpose_hand(SH_HAND_RIGHT, 1.1);
  std::array<osc::Writer, kMaxPackets> a, b;
  const int n = yup_encoder.encode(yup, a);
  ASSERT_EQ(n, 3);
  for (sh_convention c : {SH_CONVENTION_UNITY, SH_CONVENTION_ENU}) {
    OutputFrame f = yup;
    f.convention = c;
    for (sh_hand_pose& h : f.hands) {
      for (sh_pose& s : h.segments) {
        s.orientation = to_sh(orientation_from_yup(from_sh(s.orientation), c));
        s.position_m = to_sh(position_from_yup(from_sh(s.position_m), c));
      }
    }
    ASSERT_EQ(other_encoder.encode(f, b), n);
    for (int i = 0; i < n; ++i) {
      std::vector<osc::Message> ma, mb;
      osc::decode(a[i].data(), a[i].size(), ma);
      osc::decode(b[i].data(), b[i].size(), mb);
      ASSERT_EQ(ma.size(), mb.size());
      for (size_t m = 0; m < ma.size(); ++m) {
        ASSERT_EQ(ma[m].address, mb[m].address);
        for (size_t k = 0; k < ma[m].args.size(); ++k) {
          if (ma[m].args[k].tag == 'f') {
            EXPECT_NEAR(ma[m].args[k].f, mb[m].args[k].f, 2e-6) << ma[m].address << " " << k;
          }
        }
      }
    }
  }
}

TEST(VmcMapping, ATickIsOneBundlePerActiveHandThenTheStatusBundle) {
  OutputConfig config;
  FrameEncoder enc(config);
  OutputFrame f;
  f.timetag = 0x0123456789abcdefull;
  f.elapsed_s = 2.5;
  f.hands[SH_HAND_RIGHT] = tpose_hand(SH_HAND_RIGHT);  // the left hand is inactive
  std::array<osc::Writer, kMaxPackets> p;
  ASSERT_EQ(enc.encode(f, p), 2);
  std::vector<osc::Message> bones, status;
  osc::decode(p[0].data(), p[0].size(), bones);
  osc::decode(p[1].data(), p[1].size(), status);
  ASSERT_EQ(bones.size(), 16u);
  for (int b = 0; b < kVmcBones; ++b) {
    EXPECT_EQ(bones[b].address, "/VMC/Ext/Bone/Pos");
    EXPECT_EQ(bones[b].args[0].s, vmc_bone_name(SH_HAND_RIGHT, b));
    EXPECT_EQ(bones[b].timetag, f.timetag);
  }
  ASSERT_EQ(status.size(), 3u);
  EXPECT_EQ(status[0].address, "/VMC/Ext/Tra/Pos");
  EXPECT_EQ(status[0].args[0].s, "steadyhand_right_wrist");
  EXPECT_NEAR(status[0].args[1].f, 0.4f, 1e-6);  // Unity x = x
  EXPECT_NEAR(status[0].args[3].f, 0.2f, 1e-6);  // Unity z = -z
  EXPECT_EQ(status[1].address, "/VMC/Ext/OK");
  EXPECT_EQ(status[1].args[0].i, 1);
  EXPECT_EQ(status[1].args[3].i, 1);  // the wrist orientation is tracked and fresh
  EXPECT_EQ(status[2].address, "/VMC/Ext/T");
  EXPECT_FLOAT_EQ(status[2].args[0].f, 2.5f);

  // Nothing active: only the status bundle, OK loaded 0.
  OutputFrame none;
  ASSERT_EQ(enc.encode(none, p), 1);
  std::vector<osc::Message> idle;
  osc::decode(p[0].data(), p[0].size(), idle);
  ASSERT_EQ(idle.size(), 2u);
  EXPECT_EQ(idle[0].address, "/VMC/Ext/OK");
  EXPECT_EQ(idle[0].args[0].i, 0);
}

TEST(PlainOsc, OneMessagePerSegmentAndOneForTheHand) {
  OutputConfig config;
  config.protocol = Protocol::kOsc;
  config.prefix = "/glove";
  FrameEncoder enc(config);
  OutputFrame f;
  f.hands[SH_HAND_LEFT] = tpose_hand(SH_HAND_LEFT, 0.5);
  f.hands[SH_HAND_LEFT].segments[SH_SEGMENT_INDEX_TIP].timestamp_ns = 1234567890123LL;
  std::array<osc::Writer, kMaxPackets> p;
  ASSERT_EQ(enc.encode(f, p), 1);
  std::vector<osc::Message> m;
  osc::decode(p[0].data(), p[0].size(), m);
  ASSERT_EQ(m.size(), 27u);
  EXPECT_EQ(m[SH_SEGMENT_INDEX_TIP].address, "/glove/left/index_tip");
  EXPECT_EQ(m[SH_SEGMENT_INDEX_TIP].tags, "fffffffih");
  const sh_pose& want = f.hands[SH_HAND_LEFT].segments[SH_SEGMENT_INDEX_TIP];
  EXPECT_EQ(m[SH_SEGMENT_INDEX_TIP].args[0].f, want.position_m.x);
  EXPECT_EQ(m[SH_SEGMENT_INDEX_TIP].args[6].f, want.orientation.w);
  EXPECT_EQ(m[SH_SEGMENT_INDEX_TIP].args[7].i, static_cast<int32_t>(want.flags));
  EXPECT_EQ(m[SH_SEGMENT_INDEX_TIP].args[8].h, 1234567890123LL);
  EXPECT_EQ(m[26].address, "/glove/left/hand");
  EXPECT_EQ(m[26].tags, "ifh");
}
