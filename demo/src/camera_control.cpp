#include "camera_control.hpp"

#include <algorithm>
#include <cmath>

#include <imgui.h>

#include "render_adapter.hpp"

namespace demo {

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
