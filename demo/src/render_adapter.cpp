#include "render_adapter.hpp"

#include <algorithm>
#include <cmath>

namespace demo {

void draw_hand(Renderer& renderer, const sh_hand_pose& pose, PaneLook look, bool flexed,
               Rgba mask_colour) {
  renderer.hand(pose, flexed, look == PaneLook::Ghost,
                look == PaneLook::Mask ? &mask_colour : nullptr);
}

bool pose_bounds(const sh_hand_pose& pose, V3* lo, V3* hi) {
  bool any = false;
  const float pad_m = 0.03f;  // the boxes' half thickness and more
  for (const auto& p : pose.segments) {
    if (!(p.flags & SH_POSE_POSITION_VALID) || !(p.flags & SH_POSE_ORIENTATION_VALID)) continue;
    V3 v{p.position_m.x, p.position_m.y, p.position_m.z};
    if (!any) *lo = *hi = v;
    any = true;
    *lo = {std::min(lo->x, v.x), std::min(lo->y, v.y), std::min(lo->z, v.z)};
    *hi = {std::max(hi->x, v.x), std::max(hi->y, v.y), std::max(hi->z, v.z)};
  }
  if (any) {
    *lo = *lo - V3{pad_m, pad_m, pad_m};
    *hi = *hi + V3{pad_m, pad_m, pad_m};
  }
  return any;
}

void frame_box(OrbitCamera* camera, V3 lo, V3 hi, float aspect, float fraction) {
  // The distance at which the box's projected height is `fraction` of the view's (and its
  // width at most 85 % of the view's), for the camera's yaw and pitch.
  V3 c = (lo + hi) * 0.5f;
  camera->target = c;
  camera->distance_m = 1.0f;
  V3 f = normalize(c - camera->eye()), s = normalize(cross(f, {0, 1, 0})), u = cross(s, f);
  const float tan_half = std::tan(45.0f * 3.14159265f / 360.0f);
  float d = 0.05f;
  for (int i = 0; i < 8; ++i) {
    V3 k{(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z};
    V3 r = k - c;
    d = std::max(d, std::fabs(dot(r, u)) / (fraction * tan_half) - dot(r, f));
    d = std::max(d, std::fabs(dot(r, s)) / (0.85f * tan_half * aspect) - dot(r, f));
  }
  camera->distance_m = d;
}

}  // namespace demo
