// Where everything is on screen, for tests and for checking the layout: the ImGui windows
// (rect and front-to-back order), the pane labels (rect, text, their own colour), the panes
// (rect, mode, error), the source panel's widgets, and what the panel shows of the sources
// and the recording. Written as JSON beside every headless screenshot and, with
// --layout-out, every ~0.3 s in a windowed run (demo/README.md "Layout JSON").
#pragma once

#include <string>
#include <vector>

#include "tracking.hpp"

namespace demo {

struct ScreenRect {
  float x = 0, y = 0, w = 0, h = 0;  ///< pixels, origin top-left, y down
};

class LayoutReport {
 public:
  /// Forgets the last frame's records.
  void begin_frame();
  /// Right after an ImGui item: its rect under `name`.
  void widget(const char* name);
  void label(const std::string& name, const std::string& text, ScreenRect r,
             const unsigned char colour[3]);
  void pane(const ModeView& v, ScreenRect r);
  /// After ImGui::Render: every window drawn (rect, place in ImGui's display order, back to
  /// front); the labels come after every window (they are drawn on top of all of them).
  void resolve_order();

  /// The JSON of this frame; `with_state`: also sources, recording and view.
  std::string json(int width, int height, const std::vector<SourceRow>& sources,
                   const RecordingRow& recording, const std::string& view) const;
  /// Writes `path` atomically (path.tmp, then rename); false on an I/O error.
  static bool write_file(const std::string& path, const std::string& text);

 private:
  struct Named {
    std::string name;
    ScreenRect r;
    int z = 0;
  };
  struct Label {
    std::string name, text;
    ScreenRect r;
    int z = 0;
    unsigned char colour[3];
  };
  struct Pane {
    std::string mode;
    ScreenRect r;
    bool has_data, has_truth, has_drift;
    float error_deg, drift_deg;
  };
  std::vector<Named> windows_, widgets_;
  std::vector<Label> labels_;
  std::vector<Pane> panes_;
};

}  // namespace demo
