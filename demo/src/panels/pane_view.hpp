// One pane: the hand as one correction mode sees it (with the truth as a ghost and the cube
// task's cube), and its label at the pane's top edge: the mode's name and its live error to
// the truth in degrees (else the drift since start), large, in a colour of its own that is
// drawn nowhere else, on ImGui's foreground layer so that no window covers it.
#pragma once

#include <imgui.h>

#include "../camera_control.hpp"
#include "../experiments.hpp"
#include "../layout_report.hpp"
#include "../renderer.hpp"
#include "../tracking.hpp"

namespace demo {

/// The label colour of the pane of mode index i (OFF, PAPER, IMPROVED), RGB 0..255.
const unsigned char* pane_label_colour(int mode_index);

struct PaneContent {
  bool hand = true, ghost = true, grid = true;
};

/// Draws the 3D content of `v`'s pane at `r` (frame of height `frame_h`).
void draw_pane_scene(Renderer& renderer, const ScreenRect& r, int frame_h,
                     const OrbitCamera& camera, const ModeView& v, const Tracking& tracking,
                     const Experiments& experiments, const PaneContent& what);

/// The pane's label (ImGui foreground layer); `big`: the large font.
void draw_pane_label(const ModeView& v, int mode_index, const ScreenRect& r, ImFont* big,
                     LayoutReport& report);

/// A silhouette of `pose` and `other` (may be null: one hand), white on the black the caller
/// cleared, for --masks.
void draw_pane_mask(Renderer& renderer, const ScreenRect& r, int frame_h, const OrbitCamera& camera,
                    const sh_hand_pose& pose, const sh_hand_pose* other);

}  // namespace demo
