#include "camera_control.hpp"

#include <algorithm>
#include <cmath>

#include <imgui.h>

#include "hand_shapes.hpp"

namespace demo {
namespace {

/// The parts of the view's width and height the hands' joints span with `camera` (the drawn
/// hand, not its box: a box's corners project well beyond a hand seen at an angle).
void joint_extent(const OrbitCamera& camera, const sh_hand_pose* const* poses, int count,
                  float aspect, float* width_fraction, float* height_fraction) {
  M4 vp = camera.projection(aspect) * camera.view();
  float x0 = 1e9f, x1 = -1e9f, y0 = 1e9f, y1 = -1e9f;
  for (int i = 0; i < count; ++i) {
    if (!poses[i]) continue;
    for (const sh_pose& j : poses[i]->segments) {
      if (!(j.flags & SH_POSE_POSITION_VALID)) continue;
      const sh_vec3& c = j.position_m;
      float x = vp.at(0, 0) * c.x + vp.at(0, 1) * c.y + vp.at(0, 2) * c.z + vp.at(0, 3);
      float y = vp.at(1, 0) * c.x + vp.at(1, 1) * c.y + vp.at(1, 2) * c.z + vp.at(1, 3);
      float w = vp.at(3, 0) * c.x + vp.at(3, 1) * c.y + vp.at(3, 2) * c.z + vp.at(3, 3);
      if (w <= 1e-6f) continue;
      x0 = std::min(x0, x / w);
      x1 = std::max(x1, x / w);
      y0 = std::min(y0, y / w);
      y1 = std::max(y1, y / w);
    }
  }
  *width_fraction = x1 > x0 ? (x1 - x0) / 2 : 0.0f;
  *height_fraction = y1 > y0 ? (y1 - y0) / 2 : 0.0f;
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
    if (!poses[i] || !hand_bounds(*poses[i], &a, &b)) continue;
    if (!any) lo = a, hi = b;
    any = true;
    lo = {std::min(lo.x, a.x), std::min(lo.y, a.y), std::min(lo.z, a.z)};
    hi = {std::max(hi.x, b.x), std::max(hi.y, b.y), std::max(hi.z, b.z)};
  }
  if (!any) return;
  OrbitCamera want = camera_;
  want.frame(lo, hi, aspect, kFraction);
  // A narrow pane, a hand seen edge-on: come closer until the joints span kMinHeight of the
  // height, as long as they stay within kMaxWidth of the width (a projected size scales as
  // 1 / distance).
  float wf = 0, hf = 0;
  joint_extent(want, poses, count, aspect, &wf, &hf);
  if (hf > 0 && hf < kMinHeight && wf > 0)
    want.distance_m /= std::min(kMinHeight / hf, std::max(1.0f, kMaxWidth / wf));
  want.distance_m *= zoom_;
  if (!framed_) {
    camera_ = want;  // the first view of the hand: at once
    framed_ = true;
    return;
  }
  // Follow smoothly: close 1 - e^(-dt/0.2 s) of the gap each frame.
  float k = 1.0f - std::exp(-std::max(0.0f, dt_s) / 0.2f);
  camera_.target = camera_.target + (want.target - camera_.target) * k;
  camera_.distance_m += (want.distance_m - camera_.distance_m) * k;
}

}  // namespace demo
