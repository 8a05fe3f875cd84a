#include "render_adapter.hpp"

#include "hand_shapes.hpp"

namespace demo {

void draw_hand(Renderer& renderer, const sh_hand_pose& pose, PaneLook look, bool flexed,
               Rgba mask_colour) {
  const HandLook looks[] = {HandLook::Solid, HandLook::Ghost, HandLook::Mask};
  renderer.hand(pose, looks[static_cast<int>(look)], flexed, mask_colour);
}

bool pose_bounds(const sh_hand_pose& pose, V3* lo, V3* hi) { return hand_bounds(pose, lo, hi); }

void frame_box(OrbitCamera* camera, V3 lo, V3 hi, float aspect, float fraction) {
  camera->frame(lo, hi, aspect, fraction);
}

}  // namespace demo
