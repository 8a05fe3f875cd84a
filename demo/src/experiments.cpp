#include "experiments.hpp"

#include <chrono>
#include <cstdio>

namespace ex = steadyhand::experiments;

namespace demo {

Experiments::Experiments(const Options& opt, sh_tracker* tracker, bool reproducible)
    : trials(opt.trials),
      opt_(opt),
      tracker_(tracker),
      reproducible_(reproducible),
      task_csv_(opt.out + "/cube_results.csv"),
      table_csv_(opt.out + "/cube_table1.csv"),
      static_csv_(opt.out + "/static_test.csv"),
      static_png_(opt.out + "/static_test.png") {
  std::snprintf(subject, sizeof subject, "%s", opt.subject.c_str());
  if (opt.cube_task) start_task();
  if (opt.static_test) start_static();
}

void Experiments::start_task() {
  ex::CubeTaskConfig c;
  c.subject_id = subject;
  c.trials = trials;
  c.hand = opt_.hand;
  task_ = std::make_unique<ex::CubeTask>(c);
  task_saved_ = false;
}

void Experiments::start_static() {
  ex::StaticTestOptions so;
  so.duration_s = opt_.static_minutes * 60.0;
  static_saved_ = false;
  static_on_main_.reset();
  static_session_.reset();
  static_test_ = nullptr;
  if (reproducible_) {
    // A still glove in simulated time, paced so that it can be watched.
    char uri[160];
    std::snprintf(uri, sizeof uri, "sim:?motion=static&realtime=0&duration_s=%.3f&speed=%g",
                  so.duration_s, opt_.static_speed);
    static_session_ = std::make_unique<ex::StaticTestSession>();
    std::string e;
    if (!static_session_->open({uri}, true, so, &e)) {
      std::fprintf(stderr, "steadyhand_demo: static test: %s\n", e.c_str());
      static_session_.reset();
      return;
    }
    static_test_ = static_session_->test();
  } else {
    // Live devices: keep them still; the main tracker gives its mode (--mode) and OFF.
    static_on_main_ =
        std::make_unique<ex::StaticTest>(tracker_, opt_.mode, nullptr, SH_FILTER_MODE_OFF, so);
    static_test_ = static_on_main_.get();
  }
}

void Experiments::on_pose(const sh_hand_pose& pose) {
  if (task_) task_->on_pose(pose);
}

void Experiments::on_event(const sh_event& ev) {
  if (task_) task_->on_event(ev);
}

void Experiments::advance() {
  // The static test, polled many times a frame (its data arrive faster than frames).
  if (static_test_ && !static_test_->done()) {
    auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(6);
    while (static_test_->poll() && std::chrono::steady_clock::now() < until) {}
  }
  if (static_test_ && static_test_->done() && !static_saved_) {
    std::string e;
    bool ok = static_test_->write_csv(static_csv_, &e) &&
              static_test_->write_png(static_png_, 1500, 900, &e);
    if (!ok) std::fprintf(stderr, "steadyhand_demo: %s\n", e.c_str());
    static_saved_ = true;
  }
  if (task_ && task_->phase() == ex::CubePhase::Done && !task_saved_) {
    // The task writes its own results CSV and Table 1 (sh_cube_task_write_csv).
    if (SH_FAILED(sh_cube_task_write_csv(task_->handle(), task_csv_.c_str(), table_csv_.c_str()))) {
      std::fprintf(stderr, "steadyhand_demo: %s\n", sh_get_last_error_message());
    }
    task_saved_ = true;
  }
}

void Experiments::print_summary() {
  if (task_) {
    std::printf("cube task: subject %s, %zu of %d trials, %d acquisitions, %d flexes\n", subject,
                task_->results().size(), trials, task_->acquisitions(), task_->flex_events());
    for (const auto& r : task_->results()) {
      std::printf("trial %d: front %.3f left %.3f right %.3f up %.3f down %.3f total %.3f\n",
                  r.trial, r.time_s[0], r.time_s[1], r.time_s[2], r.time_s[3], r.time_s[4],
                  r.total_s);
    }
    if (!task_->results().empty()) {
      std::fputs(ex::format_table1(ex::table1(task_->results())).c_str(), stdout);
      if (!task_saved_) {
        std::string e;
        ex::write_results_csv(task_csv_, task_->results(), &e);
        ex::write_table1_csv(table_csv_, ex::table1(task_->results()), &e);
      }
      std::printf("wrote %s and %s\n", task_csv_.c_str(), table_csv_.c_str());
    }
  }
  if (static_test_) {
    std::printf("static test: %.1f of %.1f s\n", static_test_->elapsed_s(),
                static_test_->options().duration_s);
    std::fputs(static_test_->summary().c_str(), stdout);
    if (static_saved_) std::printf("wrote %s and %s\n", static_csv_.c_str(), static_png_.c_str());
  }
}

}  // namespace demo
