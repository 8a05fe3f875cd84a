#include "plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace demo {

void plot_lines(const char* title, const std::vector<double>& t_s,
                const std::vector<std::vector<float>>& series, const ImU32* colours,
                const PlotAxes& axes, ImVec2 size) {
  if (axes.y_unit[0])
    ImGui::Text("%s, %s", title, axes.y_unit);
  else
    ImGui::Text("%s (unitless)", title);
  const ImU32 tick = IM_COL32(150, 150, 160, 255);
  const float gutter = 26.0f;  // left of the box: the y ticks
  const float line_h = ImGui::GetTextLineHeight();
  ImVec2 o = ImGui::GetCursorScreenPos();
  ImVec2 p0(o.x + gutter, o.y), p1(o.x + size.x, o.y + size.y);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(p0, p1, IM_COL32(25, 27, 32, 255));
  dl->AddRect(p0, p1, IM_COL32(90, 90, 100, 255));
  // y ticks: top and bottom of the range (the unit is in the title).
  char b[32];
  auto y_tick = [&](float v, float y) {
    std::snprintf(b, sizeof b, "%.3g", static_cast<double>(v));
    float w = ImGui::CalcTextSize(b).x;
    dl->AddText(ImVec2(p0.x - 3 - w, y), tick, b);
  };
  y_tick(axes.hi, p0.y);
  y_tick(axes.lo, p1.y - line_h);
  // Time axis under the box: -span .. 0 s.
  const float span = static_cast<float>(axes.span_s);
  for (int k = 0; k <= 2; ++k) {
    float f = static_cast<float>(k) / 2.0f;
    double v = axes.from_zero ? span * f : k == 2 ? 0.0 : -span * (1 - f);
    std::snprintf(b, sizeof b, k == 2 ? "%.0f s" : "%.0f", v);
    float w = ImGui::CalcTextSize(b).x;
    float x = p0.x + (p1.x - p0.x) * f - (k == 0 ? 0 : k == 2 ? w : w / 2);
    dl->AddText(ImVec2(x, p1.y + 1), tick, b);
  }
  if (!t_s.empty()) {
    double start = axes.from_zero ? 0.0 : t_s.back() - axes.span_s;
    auto pt = [&](size_t k, float v) {
      float f = static_cast<float>((t_s[k] - start) / axes.span_s);
      float x = p0.x + (p1.x - p0.x) * std::clamp(f, 0.0f, 1.0f);
      float y =
          p1.y - (p1.y - p0.y) * (std::clamp(v, axes.lo, axes.hi) - axes.lo) / (axes.hi - axes.lo);
      return ImVec2(x, y);
    };
    dl->PushClipRect(p0, p1, true);
    for (size_t s = 0; s < series.size(); ++s) {
      const auto& v = series[s];
      for (size_t i = 1; i < v.size() && i < t_s.size(); ++i) {
        if (!std::isfinite(v[i - 1]) || !std::isfinite(v[i])) continue;
        dl->AddLine(pt(i - 1, v[i - 1]), pt(i, v[i]), colours[s], 1.5f);
      }
    }
    dl->PopClipRect();
  }
  ImGui::Dummy(ImVec2(size.x, size.y + line_h + 2));
}

}  // namespace demo
