// The status bar under the panes: backend and frame rate, the hand's state, the view
// (split, or one large pane: OFF / PAPER / IMPROVED; keys 1 2 3 and V), camera following,
// and the last event worth a look.
#pragma once

#include <string>

#include "../camera_control.hpp"
#include "../layout_report.hpp"
#include "../tracking.hpp"
#include "panel_layout.hpp"

namespace demo {

/// What the panes show: "split", or one of "off", "paper", "improved".
struct ViewChoice {
  std::string view = "split";
  std::string single;  ///< the pane single view shows (first: the tracker's own mode's)
  bool split() const { return view == "split"; }
  /// Split <-> the single pane.
  void toggle() { view = split() ? single : "split"; }
  void show(const std::string& mode) { view = single = mode; }
  /// The keyboard (call after ImGui::NewFrame): 1 2 3 one pane, V toggles (not while typing
  /// in a field).
  void keys();
};

void draw_status_panel(ViewChoice& view, CameraControl& camera, const Tracking& tracking,
                       const char* backend, const std::string& last_event, const PanelPlace& place,
                       LayoutReport& report);

}  // namespace demo
