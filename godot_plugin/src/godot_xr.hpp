// steadyhand Godot 4 extension: XRHandTracker objects registered with XRServer (Godot 4.3+).
// SPDX-License-Identifier: MIT
//
// The engine's XR classes are reached through its published class API: each method through
// classdb_get_method_bind with the method bind hash of extension_api.json, called with
// object_method_bind_ptrcall. The hashes are pinned below; tests/bindings/godot/
// check_xr_hashes.py checks each against extension_api.json of Godot 4.3 and 4.4 (the
// gdextension-api crate's copies, put beside the header by tools/fetch-godot-header.sh).
// They are the same in 4.3 and 4.4; 4.2 has no XRHandTracker (and other XRServer hashes), so
// nothing here is looked up on an engine older than 4.3.
//
// Like godot_glue, this file knows how engine values are built; the tracker node hands it
// plain values (packed Transform3D floats, HandJointFlags) per frame.
#pragma once

#include <cstdint>
#include <string>

#include "godot_glue.hpp"

namespace shgd {

/// A method of Godot's class API: the class that declares it, its name, its bind hash.
struct PinnedMethod {
  const char* cls;
  const char* method;
  int64_t hash;
};

// Pinned from extension_api.json (Godot 4.3 and 4.4: identical).
inline constexpr PinnedMethod kXrServerAddTracker{"XRServer", "add_tracker", 684804553};
inline constexpr PinnedMethod kXrServerRemoveTracker{"XRServer", "remove_tracker", 684804553};
inline constexpr PinnedMethod kXrServerGetTracker{"XRServer", "get_tracker", 147382240};
inline constexpr PinnedMethod kXrTrackerSetTrackerName{"XRTracker", "set_tracker_name", 3304788590};
inline constexpr PinnedMethod kXrPositionalTrackerSetTrackerHand{"XRPositionalTracker",
                                                                 "set_tracker_hand", 3904108980};
inline constexpr PinnedMethod kXrPositionalTrackerSetPose{"XRPositionalTracker", "set_pose",
                                                          3451230163};
inline constexpr PinnedMethod kXrPositionalTrackerInvalidatePose{"XRPositionalTracker",
                                                                 "invalidate_pose", 3304788590};
inline constexpr PinnedMethod kXrHandTrackerSetHasTrackingData{"XRHandTracker",
                                                               "set_has_tracking_data", 2586408642};
inline constexpr PinnedMethod kXrHandTrackerSetHandTrackingSource{
    "XRHandTracker", "set_hand_tracking_source", 2958308861};
inline constexpr PinnedMethod kXrHandTrackerSetHandJointFlags{"XRHandTracker",
                                                              "set_hand_joint_flags", 3028437365};
inline constexpr PinnedMethod kXrHandTrackerSetHandJointTransform{
    "XRHandTracker", "set_hand_joint_transform", 2529959613};
inline constexpr PinnedMethod kRefCountedInitRef{"RefCounted", "init_ref", 2240911060};
inline constexpr PinnedMethod kRefCountedUnreference{"RefCounted", "unreference", 2240911060};

// Enum values of the same API (extension_api.json, 4.3 and 4.4).
constexpr int64_t kTrackerHandLeft = 1;                 // XRPositionalTracker.TRACKER_HAND_LEFT
constexpr int64_t kTrackerHandRight = 2;                // XRPositionalTracker.TRACKER_HAND_RIGHT
constexpr int64_t kHandTrackingSourceUnobstructed = 1;  // XRHandTracker.HAND_TRACKING_SOURCE_...
constexpr int kHandJointCount = 26;                     // XRHandTracker.HAND_JOINT_MAX
constexpr uint32_t kJointOrientationValid = 1;          // XRHandTracker.HandJointFlags
constexpr uint32_t kJointOrientationTracked = 2;
constexpr uint32_t kJointPositionValid = 4;
constexpr uint32_t kJointPositionTracked = 8;
constexpr int64_t kConfidenceLow = 1;   // XRPose.XR_TRACKING_CONFIDENCE_LOW
constexpr int64_t kConfidenceHigh = 2;  // XRPose.XR_TRACKING_CONFIDENCE_HIGH

/// One frame of one hand in XRHandTracker's terms.
struct XrHandFrame {
  bool has_tracking_data = false;
  float joints[kHandJointCount][12] = {};  // packed Transform3D per HandJoint
  uint32_t flags[kHandJointCount] = {};    // HandJointFlags per HandJoint
  int64_t confidence = kConfidenceLow;     // of the "default" pose (the palm)
};

/// Whether this engine can take hand trackers: 4.3+, an XRServer singleton, every pinned
/// method bind found. Resolved once per library load; on false, `why` says what is missing.
bool xr_hand_trackers_available(std::string& why);
/// Forgets the resolved binds (library deinitialization).
void xr_reset();

enum class XrRegister { OK, NAME_TAKEN, FAILED };

/// Creates an XRHandTracker named `name` for `tracker_hand` (kTrackerHandLeft/Right) and adds
/// it to XRServer, unless XRServer already has a tracker of that name (NAME_TAKEN: nothing is
/// created or replaced). On OK, `out` holds one reference, released by xr_unregister.
XrRegister xr_register_hand_tracker(const std::string& name, int64_t tracker_hand,
                                    GDExtensionObjectPtr& out);
/// Writes one frame: every joint's flags and transform, has_tracking_data, and the "default"
/// pose (the palm) or its invalidation.
void xr_update_hand_tracker(GDExtensionObjectPtr tracker, const XrHandFrame& frame);
/// Removes the tracker from XRServer and drops our reference; `tracker` becomes NULL.
void xr_unregister_hand_tracker(GDExtensionObjectPtr& tracker);

}  // namespace shgd
