#include "plots_panel.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <imgui.h>

namespace demo {
namespace {

/// The series' colours: red, green, blue, white (x y z w; palm, proximal, intermediate; OFF,
/// PAPER, IMPROVED).
const ImU32 kSeriesColours[4] = {IM_COL32(230, 70, 60, 255), IM_COL32(80, 200, 90, 255),
                                 IM_COL32(80, 140, 255, 255), IM_COL32(230, 230, 230, 255)};

}  // namespace

void PlotsPanel::record(const Tracking& t, double now_s) {
  History::Row row{};
  row.t_s = now_s;
  const sh_segment segs[3] = {SH_SEGMENT_PALM, SH_SEGMENT_INDEX_PROXIMAL,
                              SH_SEGMENT_INDEX_INTERMEDIATE};
  const sh_hand_pose& hp = t.own_pose();
  uint32_t n = 0;
  sh_channel_info ch[SH_MAX_CHANNELS];
  for (auto& c : ch) c.struct_size = sizeof c;
  sh_tracker_enumerate_channels(t.tracker(), SH_MAX_CHANNELS, &n, ch);
  for (int k = 0; k < 3; ++k) {
    const sh_pose& p = hp.segments[segs[k]];
    row.q[k][0] = p.orientation.x, row.q[k][1] = p.orientation.y, row.q[k][2] = p.orientation.z,
    row.q[k][3] = p.orientation.w;
    row.bias_deg_s[k] = NAN;
    row.alpha[k] = NAN;
    for (uint32_t i = 0; i < std::min<uint32_t>(n, SH_MAX_CHANNELS); ++i) {
      if (ch[i].kind != SH_CHANNEL_IMU || ch[i].hand != t.hand() || ch[i].segment != segs[k])
        continue;
      sh_channel_state st{};
      st.struct_size = sizeof st;
      if (sh_tracker_get_channel_state(t.tracker(), ch[i].id, &st) != SH_OK) continue;
      sh_vec3 b = st.gyro_bias_rad_s;
      row.bias_deg_s[k] =
          static_cast<float>(std::sqrt(b.x * b.x + b.y * b.y + b.z * b.z) * 180.0 / M_PI);
      row.alpha[k] = st.stillness_alpha;
    }
  }
  row.mode_is_error = t.has_truth();
  for (int m = 0; m < Tracking::kModes; ++m) {
    const ModeView& v = t.view(m);
    row.mode_deg[m] = v.has_truth ? v.error_deg : (v.has_drift ? v.drift_deg : NAN);
  }
  hist_.push(row);
}

void PlotsPanel::draw(const PanelPlace& place) {
  place_next_window(place);
  ImGui::Begin("Live plots (last 10 s)");
  std::vector<double> t;
  for (const auto& r : hist_.rows) t.push_back(r.t_s);
  const float avail = ImGui::GetContentRegionAvail().x;
  const float col_w = std::floor((avail - ImGui::GetStyle().ItemSpacing.x) / 2.0f);
  const ImVec2 size(col_w, 34);
  int cell = 0;
  auto next_cell = [&]() {
    if (cell++ % 2 == 1) ImGui::SameLine();
    ImGui::BeginGroup();
  };

  const char* names[3] = {"palm", "index prox.", "index mid."};
  for (int k = 0; k < 3; ++k) {
    std::vector<std::vector<float>> s(4);
    for (const auto& r : hist_.rows) {
      for (int c = 0; c < 4; ++c) s[static_cast<size_t>(c)].push_back(r.q[k][c]);
    }
    char title[64];
    std::snprintf(title, sizeof title, "q %s", names[k]);
    next_cell();
    plot_lines(title, t, s, kSeriesColours, {-1.0f, 1.0f, ""}, size);
    ImGui::EndGroup();
  }
  std::vector<std::vector<float>> bias(3), alpha(3), modes(3);
  float bmax = 0.5f, emax = 1.0f;
  bool is_error = !hist_.rows.empty() && hist_.rows.back().mode_is_error;
  for (const auto& r : hist_.rows) {
    for (size_t k = 0; k < 3; ++k) {
      bias[k].push_back(r.bias_deg_s[k]);
      alpha[k].push_back(r.alpha[k]);
      modes[k].push_back(r.mode_deg[k]);
      if (std::isfinite(r.bias_deg_s[k])) bmax = std::max(bmax, r.bias_deg_s[k]);
      if (std::isfinite(r.mode_deg[k])) emax = std::max(emax, r.mode_deg[k]);
    }
  }
  next_cell();
  plot_lines("gyro bias", t, bias, kSeriesColours, {0, bmax, "deg/s"}, size);
  ImGui::EndGroup();
  next_cell();
  plot_lines("stillness alpha", t, alpha, kSeriesColours, {0, 1, ""}, size);
  ImGui::EndGroup();
  next_cell();
  plot_lines(is_error ? "error to truth" : "drift since start", t, modes, kSeriesColours,
             {0, emax, "deg"}, size);
  ImGui::EndGroup();
  ImGui::TextDisabled(
      "red green blue white: x y z w | palm prox. mid.\n| OFF PAPER IMPROVED (error / drift)");
  ImGui::End();
}

}  // namespace demo
