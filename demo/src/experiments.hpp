// The paper's experiments as the demo runs them: the cube task on the tracker's own hand pose
// and events, and the static test (on a still simulated glove in simulated time when the
// sources are reproducible, else on the live tracker); their CSVs, PNG and summary lines.
#pragma once

#include <memory>
#include <string>

#include "options.hpp"
#include "steadyhand/steadyhand.h"
#include "steadyhand_experiments/cube_task.hpp"
#include "steadyhand_experiments/static_test.hpp"

namespace demo {

class Experiments {
 public:
  /// `tracker` must outlive this; `reproducible`: every source can be run again (sim, replay).
  Experiments(const Options& opt, sh_tracker* tracker, bool reproducible);

  void start_task();
  void start_static();
  /// Feeds the task this frame's pose and one event.
  void on_pose(const sh_hand_pose& pose);
  void on_event(const sh_event& ev);
  /// Polls the static test and saves what is done.
  void advance();
  /// Prints the task's and the static test's results (the tests read them).
  void print_summary();

  steadyhand::experiments::CubeTask* task() const { return task_.get(); }
  steadyhand::experiments::StaticTest* static_test() const { return static_test_; }
  bool task_saved() const { return task_saved_; }
  bool static_saved() const { return static_saved_; }
  const std::string& table_csv() const { return table_csv_; }
  const std::string& static_csv() const { return static_csv_; }

  char subject[64] = {};  ///< edited in the panel
  int trials = 3;

 private:
  const Options& opt_;
  sh_tracker* tracker_;
  bool reproducible_;
  std::unique_ptr<steadyhand::experiments::CubeTask> task_;
  bool task_saved_ = false;
  std::string task_csv_, table_csv_;
  std::unique_ptr<steadyhand::experiments::StaticTestSession> static_session_;
  steadyhand::experiments::StaticTest* static_test_ = nullptr;
  std::unique_ptr<steadyhand::experiments::StaticTest> static_on_main_;
  bool static_saved_ = false;
  std::string static_csv_, static_png_;
};

}  // namespace demo
