// What the app needs from the renderer (Renderer::hand with a HandLook, hand_bounds,
// OrbitCamera::frame), one call each, so that the panes and the camera name only these.
#pragma once

#include "math3d.hpp"
#include "renderer.hpp"
#include "steadyhand/steadyhand.h"

namespace demo {

/// Solid: the tracked hand; Ghost: the truth as a wireframe; Mask: flat `mask_colour`.
enum class PaneLook { Solid, Ghost, Mask };

void draw_hand(Renderer& renderer, const sh_hand_pose& pose, PaneLook look, bool flexed,
               Rgba mask_colour = {1, 1, 1, 1});
/// Bounding box (metres) of what draw_hand draws; false if nothing is drawn.
bool pose_bounds(const sh_hand_pose& pose, V3* lo, V3* hi);
/// Aims `camera` at the box and sets its distance so that the box fills `fraction` of the
/// view's height.
void frame_box(OrbitCamera* camera, V3 lo, V3 hi, float aspect, float fraction);

}  // namespace demo
