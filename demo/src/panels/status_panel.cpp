#include "status_panel.hpp"

#include <imgui.h>

namespace demo {

void ViewChoice::keys() {
  // The characters typed since the last frame (ImGui 1.86 queues them; a key's down state
  // would miss a press and release within one frame, as synthetic input sends them).
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput) return;
  static const char* const kKeyViews[] = {"off", "paper", "improved"};  // keys 1, 2, 3
  for (ImWchar c : io.InputQueueCharacters) {
    if (c >= '1' && c <= '3') show(kKeyViews[c - '1']);
    if (c == 'v' || c == 'V') toggle();
  }
}

void draw_status_panel(ViewChoice& view, CameraControl& camera, const Tracking& t,
                       const char* backend, const std::string& last_event, const PanelPlace& place,
                       LayoutReport& report) {
  place_next_window(place);
  ImGui::Begin(
      "Status", nullptr,
      ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoScrollbar);
  ImGui::AlignTextToFramePadding();
  ImGui::Text("%s, %.0f fps", backend, static_cast<double>(ImGui::GetIO().Framerate));
  ImGui::SameLine(0, 24);
  const sh_hand_pose& hp = t.own_pose();
  int stale = 0;
  for (const auto& s : hp.segments) stale += (s.flags & SH_POSE_STALE) ? 1 : 0;
  ImGui::Text("hand: %s%s, %d stale", (hp.flags & SH_HAND_ACTIVE) ? "active" : "no data",
              (hp.flags & SH_HAND_INDEX_FLEXED) ? ", FLEXED" : "", stale);
  ImGui::SameLine(0, 24);
  if (ImGui::Button(view.split() ? "single view" : "split view")) view.toggle();
  report.widget("single view");
  const char* modes[3][2] = {{"off", "OFF"}, {"paper", "PAPER"}, {"improved", "IMPROVED"}};
  for (const auto& m : modes) {
    ImGui::SameLine();
    if (ImGui::RadioButton(m[1], !view.split() && view.view == m[0])) view.show(m[0]);
  }
  ImGui::SameLine();
  ImGui::TextDisabled("(keys 1 2 3, V)");
  ImGui::SameLine(0, 24);
  bool follow = camera.following();
  if (ImGui::Checkbox("follow hand", &follow)) camera.set_follow(follow);
  if (!last_event.empty()) {
    ImGui::SameLine(0, 24);
    ImGui::TextUnformatted(last_event.c_str());
  }
  ImGui::End();
}

}  // namespace demo
