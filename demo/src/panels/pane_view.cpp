#include "pane_view.hpp"

#include <algorithm>
#include <cstdio>
#include <string>

#include "../renderer.hpp"

namespace demo {
namespace {

// Yellow, cyan, magenta: far from the skin, grey-blue and green of the hand, the plots'
// series and ImGui's dark style.
const unsigned char kLabelColours[3][3] = {{255, 214, 10}, {10, 230, 255}, {255, 80, 230}};

void begin_pane(Renderer& renderer, const ScreenRect& r, int frame_h, const OrbitCamera& camera,
                bool clear) {
  // OpenGL's viewport counts rows from the bottom.
  int x = static_cast<int>(r.x), w = static_cast<int>(r.w), h = static_cast<int>(r.h);
  int y = frame_h - static_cast<int>(r.y) - h;
  renderer.begin(x, y, w, h, camera, clear);
}

}  // namespace

const unsigned char* pane_label_colour(int i) { return kLabelColours[i % 3]; }

void draw_pane_scene(Renderer& renderer, const ScreenRect& r, int frame_h,
                     const OrbitCamera& camera, const ModeView& v, const Tracking& t,
                     const Experiments& x, const PaneContent& what) {
  begin_pane(renderer, r, frame_h, camera, true);
  if (what.grid) renderer.grid_and_axes();
  if (what.hand) {
    renderer.hand(v.pose, HandLook::Solid, (v.pose.flags & SH_HAND_INDEX_FLEXED) != 0);
    if (v.other.flags & SH_HAND_ACTIVE)  // both hands tracked
      renderer.hand(v.other, HandLook::Solid, (v.other.flags & SH_HAND_INDEX_FLEXED) != 0);
  }
  if (what.ghost && t.has_truth()) renderer.hand(t.truth(), HandLook::Ghost, false);
  if (what.ghost && t.has_truth_other() && (v.other.flags & SH_HAND_ACTIVE))
    renderer.hand(t.truth_other(), HandLook::Ghost, false);
  // The cube the task shows, where and as big as it says (sh_cube_task_get_state).
  if (x.task() && x.task()->state().cube_role != SH_CUBE_ROLE_NONE) {
    const sh_cube_task_state& s = x.task()->state();
    Rgba col = s.cube_role == SH_CUBE_ROLE_START ? Rgba{0.2f, 0.4f, 1.0f, 0.45f}
                                                 : Rgba{0.95f, 0.15f, 0.12f, 0.45f};
    renderer.cube({s.cube_centre_m.x, s.cube_centre_m.y, s.cube_centre_m.z}, s.cube_edge_m, col);
  }
  renderer.flush();
}

void draw_pane_mask(Renderer& renderer, const ScreenRect& r, int frame_h, const OrbitCamera& camera,
                    const sh_hand_pose& pose, const sh_hand_pose* other) {
  begin_pane(renderer, r, frame_h, camera, false);
  renderer.hand(pose, HandLook::Mask, false, {1, 1, 1, 1});
  if (other) renderer.hand(*other, HandLook::Mask, false, {1, 1, 1, 1});
  renderer.flush();
}

void draw_pane_label(const ModeView& v, int mode_index, const ScreenRect& r, ImFont* big,
                     LayoutReport& report) {
  char head[96];
  const char* caption;
  if (!v.has_data) {
    std::snprintf(head, sizeof head, "%s  no data", v.name);
    caption = "no valid palm orientation yet";
  } else if (v.has_truth) {
    std::snprintf(head, sizeof head, "%s  err %.1f deg", v.name, static_cast<double>(v.error_deg));
    caption = "mean error of measured segments to truth (wireframe)";
  } else {
    std::snprintf(head, sizeof head, "%s  drift %.1f deg", v.name,
                  static_cast<double>(v.drift_deg));
    caption = "drift since start: palm turn (no truth known)";
  }
  ImFont* small = ImGui::GetFont();
  // The large font unless the panes are too narrow for it (the same in every pane).
  ImFont* font = big && r.w >= 380 ? big : small;
  const float pad = 6;
  ImVec2 head_size = font->CalcTextSizeA(font->FontSize, 1e9f, 0, head);
  ImVec2 cap_size = small->CalcTextSizeA(small->FontSize, 1e9f, 0, caption);
  bool with_caption = cap_size.x + 24 < r.w;
  float w = std::max(head_size.x, with_caption ? cap_size.x : 0.0f) + 2 * pad;
  float h = head_size.y + (with_caption ? cap_size.y + 2 : 0.0f) + 2 * pad;
  ImVec2 p0(r.x + 8, r.y + 8), p1(p0.x + w, p0.y + h);
  const unsigned char* c = pane_label_colour(mode_index);
  ImU32 col = IM_COL32(c[0], c[1], c[2], 255);
  ImDrawList* dl = ImGui::GetForegroundDrawList();
  dl->AddRectFilled(p0, p1, IM_COL32(0, 0, 0, 160), 4.0f);
  dl->AddText(font, font->FontSize, ImVec2(p0.x + pad, p0.y + pad), col, head);
  std::string text = head;
  if (with_caption) {
    dl->AddText(small, small->FontSize, ImVec2(p0.x + pad, p0.y + pad + head_size.y + 2), col,
                caption);
    text += "\n";
    text += caption;
  }
  report.label(std::string("pane ") + v.name, text, {p0.x, p0.y, w, h}, c);
}

}  // namespace demo
