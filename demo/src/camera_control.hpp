// The panes' camera: fixed by --camera (the tests' documented look-at), or framing the hand
// (its box a good part of the pane's height) and following it smoothly; drag orbits, the
// wheel zooms, in both cases.
#pragma once

#include "math3d.hpp"
#include "steadyhand/steadyhand.h"

namespace demo {

class CameraControl {
 public:
  /// fixed: keep `initial` (only the mouse moves it); else frame the hand, and follow it
  /// when `follow` (otherwise frame it once).
  CameraControl(const OrbitCamera& initial, bool fixed, bool follow);
  /// Drag to orbit, wheel to zoom, unless an ImGui window wants the mouse.
  void mouse();
  /// Frames the union of the poses' boxes (null entries skipped) for a pane of `aspect`.
  void update(const sh_hand_pose* const* poses, int count, float aspect, float dt_s);
  const OrbitCamera& camera() const { return camera_; }
  bool following() const { return !fixed_ && follow_; }
  void set_follow(bool on) { follow_ = on; }

  /// The part of the pane's height (or width, when tighter) the hand's box fills when framed,
  /// and the least part of the height its joints span (narrow panes, a hand seen edge-on: the
  /// camera comes closer, the joints spanning at most kMaxWidth of the width).
  static constexpr float kFraction = 0.6f;
  static constexpr float kMinHeight = 0.36f;
  static constexpr float kMaxWidth = 0.85f;

 private:
  OrbitCamera camera_;
  bool fixed_, follow_;
  bool framed_ = false;
  float zoom_ = 1.0f;  // the wheel's factor on the framed distance
};

}  // namespace demo
