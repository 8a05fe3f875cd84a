#include "panel_layout.hpp"

#include <algorithm>
#include <cmath>

#include <imgui.h>

namespace demo {

ScreenLayout compute_layout(int width, int height, bool panels) {
  const float w = static_cast<float>(width), h = static_cast<float>(height);
  ScreenLayout l;
  if (!panels) {
    l.panes = {0, 0, w, h};
    return l;
  }
  const float status_h = 36.0f;
  const float strip_h = std::floor(std::min(300.0f, h * 0.4f));
  const float panes_h = std::max(0.0f, h - status_h - strip_h);
  l.panes = {0, 0, w, panes_h};
  l.status = {0, panes_h, w, status_h};
  const float y = panes_h + status_h;
  const float sw = std::floor(w * 0.40f), pw = std::floor(w * 0.31f);
  l.sources = {0, y, sw, strip_h};
  l.plots = {sw, y, pw, strip_h};
  l.experiments = {sw + pw, y, w - sw - pw, strip_h};
  return l;
}

std::vector<ScreenRect> pane_rects(const ScreenRect& a, bool split) {
  if (!split) return {a};
  std::vector<ScreenRect> v;
  for (int i = 0; i < 3; ++i) {
    float x0 = std::floor(a.x + a.w * static_cast<float>(i) / 3.0f);
    float x1 = std::floor(a.x + a.w * static_cast<float>(i + 1) / 3.0f);
    v.push_back({x0, a.y, x1 - x0, a.h});
  }
  return v;
}

void place_next_window(const PanelPlace& p) {
  ImGuiCond c = p.now ? ImGuiCond_Always : ImGuiCond_FirstUseEver;
  ImGui::SetNextWindowPos(ImVec2(p.r.x, p.r.y), c);
  ImGui::SetNextWindowSize(ImVec2(p.r.w, p.r.h), c);
}

}  // namespace demo
