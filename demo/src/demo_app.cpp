#include "demo_app.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <string>

#include "gl.hpp"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <stb_image_write.h>

#include "panels/experiments_panel.hpp"
#include "panels/pane_view.hpp"

namespace demo {
namespace {

bool write_png(const std::string& path, Context& ctx) {
  int w = 0, h = 0;
  std::vector<unsigned char> px = ctx.read_pixels(&w, &h);
  return stbi_write_png(path.c_str(), w, h, 3, px.data(), w * 3) != 0;
}

/// The camera to start from: --camera's, else one looking down on the hand a little more.
OrbitCamera framing_start(const Options& opt) {
  OrbitCamera c = opt.camera;
  if (!opt.camera_given) c.pitch_deg = 35;
  return c;
}

/// "OUT/demo.png" -> "OUT/demo"
std::string stem(const std::string& png) { return png.substr(0, png.size() - 4); }

}  // namespace

DemoApp::DemoApp(Options& opt, Context& ctx, Tracking& tracking, bool reproducible)
    : opt_(opt),
      ctx_(ctx),
      tracking_(tracking),
      experiments_(opt, tracking.tracker(), reproducible),
      camera_(framing_start(opt), opt.camera_given, opt.follow),
      sources_(opt.out),
      t_start_(std::chrono::steady_clock::now()) {
  // Single view starts on the tracker's own mode's pane (the library's default unless --mode).
  std::string own = tracking.view(Tracking::index_of(tracking.own_mode())).name;
  for (char& c : own) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  view_.single = own;
  if (opt.view == "on")
    view_.show(own);
  else if (opt.view != "split")
    view_.show(opt.view);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  ImGui::StyleColorsDark();
  io.Fonts->AddFontDefault();  // 13 px, the panels' font
  ImFontConfig big;
  big.SizePixels = 26;  // twice the bitmap font's size: crisp, for the pane labels
  big_font_ = io.Fonts->AddFontDefault(&big);
  imgui_glfw_ = ctx.window() && !opt.headless;
  if (imgui_glfw_) ImGui_ImplGlfw_InitForOpenGL(ctx.window(), true);
  ImGui_ImplOpenGL3_Init("#version 330");
}

DemoApp::~DemoApp() {
  ImGui_ImplOpenGL3_Shutdown();
  if (imgui_glfw_) ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
}

bool DemoApp::init(std::string* error) {
  if (!renderer_.init()) {
    *error = "shaders failed";
    return false;
  }
  return true;
}

int DemoApp::run() {
  for (;; ++frame_) {
    if (ctx_.should_close()) break;
    read_inputs();
    double now_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start_).count();
    plots_.record(tracking_, now_s);
    experiments_.advance();
    int fw = 0, fh = 0;
    ctx_.begin_frame(&fw, &fh);
    draw_frame(fw, fh);
    bool last = opt_.headless && headless_step(fw, fh);
    if (!opt_.headless && opt_.frames_given && frame_ + 1 >= opt_.frames) last = true;
    if (!opt_.layout_out.empty()) write_layout_out(fw, fh);
    ctx_.end_frame();
    if (last) break;
  }
  return exit_code_;
}

// Exactly what a front end sees: the hand poses, then every event.
void DemoApp::read_inputs() {
  tracking_.read();
  const sh_hand_pose& hp = tracking_.own_pose();
  experiments_.on_pose(hp);
  sh_event ev;
  while (sh_tracker_poll_event(tracking_.tracker(), &ev) == SH_OK) {
    if (ev.type == SH_EVENT_FLEX_BEGIN && ev.hand == opt_.hand) ++flex_begins_;
    experiments_.on_event(ev);
    if (ev.type == SH_EVENT_SOURCE_ERROR || ev.type == SH_EVENT_SOURCE_DISCONNECTED)
      last_event_ = "source " + std::to_string(ev.source) + ": " +
                    (ev.type == SH_EVENT_SOURCE_ERROR ? "error" : "disconnected");
    if (ev.type == SH_EVENT_SOURCE_CONNECTED)
      last_event_ = "source " + std::to_string(ev.source) + ": connected";
    if (ev.type == SH_EVENT_RECORDING_ERROR) last_event_ = "recording stopped on an error";
  }
  flexed_seen_ = flexed_seen_ || (hp.flags & SH_HAND_INDEX_FLEXED);
}

void DemoApp::begin_ui_frame(int fw, int fh) {
  if (!imgui_glfw_) {
    ImGuiIO& io = ImGui::GetIO();
    io.DisplaySize = ImVec2(static_cast<float>(fw), static_cast<float>(fh));
    io.DeltaTime = 1.0f / 60.0f;
  }
  ImGui_ImplOpenGL3_NewFrame();
  if (imgui_glfw_) ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
}

std::vector<DemoApp::Pane> DemoApp::panes(const ScreenLayout& layout) const {
  std::vector<ScreenRect> rects = pane_rects(layout.panes, view_.split());
  std::vector<Pane> v;
  for (size_t i = 0; i < rects.size(); ++i) {
    int mode = view_.split()           ? static_cast<int>(i)
               : view_.view == "off"   ? 0
               : view_.view == "paper" ? 1
                                       : 2;
    v.push_back({mode, rects[i]});
  }
  return v;
}

void DemoApp::draw_frame(int fw, int fh) {
  const bool resized = fw != last_w_ || fh != last_h_;
  last_w_ = fw, last_h_ = fh;
  const ScreenLayout layout = compute_layout(fw, fh, opt_.panels);
  begin_ui_frame(fw, fh);
  report_.begin_frame();
  if (imgui_glfw_) {
    camera_.mouse();
    view_.keys();
  }
  // The panels first: a click on "single view" changes this frame's panes.
  if (opt_.panels) {
    draw_status_panel(view_, camera_, tracking_, ctx_.backend_name(), last_event_,
                      {layout.status, resized}, report_);
    sources_.draw(tracking_, {layout.sources, resized}, report_);
    plots_.draw({layout.plots, resized});
    draw_experiments_panel(experiments_, {layout.experiments, resized});
  }
  shown_ = panes(layout);
  // One camera for every pane. It frames the hand of the pane shown alone, or in split view
  // the tracker's own mode's (the best estimate: a drifting OFF hand must not pull the view
  // away from the others), with the truth when there is one.
  std::vector<const sh_hand_pose*> poses;
  const ModeView& framed =
      tracking_.view(shown_.size() == 1 ? shown_.front().mode : tracking_.own_mode());
  poses.push_back(&framed.pose);
  if (framed.other.flags & SH_HAND_ACTIVE) poses.push_back(&framed.other);  // both hands
  if (tracking_.has_truth()) poses.push_back(&tracking_.truth());
  const ScreenRect& first = shown_.front().r;
  camera_.update(poses.data(), static_cast<int>(poses.size()), first.w / std::max(1.0f, first.h),
                 imgui_glfw_ ? ImGui::GetIO().DeltaTime : 1.0f / 60.0f);

  glViewport(0, 0, fw, fh);
  glClearColor(0.08f, 0.08f, 0.10f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  const PaneContent what{opt_.draw_hand, opt_.ghost, opt_.grid};
  for (const Pane& p : shown_) {
    const ModeView& v = tracking_.view(p.mode);
    draw_pane_scene(renderer_, p.r, fh, camera_.camera(), v, tracking_, experiments_, what);
    report_.pane(v, p.r);
    if (opt_.panels) draw_pane_label(v, p.mode, p.r, big_font_, report_);
  }
  glViewport(0, 0, fw, fh);
  ImGui::Render();
  report_.resolve_order();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

bool DemoApp::save_screenshot(const std::string& png, int fw, int fh) {
  bool ok = write_png(png, ctx_);
  std::string json =
      report_.json(fw, fh, tracking_.source_rows(), tracking_.recording(), view_.view);
  ok = LayoutReport::write_file(stem(png) + ".json", json) && ok;
  if (!ok) std::fprintf(stderr, "steadyhand_demo: cannot write %s or its .json\n", png.c_str());
  return ok;
}

void DemoApp::save_masks(int fw, int fh) {
  for (const Pane& p : shown_) {
    const ModeView& v = tracking_.view(p.mode);
    for (int truth = 0; truth < 2; ++truth) {
      glViewport(0, 0, fw, fh);
      glClearColor(0, 0, 0, 1);
      glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
      const bool both = (v.other.flags & SH_HAND_ACTIVE) != 0;
      const sh_hand_pose* other =
          !both   ? nullptr
          : truth ? (tracking_.has_truth_other() ? &tracking_.truth_other() : nullptr)
                  : &v.other;
      if (!truth || tracking_.has_truth())
        draw_pane_mask(renderer_, p.r, fh, camera_.camera(), truth ? tracking_.truth() : v.pose,
                       other);
      std::string path = opt_.out + "/demo_mask_" + v.name + (truth ? "_truth.png" : "_hand.png");
      if (!write_png(path, ctx_)) {
        std::fprintf(stderr, "steadyhand_demo: cannot write %s\n", path.c_str());
        exit_code_ = 1;
      }
    }
  }
}

void DemoApp::write_layout_out(int fw, int fh) {
  auto now = std::chrono::steady_clock::now();
  if (now - last_layout_out_ < std::chrono::milliseconds(300)) return;
  last_layout_out_ = now;
  // The frame first (the back buffer, before the swap), then the JSON that describes it.
  const std::string& f = opt_.layout_out;
  bool ok = write_png(f + ".png.tmp", ctx_) &&
            std::rename((f + ".png.tmp").c_str(), (f + ".png").c_str()) == 0;
  ok = LayoutReport::write_file(
           f, report_.json(fw, fh, tracking_.source_rows(), tracking_.recording(), view_.view)) &&
       ok;
  if (!ok && frame_ < 2) std::fprintf(stderr, "steadyhand_demo: cannot write %s\n", f.c_str());
}

bool DemoApp::headless_step(int fw, int fh) {
  bool last = false;
  const bool finished = tracking_.all_finished();
  const bool flexed = (tracking_.own_pose().flags & SH_HAND_INDEX_FLEXED) != 0;
  bool stale = false;
  for (const sh_pose& s : tracking_.own_pose().segments) stale = stale || (s.flags & SH_POSE_STALE);
  if (opt_.until == "task-done")
    last = experiments_.task() && experiments_.task_saved();
  else if (opt_.until == "flexed")
    last = flexed;
  else if (opt_.until == "static-done")
    last = experiments_.static_test() && experiments_.static_saved();
  else if (opt_.until == "finished")
    last = finished;
  else if (opt_.until == "stale")
    last = stale;  // this frame drew the pose that was judged stale
  // Two frames more once the condition holds: what the end of the task or the static test
  // opens (the Table 1 window) is drawn from its second frame on (ImGui sizes an auto-resized
  // window in its first, unseen); and this frame's poses were read before every source was
  // seen finished, while the last samples still arrived (a fast simulation moves the hand
  // between the reads of the modes and of the truth): the next frames read the final state.
  const bool settles =
      opt_.until == "task-done" || opt_.until == "static-done" || opt_.until == "finished";
  if (last && settles && ++settle_frames_ <= 2) last = false;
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
    save_screenshot(opt_.out + name, fw, fh);
  }
  if (last) {
    if (!save_screenshot(opt_.out + "/demo.png", fw, fh)) exit_code_ = 1;
    if (opt_.masks) save_masks(fw, fh);
  }
  return last;
}

void DemoApp::print_summary() {
  const sh_hand_pose& hp = tracking_.own_pose();
  const sh_pose& palm = hp.segments[SH_SEGMENT_PALM];
  std::printf("frames %ld\n", frame_ + 1);
  std::printf("palm %.4f %.4f %.4f flags 0x%x\n", static_cast<double>(palm.position_m.x),
              static_cast<double>(palm.position_m.y), static_cast<double>(palm.position_m.z),
              palm.flags);
  std::printf("flexed %d (seen %d, flex events %d)\n", (hp.flags & SH_HAND_INDEX_FLEXED) ? 1 : 0,
              flexed_seen_ ? 1 : 0, flex_begins_);
  std::string stale;
  int n_stale = 0;
  for (int s = 0; s < SH_SEGMENT_COUNT; ++s) {
    if (!(hp.segments[s].flags & SH_POSE_STALE)) continue;
    ++n_stale;
    stale += std::string(" ") + sh_segment_name(static_cast<sh_segment>(s));
  }
  std::printf("stale segments %d:%s\n", n_stale, stale.c_str());
  for (int m = 0; m < Tracking::kModes; ++m) {
    const ModeView& v = tracking_.view(m);
    if (!v.has_data)
      std::printf("mode %s: no data\n", v.name);
    else if (v.has_truth)
      std::printf("mode %s: error to truth %.2f deg\n", v.name, static_cast<double>(v.error_deg));
    else
      std::printf("mode %s: drift since start %.2f deg\n", v.name,
                  static_cast<double>(v.drift_deg));
  }
  experiments_.print_summary();
  if (opt_.headless) std::printf("wrote %s/demo.png\n", opt_.out.c_str());
}

}  // namespace demo
