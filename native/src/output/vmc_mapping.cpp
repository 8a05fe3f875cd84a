#include "output/vmc_mapping.hpp"

#include <cmath>

#include "filter/conventions.hpp"
#include "skeleton/hand_model.hpp"

namespace steadyhand::output {

using Eigen::Quaterniond;
using Eigen::Vector3d;

const std::array<VmcBone, kVmcBones> kVmcBoneTable = {{
    {SH_SEGMENT_WRIST, SH_SEGMENT_NONE, "Hand"},
    {SH_SEGMENT_THUMB_METACARPAL, SH_SEGMENT_WRIST, "ThumbProximal"},
    {SH_SEGMENT_THUMB_PROXIMAL, SH_SEGMENT_THUMB_METACARPAL, "ThumbIntermediate"},
    {SH_SEGMENT_THUMB_DISTAL, SH_SEGMENT_THUMB_PROXIMAL, "ThumbDistal"},
    {SH_SEGMENT_INDEX_PROXIMAL, SH_SEGMENT_WRIST, "IndexProximal"},
    {SH_SEGMENT_INDEX_INTERMEDIATE, SH_SEGMENT_INDEX_PROXIMAL, "IndexIntermediate"},
    {SH_SEGMENT_INDEX_DISTAL, SH_SEGMENT_INDEX_INTERMEDIATE, "IndexDistal"},
    {SH_SEGMENT_MIDDLE_PROXIMAL, SH_SEGMENT_WRIST, "MiddleProximal"},
    {SH_SEGMENT_MIDDLE_INTERMEDIATE, SH_SEGMENT_MIDDLE_PROXIMAL, "MiddleIntermediate"},
    {SH_SEGMENT_MIDDLE_DISTAL, SH_SEGMENT_MIDDLE_INTERMEDIATE, "MiddleDistal"},
    {SH_SEGMENT_RING_PROXIMAL, SH_SEGMENT_WRIST, "RingProximal"},
    {SH_SEGMENT_RING_INTERMEDIATE, SH_SEGMENT_RING_PROXIMAL, "RingIntermediate"},
    {SH_SEGMENT_RING_DISTAL, SH_SEGMENT_RING_INTERMEDIATE, "RingDistal"},
    {SH_SEGMENT_LITTLE_PROXIMAL, SH_SEGMENT_WRIST, "LittleProximal"},
    {SH_SEGMENT_LITTLE_INTERMEDIATE, SH_SEGMENT_LITTLE_PROXIMAL, "LittleIntermediate"},
    {SH_SEGMENT_LITTLE_DISTAL, SH_SEGMENT_LITTLE_INTERMEDIATE, "LittleDistal"},
}};

std::string vmc_bone_name(sh_hand hand, int bone) {
  return std::string(hand == SH_HAND_LEFT ? "Left" : "Right") + kVmcBoneTable[bone].name;
}

Quaterniond vmc_rest_orientation(sh_hand hand, int segment) {
  // Our rest hand points along -Z with its back up; the T-pose turns it about +Y to point
  // along +X (right hand: -90 degrees) or -X (left hand: +90 degrees).
  const double yaw = hand == SH_HAND_LEFT ? M_PI / 2 : -M_PI / 2;
  return Quaterniond(Eigen::AngleAxisd(yaw, Vector3d::UnitY())) *
         skeleton::rest_relative_to_palm(hand, segment);
}

void vmc_local_poses(sh_hand hand, const sh_hand_pose& pose_yup,
                     std::array<VmcLocalPose, kVmcBones>& out) {
  // Each joint's rotation in the world since the T-pose: A = W * W_rest^-1.
  auto world_delta = [&](int segment) {
    return (from_sh(pose_yup.segments[segment].orientation).normalized() *
            vmc_rest_orientation(hand, segment).conjugate())
        .normalized();
  };
  for (int b = 0; b < kVmcBones; ++b) {
    const VmcBone& bone = kVmcBoneTable[b];
    const Quaterniond child = world_delta(bone.segment);
    Quaterniond local;
    Vector3d position;
    if (bone.parent == SH_SEGMENT_NONE) {
      local = child;
      position = Vector3d(hand == SH_HAND_LEFT ? -kForearmLength_m : kForearmLength_m, 0, 0);
    } else {
      const Quaterniond parent = world_delta(bone.parent);
      local = parent.conjugate() * child;
      position = parent.conjugate() * (from_sh(pose_yup.segments[bone.segment].position_m) -
                                       from_sh(pose_yup.segments[bone.parent].position_m));
    }
    if (local.w() < 0) local.coeffs() = -local.coeffs();  // one sign for the same rotation
    out[b].rotation = orientation_from_yup(local.normalized(), SH_CONVENTION_UNITY);
    out[b].position_m = position_from_yup(position, SH_CONVENTION_UNITY);
  }
}

}  // namespace steadyhand::output
