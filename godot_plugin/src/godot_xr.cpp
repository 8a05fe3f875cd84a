// steadyhand Godot 4 extension: XRHandTracker objects registered with XRServer (see godot_xr.hpp).
// SPDX-License-Identifier: MIT
#include "godot_xr.hpp"

#include <cstring>

namespace shgd {

namespace {

/// The resolved binds; `state` is 0 before the first lookup, 1 when all were found, -1 if not.
struct Binds {
  int state = 0;
  std::string why;
  GDExtensionObjectPtr server = nullptr;
  GDExtensionMethodBindPtr add_tracker = nullptr, remove_tracker = nullptr, get_tracker = nullptr,
                           set_tracker_name = nullptr, set_tracker_hand = nullptr,
                           set_pose = nullptr, invalidate_pose = nullptr,
                           set_has_tracking_data = nullptr, set_hand_tracking_source = nullptr,
                           set_hand_joint_flags = nullptr, set_hand_joint_transform = nullptr,
                           init_ref = nullptr, unreference = nullptr;
};
Binds g_binds;

constexpr const char* kHandTrackerClass = "XRHandTracker";
constexpr const char* kDefaultPose = "default";

GDExtensionMethodBindPtr bind(const PinnedMethod& m, std::string& missing) {
  StringName cls(m.cls), method(m.method);
  GDExtensionMethodBindPtr b = gd.classdb_get_method_bind(cls.cptr(), method.cptr(), m.hash);
  if (!b) {
    if (!missing.empty()) missing += ", ";
    (((missing += m.cls) += '.') += m.method) += " (hash " + std::to_string(m.hash) + ")";
  }
  return b;
}

void resolve() {
  Binds b;
  b.state = -1;
  if (!version_at_least(4, 3)) {
    b.why = "XRHandTracker exists from Godot 4.3 on; this is " + std::to_string(gd.major) + "." +
            std::to_string(gd.minor) + "." + std::to_string(gd.patch);
    g_binds = b;
    return;
  }
  StringName server_name("XRServer");
  b.server = gd.global_get_singleton(server_name.cptr());
  if (!b.server) {
    b.why = "the engine has no XRServer singleton (built without XR?)";
    g_binds = b;
    return;
  }
  std::string missing;
  b.add_tracker = bind(kXrServerAddTracker, missing);
  b.remove_tracker = bind(kXrServerRemoveTracker, missing);
  b.get_tracker = bind(kXrServerGetTracker, missing);
  b.set_tracker_name = bind(kXrTrackerSetTrackerName, missing);
  b.set_tracker_hand = bind(kXrPositionalTrackerSetTrackerHand, missing);
  b.set_pose = bind(kXrPositionalTrackerSetPose, missing);
  b.invalidate_pose = bind(kXrPositionalTrackerInvalidatePose, missing);
  b.set_has_tracking_data = bind(kXrHandTrackerSetHasTrackingData, missing);
  b.set_hand_tracking_source = bind(kXrHandTrackerSetHandTrackingSource, missing);
  b.set_hand_joint_flags = bind(kXrHandTrackerSetHandJointFlags, missing);
  b.set_hand_joint_transform = bind(kXrHandTrackerSetHandJointTransform, missing);
  b.init_ref = bind(kRefCountedInitRef, missing);
  b.unreference = bind(kRefCountedUnreference, missing);
  if (!missing.empty()) {
    b.why = "the engine lacks the method(s) " + missing;
    b.server = nullptr;
    g_binds = b;
    return;
  }
  b.state = 1;
  g_binds = b;
}

using Arg = GDExtensionConstTypePtr;

void call(GDExtensionMethodBindPtr m, GDExtensionObjectPtr self, const Arg* args,
          GDExtensionTypePtr ret = nullptr) {
  gd.object_method_bind_ptrcall(m, self, args, ret);
}

/// RefCounted.unreference, and the object freed when that was the last reference (what the
/// engine's Ref<T> destructor does).
void release(GDExtensionObjectPtr obj) {
  if (!obj) return;
  GDExtensionBool last = 0;
  call(g_binds.unreference, obj, nullptr, P(&last));
  if (last) gd.object_destroy(obj);
}

}  // namespace

bool xr_hand_trackers_available(std::string& why) {
  if (g_binds.state == 0) resolve();
  why = g_binds.why;
  return g_binds.state == 1;
}

void xr_reset() { g_binds = Binds{}; }

XrRegister xr_register_hand_tracker(const std::string& name, int64_t tracker_hand,
                                    GDExtensionObjectPtr& out) {
  out = nullptr;
  std::string why;
  if (!xr_hand_trackers_available(why)) return XrRegister::FAILED;
  StringName sname(name.c_str());

  // XRServer.get_tracker returns a Ref<XRTracker>: the slot receives one reference, ours to drop.
  GDExtensionObjectPtr existing = nullptr;
  {
    const Arg args[] = {sname.cptr()};
    call(g_binds.get_tracker, g_binds.server, args, P(&existing));
  }
  if (existing) {
    release(existing);
    return XrRegister::NAME_TAKEN;
  }

  StringName cls(kHandTrackerClass);
  GDExtensionObjectPtr obj = gd.classdb_construct_object(cls.cptr());
  if (!obj) return XrRegister::FAILED;
  // A new RefCounted starts with no reference; init_ref makes ours the first (Ref<T>(new T)).
  GDExtensionBool ok = 0;
  call(g_binds.init_ref, obj, nullptr, P(&ok));
  {
    const Arg args[] = {sname.cptr()};
    call(g_binds.set_tracker_name, obj, args);
  }
  {
    int64_t hand = tracker_hand;
    const Arg args[] = {P(&hand)};
    call(g_binds.set_tracker_hand, obj, args);
  }
  {
    int64_t source = kHandTrackingSourceUnobstructed;
    const Arg args[] = {P(&source)};
    call(g_binds.set_hand_tracking_source, obj, args);
  }
  {
    // Object and Ref<T> arguments travel as a pointer to the object pointer.
    const Arg args[] = {P(&obj)};
    call(g_binds.add_tracker, g_binds.server, args);
  }
  out = obj;
  return XrRegister::OK;
}

void xr_update_hand_tracker(GDExtensionObjectPtr tracker, const XrHandFrame& f) {
  if (!tracker || g_binds.state != 1) return;
  for (int j = 0; j < kHandJointCount; ++j) {
    int64_t joint = j;
    int64_t flags = f.flags[j];  // enums and bitfields travel as int64
    const Arg flag_args[] = {P(&joint), P(&flags)};
    call(g_binds.set_hand_joint_flags, tracker, flag_args);
    float xform[12];
    std::memcpy(xform, f.joints[j], sizeof xform);
    const Arg xform_args[] = {P(&joint), P(xform)};
    call(g_binds.set_hand_joint_transform, tracker, xform_args);
  }
  GDExtensionBool has_data = f.has_tracking_data ? 1 : 0;
  {
    const Arg args[] = {P(&has_data)};
    call(g_binds.set_has_tracking_data, tracker, args);
  }
  StringName pose(kDefaultPose);
  if (f.has_tracking_data) {
    // The palm is the tracker's "default" pose: an XRNode3D on this tracker follows it.
    float xform[12];
    std::memcpy(xform, f.joints[0], sizeof xform);
    float zero_linear[3] = {0, 0, 0}, zero_angular[3] = {0, 0, 0};
    int64_t confidence = f.confidence;
    const Arg args[] = {pose.cptr(), P(xform), P(zero_linear), P(zero_angular), P(&confidence)};
    call(g_binds.set_pose, tracker, args);
  } else {
    const Arg args[] = {pose.cptr()};
    call(g_binds.invalidate_pose, tracker, args);
  }
}

void xr_unregister_hand_tracker(GDExtensionObjectPtr& tracker) {
  if (!tracker) return;
  if (g_binds.state == 1) {
    const Arg args[] = {P(&tracker)};
    call(g_binds.remove_tracker, g_binds.server, args);
    release(tracker);
  }
  tracker = nullptr;
}

}  // namespace shgd
