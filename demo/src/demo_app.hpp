// One run of the demo: the frame loop. Each frame reads the tracker as a front end would (the
// hand in the three modes, the truth, the events), advances the experiments, draws the panes
// and the panels, records where everything went (LayoutReport) and, headless, takes the
// screenshots (with their JSON and, --masks, the silhouettes) and decides when to stop. The
// parts live in their own files: tracking, experiments, camera_control, panels/.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "camera_control.hpp"
#include "context.hpp"
#include "experiments.hpp"
#include "layout_report.hpp"
#include "options.hpp"
#include "panels/panel_layout.hpp"
#include "panels/plots_panel.hpp"
#include "panels/source_panel.hpp"
#include "panels/status_panel.hpp"
#include "renderer.hpp"
#include "tracking.hpp"

struct ImFont;

namespace demo {

class DemoApp {
 public:
  /// `tracking` (started) and `ctx` (current) must outlive the app. `reproducible`: every
  /// source can be run again (sim, replay). Sets up ImGui; init() must succeed before run().
  DemoApp(Options& opt, Context& ctx, Tracking& tracking, bool reproducible);
  ~DemoApp();
  DemoApp(const DemoApp&) = delete;
  DemoApp& operator=(const DemoApp&) = delete;
  bool init(std::string* error);

  /// Runs frames until the window closes or the headless stop condition holds; the exit code.
  int run();
  /// What the run saw, on stdout (the tests read it).
  void print_summary();

 private:
  struct Pane {
    int mode;  // index into Tracking's modes
    ScreenRect r;
  };
  void read_inputs();
  void begin_ui_frame(int fw, int fh);
  std::vector<Pane> panes(const ScreenLayout& layout) const;
  void draw_frame(int fw, int fh);
  /// Headless: screenshots and the stop condition; true on the last frame.
  bool headless_step(int fw, int fh);
  bool save_screenshot(const std::string& png_path, int fw, int fh);
  void save_masks(int fw, int fh);
  void write_layout_out(int fw, int fh);

  Options& opt_;
  Context& ctx_;
  Tracking& tracking_;
  Renderer renderer_;
  Experiments experiments_;
  CameraControl camera_;
  SourcePanel sources_;
  PlotsPanel plots_;
  ViewChoice view_;
  LayoutReport report_;
  std::vector<Pane> shown_;
  ImFont* big_font_ = nullptr;
  bool imgui_glfw_ = false;

  long frame_ = 0;
  int last_w_ = 0, last_h_ = 0;
  bool flexed_seen_ = false;
  int flex_begins_ = 0;
  int frames_after_finish_ = 0;
  int settle_frames_ = 0;
  int exit_code_ = 0;
  std::string last_event_;
  std::chrono::steady_clock::time_point t_start_, last_layout_out_{};
};

}  // namespace demo
