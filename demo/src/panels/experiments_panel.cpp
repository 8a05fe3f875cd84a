#include "experiments_panel.hpp"

#include <cstdio>
#include <string>
#include <vector>

#include <imgui.h>

#include "../plots.hpp"
#include "../table1_view.hpp"

namespace ex = steadyhand::experiments;

namespace demo {
namespace {

const ImU32 kQuatColours[4] = {IM_COL32(230, 70, 60, 255), IM_COL32(80, 200, 90, 255),
                               IM_COL32(80, 140, 255, 255), IM_COL32(230, 230, 230, 255)};

void draw_cube_task(Experiments& x) {
  ImGui::SetNextItemWidth(120);
  ImGui::InputText("subject id", x.subject, sizeof x.subject);
  ImGui::SetNextItemWidth(120);
  ImGui::SliderInt("trials", &x.trials, 1, 30);
  ImGui::SameLine();
  ex::CubeTask* task = x.task();
  if (ImGui::Button(task ? "Restart" : "Start")) x.start_task();
  task = x.task();
  if (!task) return;
  ImGui::TextUnformatted(task->state().prompt);  // the task's own words
  std::string cur;
  for (size_t i = 0; i < task->current_times().size(); ++i) {
    char b[32];
    std::snprintf(b, sizeof b, "%s %.2f s  ", ex::cube_name(static_cast<int>(i)),
                  task->current_times()[i]);
    cur += b;
  }
  if (!cur.empty()) ImGui::TextUnformatted(cur.c_str());
  for (const auto& r : task->results()) {
    ImGui::Text("trial %d: %.2f %.2f %.2f %.2f %.2f  total %.2f s", r.trial, r.time_s[0],
                r.time_s[1], r.time_s[2], r.time_s[3], r.time_s[4], r.total_s);
  }
  if (task->phase() == ex::CubePhase::Done) {
    ImGui::TextUnformatted("Table 1: in its own window");
    ImGui::Text("saved %s", x.table_csv().c_str());
  }
}

// Table 1 in the paper's layout is wider than the panel: its own window, above the panel's
// top right corner (over the lower part of the panes, under their labels), while the task is
// done; it can be moved or closed.
void draw_table1_window(Experiments& x, const PanelPlace& place) {
  ex::CubeTask* task = x.task();
  if (!task || task->phase() != ex::CubePhase::Done) return;
  ImGui::SetNextWindowPos(ImVec2(place.r.x + place.r.w - 8, place.r.y - 8), ImGuiCond_Appearing,
                          ImVec2(1.0f, 1.0f));
  ImGui::Begin("Table 1", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
  draw_table1(ex::table1(task->results()));  // the paper's Table 1 layout
  ImGui::End();
}

void draw_static_test(Experiments& x) {
  ex::StaticTest* st = x.static_test();
  if (ImGui::Button(st ? "Restart static test" : "Run static test")) x.start_static();
  st = x.static_test();
  if (!st) return;
  ImGui::SameLine();
  ImGui::Text("%.0f / %.0f s%s", st->elapsed_s(), st->options().duration_s,
              st->done() ? " (done)" : "");
  const auto& ser = st->series();
  for (const auto& s : ser) {
    if (s.t_s.empty()) continue;
    ImGui::Text("%-19s %-8s drift %7.2f deg", s.segment.c_str(), ex::mode_name(s.mode),
                s.drift_deg.back());
  }
  // Quaternion components of the palm per mode, as in Figs. 11/12.
  const float w = ImGui::GetContentRegionAvail().x;
  for (sh_filter_mode m : {SH_FILTER_MODE_OFF, SH_FILTER_MODE_PAPER, SH_FILTER_MODE_IMPROVED}) {
    int idx = st->find("palm", m);
    if (idx < 0) continue;
    const auto& s = ser[static_cast<size_t>(idx)];
    std::vector<std::vector<float>> q(4);
    for (const auto& v : s.q) {
      for (size_t c = 0; c < 4; ++c) q[c].push_back(v[c]);
    }
    char b[64];
    std::snprintf(b, sizeof b, "palm quaternion xyzw, %s", ex::mode_name(m));
    PlotAxes axes{-1, 1, "", st->options().duration_s, true};
    plot_lines(b, s.t_s, q, kQuatColours, axes, ImVec2(w, 34));
  }
  if (x.static_saved()) ImGui::Text("saved %s", x.static_csv().c_str());
}

}  // namespace

void draw_experiments_panel(Experiments& x, const PanelPlace& place) {
  place_next_window(place);
  ImGui::Begin("Experiments");
  if (ImGui::CollapsingHeader("Cube task (docs/cube-task.md)", ImGuiTreeNodeFlags_DefaultOpen)) {
    draw_cube_task(x);
  }
  if (ImGui::CollapsingHeader("Static test (paper Figs. 11/12)", ImGuiTreeNodeFlags_DefaultOpen)) {
    draw_static_test(x);
  }
  ImGui::End();
  draw_table1_window(x, place);
}

}  // namespace demo
