#include "plots.hpp"

#include <algorithm>
#include <cmath>

namespace demo {

float angle_deg(const sh_quat& a, const sh_quat& b) {
  double d = std::fabs(static_cast<double>(a.x) * b.x + static_cast<double>(a.y) * b.y +
                       static_cast<double>(a.z) * b.z + static_cast<double>(a.w) * b.w);
  return static_cast<float>(2.0 * std::acos(std::min(1.0, d)) * 180.0 / M_PI);
}

void plot_lines(const char* label, const std::vector<std::vector<float>>& series,
                const ImU32* colours, float lo, float hi, ImVec2 size) {
  ImGui::TextUnformatted(label);
  ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(p0, ImVec2(p0.x + size.x, p0.y + size.y), IM_COL32(25, 27, 32, 255));
  dl->AddRect(p0, ImVec2(p0.x + size.x, p0.y + size.y), IM_COL32(90, 90, 100, 255));
  for (size_t s = 0; s < series.size(); ++s) {
    const auto& v = series[s];
    if (v.size() < 2) continue;
    for (size_t i = 1; i < v.size(); ++i) {
      if (!std::isfinite(v[i - 1]) || !std::isfinite(v[i])) continue;
      auto pt = [&](size_t k) {
        float x = p0.x + size.x * static_cast<float>(k) / static_cast<float>(v.size() - 1);
        float y = p0.y + size.y * (1.0f - (std::clamp(v[k], lo, hi) - lo) / (hi - lo));
        return ImVec2(x, y);
      };
      dl->AddLine(pt(i - 1), pt(i), colours[s], 1.5f);
    }
  }
  ImGui::Dummy(size);
}

}  // namespace demo
