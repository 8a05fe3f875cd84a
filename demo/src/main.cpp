// steadyhand demo: the hand tracked live with correction off and on side by side, the
// ground truth on the simulator, live plots, source health, calibration, and the paper's
// experiments (cube task, static test). Links only the public C API (libsteadyhand) and the
// experiments library. Options: `steadyhand_demo --help`; camera and colours: demo/README.md.
#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <string>
#include <vector>

#include "context.hpp"
#include "demo_app.hpp"
#include "gl.hpp"
#include "options.hpp"
#include "renderer.hpp"
#include "steadyhand/steadyhand.h"
#include "steadyhand_experiments/static_test.hpp"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

namespace ex = steadyhand::experiments;
using namespace demo;

namespace {

/// A tracker with the given sources, started.
sh_tracker* open_tracker(const std::vector<std::string>& uris, sh_filter_mode mode,
                         std::vector<sh_source_id>* ids, std::string* err) {
  sh_tracker_desc desc;
  sh_tracker_desc_init(&desc);
  desc.filter_mode = mode;
  sh_tracker* t = nullptr;
  if (SH_FAILED(sh_tracker_create(&desc, &t))) {
    *err = sh_get_last_error_message();
    return nullptr;
  }
  for (const auto& u : uris) {
    sh_source_id id = 0;
    sh_result r = sh_tracker_add_source(t, u.c_str(), &id);
    if (SH_FAILED(r)) {
      *err = "source '" + u + "': " + sh_result_string(r) + ": " + sh_get_last_error_message();
      sh_tracker_destroy(t);
      return nullptr;
    }
    if (ids) ids->push_back(id);
  }
  if (SH_FAILED(sh_tracker_start(t))) {
    *err = sh_get_last_error_message();
    sh_tracker_destroy(t);
    return nullptr;
  }
  return t;
}

bool make_dir(const std::string& d) { return ::mkdir(d.c_str(), 0777) == 0 || errno == EEXIST; }

/// Renders the frames of one run (the trackers and the GL context made); the exit code.
int run_frames(Options& opt, Context& ctx, sh_tracker* tracker, sh_tracker* tracker_off,
               const std::vector<sh_source_id>& sources, bool reproducible) {
  Renderer renderer;
  if (!renderer.init()) {
    std::fprintf(stderr, "steadyhand_demo: shaders failed\n");
    return 1;
  }
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  ImGui::StyleColorsDark();
  if (ctx.window()) ImGui_ImplGlfw_InitForOpenGL(ctx.window(), !opt.headless);
  ImGui_ImplOpenGL3_Init("#version 330");
  int exit_code;
  {
    DemoApp app(opt, ctx, renderer, tracker, tracker_off, sources, reproducible);
    exit_code = app.run();
    app.print_summary();
  }
  ImGui_ImplOpenGL3_Shutdown();
  if (ctx.window() && !opt.headless) ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  return exit_code;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  int rc = parse(argc, argv, &opt);
  if (rc >= 0) return rc;
  if (!make_dir(opt.out)) {
    std::fprintf(stderr, "steadyhand_demo: cannot create '%s'\n", opt.out.c_str());
    return 1;
  }
  bool reproducible = true;
  for (const auto& u : opt.uris) reproducible = reproducible && ex::uri_is_reproducible(u);

  std::string err;
  std::vector<sh_source_id> sources;
  sh_tracker* tracker = open_tracker(opt.uris, opt.mode, &sources, &err);
  if (!tracker) {
    std::fprintf(stderr, "steadyhand_demo: %s\n", err.c_str());
    return 1;
  }
  // Correction off: a second tracker on the same data (simulated or recorded sources). A
  // recording is re-filtered in that tracker's mode (filter=tracker), not the recorded one.
  std::vector<std::string> off_uris;
  for (const auto& u : opt.uris) {
    bool replay =
        u.size() > 7 && (u.compare(0, 7, "replay:") == 0 || u.compare(0, 7, "REPLAY:") == 0);
    off_uris.push_back(replay && u.find("filter=") == std::string::npos
                           ? u + (u.find('?') == std::string::npos ? "?" : "&") + "filter=tracker"
                           : u);
  }
  sh_tracker* tracker_off =
      reproducible ? open_tracker(off_uris, SH_FILTER_MODE_OFF, nullptr, &err) : nullptr;

  Context ctx;
  if (!ctx.create(opt.headless, opt.width, opt.height, &err)) {
    std::fprintf(stderr, "steadyhand_demo: %s\n", err.c_str());
    sh_tracker_destroy(tracker_off);
    sh_tracker_destroy(tracker);
    return 1;
  }
  std::printf("# steadyhand demo %s on %s: %s\n", sh_get_version_string(), ctx.backend_name(),
              reinterpret_cast<const char*>(glGetString(GL_RENDERER)));
  int exit_code = run_frames(opt, ctx, tracker, tracker_off, sources, reproducible);
  sh_tracker_destroy(tracker_off);
  sh_tracker_destroy(tracker);
  return exit_code;
}
