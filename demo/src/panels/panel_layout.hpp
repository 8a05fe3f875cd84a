// Where the demo's parts go in a frame: the panes on top (their labels at their top edge),
// under them a one-line status bar, and at the bottom a strip with the source, plots and
// experiments panels side by side, so that no panel covers a pane (or its label) until the
// user moves one. Without panels the panes fill the frame.
#pragma once

#include <vector>

#include "../layout_report.hpp"

namespace demo {

struct ScreenLayout {
  ScreenRect panes;  ///< the area the panes share
  ScreenRect status, sources, plots, experiments;
};

ScreenLayout compute_layout(int width, int height, bool panels);
/// The panes' rects in `area`: three side by side (split), else one filling it.
std::vector<ScreenRect> pane_rects(const ScreenRect& area, bool split);

/// Where a panel goes; `now`: put it there this frame (first frame, frame size changed).
struct PanelPlace {
  ScreenRect r;
  bool now = false;
};
/// ImGui::SetNextWindowPos/Size for a panel about to Begin.
void place_next_window(const PanelPlace& p);

}  // namespace demo
