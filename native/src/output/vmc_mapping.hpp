// The VMC protocol's view of a hand (docs/vmc.md): the 16 Unity humanoid bones of each hand —
// the hand itself and 15 finger bones — with rotations local to the humanoid parent bone,
// against a VRM-normalised T-pose rest skeleton (every bone's rotation is the identity at
// rest; the avatar faces -Z of the tracker's right-handed Y-up frame, i.e. magnetic north
// before heading alignment; the arms point along ±X), in Unity's frame (left-handed, Y up).
// Pure functions of a hand pose; the pose output stage calls them on every tick.
#pragma once

#include <array>
#include <string>

#include <Eigen/Geometry>

#include "steadyhand/steadyhand.h"

namespace steadyhand::output {

constexpr int kVmcBones = 16;

struct VmcBone {
  sh_segment segment;  ///< our joint whose pose drives the bone
  sh_segment parent;   ///< the joint of the humanoid parent bone; NONE for the hand
  const char* name;    ///< the bone name without "Left"/"Right" ("IndexProximal")
};

/// The hand first, then thumb, index, middle, ring, little; within a finger proximal to
/// distal (parents before children). Our thumb_metacarpal drives Unity's ThumbProximal, our
/// thumb_proximal ThumbIntermediate; finger metacarpals and tips have no humanoid bone.
extern const std::array<VmcBone, kVmcBones> kVmcBoneTable;

/// "LeftIndexProximal", the Unity HumanBodyBones name (case-sensitive).
std::string vmc_bone_name(sh_hand hand, int bone);

/// A joint's rest orientation (joint frame -> right-handed Y-up) in the T-pose: the hand's
/// fingers along +X (right hand) or -X (left hand), the back of the hand up, the thumb at
/// the skeleton's rest angle.
Eigen::Quaterniond vmc_rest_orientation(sh_hand hand, int segment);

/// One bone's local pose in Unity's frame: position relative to the parent bone's origin in
/// the parent's frame (metres), rotation relative to the parent bone.
struct VmcLocalPose {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
};

/// The hand bone's position relative to the lower arm: a 0.25 m forearm along the arm in the
/// T-pose (we track no forearm; receivers that apply bone positions keep the hand in place).
constexpr double kForearmLength_m = 0.25;

/// The 16 bones' local poses from a hand pose in the right-handed Y-up frame (every joint's
/// orientation valid). A joint at its rest pose relative to its humanoid parent gives the
/// identity rotation; the hand bone's rotation is the wrist's world rotation from the T-pose
/// (its parent, the lower arm, taken at rest).
void vmc_local_poses(sh_hand hand, const sh_hand_pose& pose_yup,
                     std::array<VmcLocalPose, kVmcBones>& out);

}  // namespace steadyhand::output
