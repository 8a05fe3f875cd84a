// One run of the demo: the frame loop and what each frame does — read the trackers as a front
// end would, keep the plots' history, advance the experiments, draw the views and the panels,
// and (headless) take screenshots and decide when to stop. Uses only the public C API and the
// experiments library.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "context.hpp"
#include "options.hpp"
#include "plots.hpp"
#include "renderer.hpp"
#include "steadyhand/steadyhand.h"
#include "steadyhand_experiments/cube_task.hpp"
#include "steadyhand_experiments/static_test.hpp"

namespace demo {

class DemoApp {
 public:
  /// `tracker` (started, sources `sources`) drives the corrected view; `tracker_off` (may be
  /// null) the uncorrected one. `reproducible`: the sources can be run again (sim, replay).
  /// Every pointer must outlive the app; ImGui must be initialised.
  DemoApp(Options& opt, Context& ctx, Renderer& renderer, sh_tracker* tracker,
          sh_tracker* tracker_off, std::vector<sh_source_id> sources, bool reproducible);

  /// Runs frames until the window closes or the headless stop condition holds; the exit code.
  int run();
  /// What the run saw, on stdout (the tests read it).
  void print_summary() const;

 private:
  void start_task();
  void start_static();
  void read_inputs();
  void record_history();
  void advance_experiments();
  void begin_ui_frame(int fw, int fh);
  void orbit_camera();
  void draw_views(int fw, int fh);
  void draw_status_panel();
  void draw_plots_panel(int fw);
  void draw_experiments_panel(int fh);
  void draw_cube_task();
  void draw_static_test();
  /// Headless: screenshots and the stop condition; true on the last frame.
  bool headless_step();

  Options& opt_;
  Context& ctx_;
  Renderer& renderer_;
  sh_tracker* tracker_;
  sh_tracker* tracker_off_;
  std::vector<sh_source_id> sources_;
  bool reproducible_;

  std::unique_ptr<steadyhand::experiments::CubeTask> task_;
  char subject_[64] = {};
  int trials_ = 3;
  bool task_saved_ = false;
  std::string task_csv_, table_csv_;

  std::unique_ptr<steadyhand::experiments::StaticTestSession> static_session_;
  steadyhand::experiments::StaticTest* static_test_ = nullptr;
  std::unique_ptr<steadyhand::experiments::StaticTest> static_on_main_;
  bool static_saved_ = false;
  std::string static_csv_, static_png_;

  History hist_;
  std::string view_;
  bool correction_on_single_ = true;
  long frame_ = 0;
  bool flexed_ = false, flexed_seen_ = false, have_truth_ = false;
  std::chrono::steady_clock::time_point t_start_;
  std::string last_event_;
  int flex_begins_ = 0;
  int frames_after_finish_ = 0;
  int exit_code_ = 0;
  sh_hand_pose hp_{}, hp_off_{}, hp_truth_{};
};

}  // namespace demo
