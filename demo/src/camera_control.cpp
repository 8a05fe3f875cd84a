#include "camera_control.hpp"

#include <algorithm>
#include <cmath>

#include <imgui.h>

#include "render_adapter.hpp"

namespace demo {
namespace {

/// The part of the view's height the box's projection spans with `camera`.
float height_fraction(const OrbitCamera& camera, V3 lo, V3 hi, float aspect) {
  M4 vp = camera.projection(aspect) * camera.view();
  float y0 = 1e9f, y1 = -1e9f;
  for (int i = 0; i < 8; ++i) {
    V3 c{(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z};
    float y = vp.at(1, 0) * c.x + vp.at(1, 1) * c.y + vp.at(1, 2) * c.z + vp.at(1, 3);
    float w = vp.at(3, 0) * c.x + vp.at(3, 1) * c.y + vp.at(3, 2) * c.z + vp.at(3, 3);
    if (w <= 1e-6f) continue;
    y0 = std::min(y0, y / w);
    y1 = std::max(y1, y / w);
  }
  return y1 > y0 ? (y1 - y0) / 2 : 0.0f;
}

}  // namespace

CameraControl::CameraControl(const OrbitCamera& initial, bool fixed, bool follow)
    : camera_(initial), fixed_(fixed), follow_(follow) {}

void CameraControl::mouse() {
  ImGuiIO& io = ImGui::GetIO();
  if (io.WantCaptureMouse) return;
  if (ImGui::IsMouseDragging(ImGuiMouseButton_Left)) {
    camera_.yaw_deg -= io.MouseDelta.x * 0.3f;
    camera_.pitch_deg = std::clamp(camera_.pitch_deg + io.MouseDelta.y * 0.3f, -89.0f, 89.0f);
  }
  if (io.MouseWheel != 0) {
    float f = std::pow(0.9f, io.MouseWheel);
    if (fixed_)
      camera_.distance_m = std::clamp(camera_.distance_m * f, 0.1f, 20.0f);
    else
      zoom_ = std::clamp(zoom_ * f, 0.1f, 20.0f);
  }
}

void CameraControl::update(const sh_hand_pose* const* poses, int count, float aspect, float dt_s) {
  if (fixed_ || (framed_ && !follow_)) return;
  V3 lo, hi;
  bool any = false;
  for (int i = 0; i < count; ++i) {
    V3 a, b;
    if (!poses[i] || !pose_bounds(*poses[i], &a, &b)) continue;
    if (!any) lo = a, hi = b;
    any = true;
    lo = {std::min(lo.x, a.x), std::min(lo.y, a.y), std::min(lo.z, a.z)};
    hi = {std::max(hi.x, b.x), std::max(hi.y, b.y), std::max(hi.z, b.z)};
  }
  if (!any) return;
  OrbitCamera want = camera_;
  frame_box(&want, lo, hi, aspect, kFraction);
  // A pane narrower than the hand: let the box fill more of the width (up to 90 %) so that
  // it still spans kMinHeight of the height.
  float hf = height_fraction(want, lo, hi, aspect);
  if (hf > 0 && hf < kMinHeight)
    frame_box(&want, lo, hi, aspect, std::min(0.9f, kFraction * kMinHeight / hf));
  want.distance_m *= zoom_;
  if (!framed_) {
    camera_ = want;  // the first view of the hand: at once
    framed_ = true;
    return;
  }
  // Follow smoothly: close 1 - e^(-dt/0.35 s) of the gap each frame.
  float k = 1.0f - std::exp(-std::max(0.0f, dt_s) / 0.35f);
  camera_.target = camera_.target + (want.target - camera_.target) * k;
  camera_.distance_m += (want.distance_m - camera_.distance_m) * k;
}

}  // namespace demo
