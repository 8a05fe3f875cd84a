#include "demo_app.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "gl.hpp"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <stb_image_write.h>

namespace ex = steadyhand::experiments;

namespace demo {
namespace {

/// The plots' series: red, green, blue, white.
const ImU32 kSeriesColours[4] = {IM_COL32(230, 70, 60, 255), IM_COL32(80, 200, 90, 255),
                                 IM_COL32(80, 140, 255, 255), IM_COL32(230, 230, 230, 255)};

const char* state_name(sh_source_state s) {
  const char* name = sh_source_state_name(s);
  return name ? name : "?";
}

bool save_png(const std::string& path, Context& ctx) {
  int w = 0, h = 0;
  std::vector<unsigned char> px = ctx.read_pixels(&w, &h);
  return stbi_write_png(path.c_str(), w, h, 3, px.data(), w * 3) != 0;
}

}  // namespace

DemoApp::DemoApp(Options& opt, Context& ctx, Renderer& renderer, sh_tracker* tracker,
                 sh_tracker* tracker_off, std::vector<sh_source_id> sources, bool reproducible)
    : opt_(opt),
      ctx_(ctx),
      renderer_(renderer),
      tracker_(tracker),
      tracker_off_(tracker_off),
      sources_(std::move(sources)),
      reproducible_(reproducible),
      trials_(opt.trials),
      task_csv_(opt.out + "/cube_results.csv"),
      table_csv_(opt.out + "/cube_table1.csv"),
      static_csv_(opt.out + "/static_test.csv"),
      static_png_(opt.out + "/static_test.png"),
      view_(opt.view),
      correction_on_single_(opt.view != "off"),
      t_start_(std::chrono::steady_clock::now()) {
  std::snprintf(subject_, sizeof subject_, "%s", opt.subject.c_str());
  if (opt.cube_task) start_task();
  if (opt.static_test) start_static();
}

int DemoApp::run() {
  for (;; ++frame_) {
    if (ctx_.should_close()) break;
    read_inputs();
    record_history();
    advance_experiments();
    int fw = 0, fh = 0;
    ctx_.begin_frame(&fw, &fh);
    begin_ui_frame(fw, fh);
    orbit_camera();
    draw_views(fw, fh);
    glViewport(0, 0, fw, fh);
    if (opt_.panels) {
      draw_status_panel();
      draw_plots_panel(fw);
      draw_experiments_panel(fh);
    }
    ImGui::Render();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    bool last = opt_.headless && headless_step();
    if (!opt_.headless && opt_.frames_given && frame_ + 1 >= opt_.frames) last = true;
    ctx_.end_frame();
    if (last) break;
  }
  return exit_code_;
}

void DemoApp::start_task() {
  ex::CubeTaskConfig c;
  c.subject_id = subject_;
  c.trials = trials_;
  c.hand = opt_.hand;
  task_ = std::make_unique<ex::CubeTask>(c);
  task_saved_ = false;
}

void DemoApp::start_static() {
  ex::StaticTestOptions so;
  so.duration_s = opt_.static_minutes * 60.0;
  static_saved_ = false;
  static_on_main_.reset();
  static_session_.reset();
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
      static_test_ = nullptr;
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

// Exactly what a front end sees: the hand pose, then every event.
void DemoApp::read_inputs() {
  sh_tracker_get_hand_pose(tracker_, opt_.hand, &hp_);
  if (tracker_off_) sh_tracker_get_hand_pose(tracker_off_, opt_.hand, &hp_off_);
  have_truth_ = false;
  hp_truth_ = sh_hand_pose{};
  for (int s = 0; s < SH_SEGMENT_COUNT; ++s) {
    if (sh_tracker_get_segment_truth(tracker_, opt_.hand, static_cast<sh_segment>(s),
                                     &hp_truth_.segments[s]) == SH_OK)
      have_truth_ = true;
  }
  if (task_) task_->on_pose(hp_);
  sh_event ev;
  while (sh_tracker_poll_event(tracker_, &ev) == SH_OK) {
    if (ev.type == SH_EVENT_FLEX_BEGIN && ev.hand == opt_.hand) ++flex_begins_;
    if (task_) task_->on_event(ev);
    if (ev.type == SH_EVENT_SOURCE_ERROR || ev.type == SH_EVENT_SOURCE_DISCONNECTED)
      last_event_ = "source problem";
  }
  if (tracker_off_) {
    while (sh_tracker_poll_event(tracker_off_, &ev) == SH_OK) {}
  }
  flexed_ = (hp_.flags & SH_HAND_INDEX_FLEXED) != 0;
  flexed_seen_ = flexed_seen_ || flexed_;
}

// The plots' history, from the IMU channels' states.
void DemoApp::record_history() {
  History::Row row{};
  row.t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start_).count();
  const sh_segment segs[3] = {SH_SEGMENT_PALM, SH_SEGMENT_INDEX_PROXIMAL,
                              SH_SEGMENT_INDEX_INTERMEDIATE};
  uint32_t n = 0;
  sh_channel_info ch[SH_MAX_CHANNELS];
  for (auto& c : ch) c.struct_size = sizeof c;
  sh_tracker_enumerate_channels(tracker_, SH_MAX_CHANNELS, &n, ch);
  for (int k = 0; k < 3; ++k) {
    row.err[k] = NAN;
    const sh_pose& p = hp_.segments[segs[k]];
    row.q[k][0] = p.orientation.x, row.q[k][1] = p.orientation.y, row.q[k][2] = p.orientation.z,
    row.q[k][3] = p.orientation.w;
    for (uint32_t i = 0; i < std::min<uint32_t>(n, SH_MAX_CHANNELS); ++i) {
      if (ch[i].kind != SH_CHANNEL_IMU || ch[i].hand != opt_.hand || ch[i].segment != segs[k])
        continue;
      sh_channel_state st{};
      st.struct_size = sizeof st;
      if (sh_tracker_get_channel_state(tracker_, ch[i].id, &st) != SH_OK) continue;
      sh_vec3 b = st.gyro_bias_rad_s;
      row.bias[k] = static_cast<float>(std::sqrt(b.x * b.x + b.y * b.y + b.z * b.z) * 180.0 / M_PI);
      row.alpha[k] = st.stillness_alpha;
      if (st.flags & SH_CHANNEL_HAS_TRUTH)
        row.err[k] = angle_deg(st.orientation, st.orientation_truth);
    }
  }
  hist_.push(row);
}

void DemoApp::advance_experiments() {
  // The static test, polled many times a frame (its data arrive faster than frames).
  if (static_test_ && !static_test_->done()) {
    auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(6);
    while (static_test_->poll() && std::chrono::steady_clock::now() < until) {}
  }
  if (static_test_ && static_test_->done() && !static_saved_) {
    std::string e;
    static_saved_ = static_test_->write_csv(static_csv_, &e) &&
                    static_test_->write_png(static_png_, 1500, 900, &e);
    if (!static_saved_) std::fprintf(stderr, "steadyhand_demo: %s\n", e.c_str());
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

void DemoApp::begin_ui_frame(int fw, int fh) {
  if (opt_.headless || !ctx_.window()) {
    ImGuiIO& io = ImGui::GetIO();
    io.DisplaySize = ImVec2(static_cast<float>(fw), static_cast<float>(fh));
    io.DeltaTime = 1.0f / 60.0f;
  }
  ImGui_ImplOpenGL3_NewFrame();
  if (ctx_.window() && !opt_.headless) ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
}

// Orbit / zoom with the mouse where no panel wants it.
void DemoApp::orbit_camera() {
  if (!opt_.headless) {
    ImGuiIO& io = ImGui::GetIO();
    if (!io.WantCaptureMouse) {
      if (ImGui::IsMouseDragging(ImGuiMouseButton_Left)) {
        opt_.camera.yaw_deg -= io.MouseDelta.x * 0.3f;
        opt_.camera.pitch_deg =
            std::clamp(opt_.camera.pitch_deg + io.MouseDelta.y * 0.3f, -89.0f, 89.0f);
      }
      if (io.MouseWheel != 0)
        opt_.camera.distance_m =
            std::clamp(opt_.camera.distance_m * std::pow(0.9f, io.MouseWheel), 0.1f, 20.0f);
    }
  }
}

// The corrected and uncorrected views, side by side or one of them, each with its label.
void DemoApp::draw_views(int fw, int fh) {
  struct Pane {
    int x, w;
    bool corrected;
  };
  Pane panes[2] = {{0, fw, correction_on_single_}, {0, 0, true}};
  size_t pane_count = 1;
  if (view_ == "split") {
    panes[0] = {0, fw / 2, false};
    panes[1] = {fw / 2, fw - fw / 2, true};
    pane_count = 2;
  }
  for (size_t i = 0; i < pane_count; ++i) {
    const Pane& p = panes[i];
    renderer_.begin(p.x, 0, p.w, fh, opt_.camera, true);
    if (opt_.grid) renderer_.grid_and_axes();
    const sh_hand_pose* shown = p.corrected ? &hp_ : (tracker_off_ ? &hp_off_ : nullptr);
    if (opt_.draw_hand && shown) renderer_.hand(*shown, HandLook::Solid, flexed_);
    if (opt_.ghost && have_truth_) renderer_.hand(hp_truth_, HandLook::Ghost);
    // The cube the task shows, where and as big as it says (sh_cube_task_get_state).
    if (task_ && task_->state().cube_role != SH_CUBE_ROLE_NONE) {
      const sh_cube_task_state& s = task_->state();
      Rgba col = s.cube_role == SH_CUBE_ROLE_START ? Rgba{0.2f, 0.4f, 1.0f, 0.45f}
                                                   : Rgba{0.95f, 0.15f, 0.12f, 0.45f};
      renderer_.cube({s.cube_centre_m.x, s.cube_centre_m.y, s.cube_centre_m.z}, s.cube_edge_m, col);
    }
    renderer_.flush();
    if (opt_.panels) {
      ImGui::SetNextWindowPos(ImVec2(static_cast<float>(p.x) + 8, static_cast<float>(fh) - 34));
      ImGui::SetNextWindowBgAlpha(0.5f);
      ImGui::Begin(p.corrected ? "##lblon" : "##lbloff", nullptr,
                   ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                       ImGuiWindowFlags_NoInputs);
      if (p.corrected) {
        ImGui::Text("correction ON (%s)%s", ex::mode_name(opt_.mode),
                    have_truth_ && opt_.ghost ? "  -  ghost: truth" : "");
      } else if (tracker_off_) {
        ImGui::Text("correction OFF (gyro only)%s",
                    have_truth_ && opt_.ghost ? "  -  ghost: truth" : "");
      } else {
        ImGui::Text("correction OFF: needs sim: or replay: sources");
      }
      ImGui::End();
    }
  }
}

// Sources, the hand, calibration and the view buttons.
void DemoApp::draw_status_panel() {
  ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(330, 0), ImGuiCond_FirstUseEver);
  ImGui::Begin("steadyhand");
  ImGui::Text("%s, %.0f fps", ctx_.backend_name(), static_cast<double>(ImGui::GetIO().Framerate));
  for (sh_source_id id : sources_) {
    sh_source_status st{};
    st.struct_size = sizeof st;
    if (sh_tracker_get_source_status(tracker_, id, &st) != SH_OK) continue;
    ImGui::Separator();
    ImGui::TextWrapped("%s", st.uri);
    ImGui::Text("%s  %.0f Hz  %llu packets  %llu errors", state_name(st.state), st.sample_rate_hz,
                static_cast<unsigned long long>(st.packets),
                static_cast<unsigned long long>(st.errors));
    if (st.last_error[0]) ImGui::TextColored(ImVec4(1, 0.5f, 0.4f, 1), "%s", st.last_error);
  }
  int stale = 0;
  for (const auto& s : hp_.segments) stale += (s.flags & SH_POSE_STALE) ? 1 : 0;
  ImGui::Text("hand: %s%s, %d stale segments", (hp_.flags & SH_HAND_ACTIVE) ? "active" : "no data",
              flexed_ ? ", FLEXED" : "", stale);
  if (ImGui::Button("Calibrate (flat hand)")) {
    sh_result r = sh_tracker_calibrate_flat_hand(tracker_, opt_.hand, 1);
    last_event_ =
        SH_SUCCEEDED(r) ? "calibrated" : std::string("calibration: ") + sh_get_last_error_message();
  }
  ImGui::SameLine();
  if (ImGui::Button(view_ == "split"        ? "Single view"
                    : correction_on_single_ ? "Correction: ON"
                                            : "Correction: OFF")) {
    if (view_ == "split") {
      view_ = "on";
      correction_on_single_ = true;
    } else {
      correction_on_single_ = !correction_on_single_;
    }
  }
  if (view_ != "split") {
    ImGui::SameLine();
    if (ImGui::Button("Split")) view_ = "split";
  }
  if (!last_event_.empty()) ImGui::TextUnformatted(last_event_.c_str());
  ImGui::End();
}

void DemoApp::draw_plots_panel(int fw) {
  ImGui::SetNextWindowPos(ImVec2(static_cast<float>(fw) - 368, 8), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(360, 0), ImGuiCond_FirstUseEver);
  ImGui::Begin("Live plots (last 10 s)");
  const char* names[3] = {"palm", "index proximal", "index intermediate"};
  for (int k = 0; k < 3; ++k) {
    std::vector<std::vector<float>> s(4);
    for (const auto& r : hist_.rows) {
      for (int c = 0; c < 4; ++c) s[static_cast<size_t>(c)].push_back(r.q[k][c]);
    }
    char label[64];
    std::snprintf(label, sizeof label, "%s quaternion (x y z w)", names[k]);
    plot_lines(label, s, kSeriesColours, -1.0f, 1.0f, ImVec2(340, 48));
  }
  std::vector<std::vector<float>> bias(3), alpha(3), errs(3);
  float bmax = 0.5f, emax = 1.0f;
  for (const auto& r : hist_.rows) {
    for (size_t k = 0; k < 3; ++k) {
      bias[k].push_back(r.bias[k]);
      alpha[k].push_back(r.alpha[k]);
      errs[k].push_back(r.err[k]);
      bmax = std::max(bmax, r.bias[k]);
      if (std::isfinite(r.err[k])) emax = std::max(emax, r.err[k]);
    }
  }
  char lbl[80];
  std::snprintf(lbl, sizeof lbl, "estimated gyro bias, deg/s (0..%.1f)", static_cast<double>(bmax));
  plot_lines(lbl, bias, kSeriesColours, 0, bmax, ImVec2(340, 40));
  plot_lines("stillness alpha (0..1)", alpha, kSeriesColours, 0, 1, ImVec2(340, 40));
  std::snprintf(lbl, sizeof lbl, "error to truth, deg (0..%.1f)", static_cast<double>(emax));
  plot_lines(lbl, errs, kSeriesColours, 0, emax, ImVec2(340, 40));
  ImGui::TextDisabled("red palm, green proximal, blue intermediate");
  ImGui::End();
}

// The paper's experiments.
void DemoApp::draw_experiments_panel(int fh) {
  ImGui::SetNextWindowPos(ImVec2(8, static_cast<float>(fh) - 330), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(400, 0), ImGuiCond_FirstUseEver);
  ImGui::Begin("Experiments");
  if (ImGui::CollapsingHeader("Cube task (docs/cube-task.md)", ImGuiTreeNodeFlags_DefaultOpen)) {
    draw_cube_task();
  }
  if (ImGui::CollapsingHeader("Static test (paper Figs. 11/12)", ImGuiTreeNodeFlags_DefaultOpen)) {
    draw_static_test();
  }
  ImGui::End();
}

void DemoApp::draw_cube_task() {
  ImGui::InputText("subject id", subject_, sizeof subject_);
  ImGui::SliderInt("trials", &trials_, 1, 30);
  if (ImGui::Button(task_ ? "Restart" : "Start")) start_task();
  if (task_) {
    ImGui::SameLine();
    ImGui::TextUnformatted(task_->state().prompt);  // the task's own words
    std::string cur;
    for (size_t i = 0; i < task_->current_times().size(); ++i) {
      char b[32];
      std::snprintf(b, sizeof b, "%s %.2f s  ", ex::cube_name(static_cast<int>(i)),
                    task_->current_times()[i]);
      cur += b;
    }
    if (!cur.empty()) ImGui::TextUnformatted(cur.c_str());
    for (const auto& r : task_->results()) {
      ImGui::Text("trial %d: %.2f %.2f %.2f %.2f %.2f  total %.2f s", r.trial, r.time_s[0],
                  r.time_s[1], r.time_s[2], r.time_s[3], r.time_s[4], r.total_s);
    }
    if (task_->phase() == ex::CubePhase::Done) {
      ImGui::TextUnformatted(ex::format_table1(ex::table1(task_->results())).c_str());
      ImGui::Text("saved %s", table_csv_.c_str());
    }
  }
}

void DemoApp::draw_static_test() {
  if (ImGui::Button(static_test_ ? "Restart static test" : "Run static test")) start_static();
  if (static_test_) {
    ImGui::SameLine();
    ImGui::Text("%.0f / %.0f s%s", static_test_->elapsed_s(), static_test_->options().duration_s,
                static_test_->done() ? " (done)" : "");
    const auto& ser = static_test_->series();
    for (const auto& s : ser) {
      if (s.t_s.empty()) continue;
      ImGui::Text("%-19s %-8s drift %7.2f deg", s.segment.c_str(), ex::mode_name(s.mode),
                  s.drift_deg.back());
    }
    // Quaternion components of the palm, OFF vs corrected, as in Figs. 11/12.
    for (sh_filter_mode m : {SH_FILTER_MODE_OFF, SH_FILTER_MODE_PAPER, SH_FILTER_MODE_IMPROVED}) {
      int idx = static_test_->find("palm", m);
      if (idx < 0) continue;
      const auto& s = ser[static_cast<size_t>(idx)];
      std::vector<std::vector<float>> q(4);
      for (const auto& v : s.q) {
        for (size_t c = 0; c < 4; ++c) q[c].push_back(v[c]);
      }
      char b[64];
      std::snprintf(b, sizeof b, "palm quaternion, %s", ex::mode_name(m));
      plot_lines(b, q, kSeriesColours, -1, 1, ImVec2(400, 40));
    }
    if (static_saved_) ImGui::Text("saved %s", static_csv_.c_str());
  }
}

bool DemoApp::headless_step() {
  bool last = false;
  bool finished = true;
  for (sh_source_id id : sources_) {
    sh_source_status st{};
    st.struct_size = sizeof st;
    if (sh_tracker_get_source_status(tracker_, id, &st) == SH_OK &&
        st.state != SH_SOURCE_FINISHED && st.state != SH_SOURCE_FAILED)
      finished = false;
  }
  if (opt_.until == "task-done")
    last = task_ && task_saved_;
  else if (opt_.until == "flexed")
    last = flexed_;
  else if (opt_.until == "static-done")
    last = static_test_ && static_saved_;
  else if (opt_.until == "finished")
    last = finished;
  // Nothing more will come once every source has finished: stop waiting for the task
  // or a flex (the static test ends with its own sources).
  bool awaits_main = opt_.until == "task-done" || opt_.until == "flexed";
  if (awaits_main && finished && !last && ++frames_after_finish_ > 5) {
    last = true;
    std::printf("# every source finished before --until %s was met\n", opt_.until.c_str());
  }
  if (frame_ + 1 >= opt_.frames) last = true;
  if (opt_.shot_every > 0 && frame_ % opt_.shot_every == 0) {
    char name[64];
    std::snprintf(name, sizeof name, "/frame_%05ld.png", frame_);
    save_png(opt_.out + name, ctx_);
  }
  if (last) {
    if (!save_png(opt_.out + "/demo.png", ctx_)) {
      std::fprintf(stderr, "steadyhand_demo: cannot write %s/demo.png\n", opt_.out.c_str());
      exit_code_ = 1;
    }
  }
  return last;
}

void DemoApp::print_summary() const {
  const sh_pose& palm = hp_.segments[SH_SEGMENT_PALM];
  std::printf("frames %ld\n", frame_ + 1);
  if (tracker_off_) {
    std::printf("pose time %.3f s (correction off view: %.3f s)\n",
                static_cast<double>(hp_.timestamp_ns) * 1e-9,
                static_cast<double>(hp_off_.timestamp_ns) * 1e-9);
  }
  std::printf("palm %.4f %.4f %.4f flags 0x%x\n", static_cast<double>(palm.position_m.x),
              static_cast<double>(palm.position_m.y), static_cast<double>(palm.position_m.z),
              palm.flags);
  std::printf("flexed %d (seen %d, flex events %d)\n", (hp_.flags & SH_HAND_INDEX_FLEXED) ? 1 : 0,
              flexed_seen_ ? 1 : 0, flex_begins_);
  if (task_) {
    std::printf("cube task: subject %s, %zu of %d trials, %d acquisitions, %d flexes\n", subject_,
                task_->results().size(), trials_, task_->acquisitions(), task_->flex_events());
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
  if (opt_.headless) std::printf("wrote %s/demo.png\n", opt_.out.c_str());
}

}  // namespace demo
