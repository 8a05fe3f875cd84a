// steadyhand demo: the hand tracked live with correction off and on side by side, the
// ground truth on the simulator, live plots, source health, calibration, and the paper's
// experiments (cube task, static test). Links only the public C API (libsteadyhand) and the
// experiments library. Options: `steadyhand_demo --help`; camera and colours: demo/README.md.
#include <sys/stat.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "context.hpp"
#include "gl.hpp"
#include "renderer.hpp"
#include "steadyhand/steadyhand.h"
#include "steadyhand_experiments/cube_task.hpp"
#include "steadyhand_experiments/static_test.hpp"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <stb_image_write.h>

namespace ex = steadyhand::experiments;
using namespace demo;

namespace {

// The usage text, in two parts around the --mode line (print_usage names the default there).
const char* kUsageHead =
    "usage: steadyhand_demo [options] [URI...]\n"
    "  Sources: URIs (docs/uris.md); default sim:?motion=cube_task (the simulated glove with a\n"
    "  simulated participant doing the cube task).\n"
    "  --headless            render offscreen (hidden GLFW window under X, else EGL surfaceless)\n"
    "  --frames N            stop after N frames (headless default 300; windowed: until closed)\n"
    "  --until WHAT          headless: stop at task-done | flexed | static-done | finished\n"
    "  --out DIR             where screenshots and CSVs go (default demo_out; created)\n"
    "  --shot-every K        headless: a screenshot every K frames as well (default 0: last only)\n"
    "  --size WxH            frame size (default 1280x720)\n"
    "  --hand left|right     the hand shown and used by the task (default right)\n";
const char* kUsageTail =
    "  --view split|on|off   both views, or only the corrected / uncorrected one (default split)\n"
    "  --no-panels --no-hand --no-ghost --no-grid   hide parts of the frame (tests)\n"
    "  --camera YAW,PITCH,DIST,TX,TY,TZ   the orbit camera (degrees, metres)\n"
    "  --cube-task           start the cube task at once   --subject ID   --trials N (default 3)\n"
    "  --static-test         start the static test at once --static-minutes M (default 5)\n"
    "  --static-speed K      simulated static test: K times real time (default 30)\n";

/// What --mode accepts: the user's explicit choice of a mode, by name.
const struct {
  const char* name;
  sh_filter_mode mode;
} kModes[] = {{"improved", SH_FILTER_MODE_IMPROVED}, {"paper", SH_FILTER_MODE_PAPER}};

/// The library's own default correction mode (sh_tracker_desc_init), used unless --mode says.
sh_filter_mode library_default_mode() {
  sh_tracker_desc desc;
  sh_tracker_desc_init(&desc);
  return desc.filter_mode;
}

/// The usage text, naming the library's default mode as it is.
void print_usage(FILE* f) {
  const char* name = ex::mode_name(library_default_mode());
  for (const auto& m : kModes) {
    if (m.mode == library_default_mode()) name = m.name;
  }
  std::fputs(kUsageHead, f);
  std::fprintf(f,
               "  --mode improved|paper correction mode of the corrected view (default: the "
               "library's,\n                        %s)\n",
               name);
  std::fputs(kUsageTail, f);
}

struct Options {
  std::vector<std::string> uris;
  bool headless = false;
  long frames = 300;
  bool frames_given = false;
  std::string until;
  std::string out = "demo_out";
  long shot_every = 0;
  int width = 1280, height = 720;
  sh_hand hand = SH_HAND_RIGHT;
  sh_filter_mode mode = library_default_mode();  // --mode overrides it
  std::string view = "split";
  bool panels = true, draw_hand = true, ghost = true, grid = true;
  OrbitCamera camera;
  bool cube_task = false, static_test = false;
  std::string subject = "sim01";
  int trials = 3;
  double static_minutes = 5.0, static_speed = 30.0;
};

bool parse_number(const char* s, double* out) {
  char* end = nullptr;
  double v = std::strtod(s, &end);
  if (end == s || *end != '\0' || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

int parse(int argc, char** argv, Options* o) {
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&](const char** v) {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "steadyhand_demo: %s needs a value\n", a.c_str());
        return false;
      }
      *v = argv[++i];
      return true;
    };
    auto number = [&](double lo, double hi, double* out) {
      const char* v = nullptr;
      if (!value(&v)) return false;
      if (!parse_number(v, out) || *out < lo || *out > hi) {
        std::fprintf(stderr, "steadyhand_demo: %s needs a number in [%g, %g], got '%s'\n",
                     a.c_str(), lo, hi, v);
        return false;
      }
      return true;
    };
    const char* v = nullptr;
    double d = 0;
    if (a == "--help" || a == "-h") {
      print_usage(stdout);
      return 0;
    } else if (a == "--headless") {
      o->headless = true;
    } else if (a == "--frames") {
      if (!number(1, 1e9, &d)) return 2;
      o->frames = static_cast<long>(d);
      o->frames_given = true;
    } else if (a == "--until") {
      if (!value(&v)) return 2;
      o->until = v;
      if (o->until != "task-done" && o->until != "flexed" && o->until != "static-done" &&
          o->until != "finished") {
        std::fprintf(stderr,
                     "steadyhand_demo: --until takes task-done, flexed, static-done or finished\n");
        return 2;
      }
    } else if (a == "--out") {
      if (!value(&v)) return 2;
      o->out = v;
    } else if (a == "--shot-every") {
      if (!number(0, 1e9, &d)) return 2;
      o->shot_every = static_cast<long>(d);
    } else if (a == "--size") {
      if (!value(&v)) return 2;
      int w = 0, h = 0;
      char x = 0;
      if (std::sscanf(v, "%d%c%d", &w, &x, &h) != 3 || x != 'x' || w < 64 || h < 64 || w > 8192 ||
          h > 8192) {
        std::fprintf(stderr, "steadyhand_demo: --size takes WxH (64..8192), got '%s'\n", v);
        return 2;
      }
      o->width = w;
      o->height = h;
    } else if (a == "--hand") {
      if (!value(&v)) return 2;
      if (std::strcmp(v, "left") == 0)
        o->hand = SH_HAND_LEFT;
      else if (std::strcmp(v, "right") == 0)
        o->hand = SH_HAND_RIGHT;
      else
        return std::fprintf(stderr, "steadyhand_demo: --hand left|right\n"), 2;
    } else if (a == "--mode") {
      if (!value(&v)) return 2;
      bool known = false;
      for (const auto& m : kModes) {
        if (std::strcmp(v, m.name) == 0) {
          o->mode = m.mode;
          known = true;
        }
      }
      if (!known) return std::fprintf(stderr, "steadyhand_demo: --mode improved|paper\n"), 2;
    } else if (a == "--view") {
      if (!value(&v)) return 2;
      o->view = v;
      if (o->view != "split" && o->view != "on" && o->view != "off") {
        return std::fprintf(stderr, "steadyhand_demo: --view split|on|off\n"), 2;
      }
    } else if (a == "--no-panels") {
      o->panels = false;
    } else if (a == "--no-hand") {
      o->draw_hand = false;
    } else if (a == "--no-ghost") {
      o->ghost = false;
    } else if (a == "--no-grid") {
      o->grid = false;
    } else if (a == "--camera") {
      if (!value(&v)) return 2;
      float c[6];
      if (std::sscanf(v, "%f,%f,%f,%f,%f,%f", &c[0], &c[1], &c[2], &c[3], &c[4], &c[5]) != 6 ||
          !(c[2] > 0.01f)) {
        std::fprintf(stderr,
                     "steadyhand_demo: --camera YAW,PITCH,DIST,TX,TY,TZ (DIST > 0.01), got '%s'\n",
                     v);
        return 2;
      }
      o->camera.yaw_deg = c[0];
      o->camera.pitch_deg = std::clamp(c[1], -89.0f, 89.0f);
      o->camera.distance_m = c[2];
      o->camera.target = {c[3], c[4], c[5]};
    } else if (a == "--cube-task") {
      o->cube_task = true;
    } else if (a == "--subject") {
      if (!value(&v)) return 2;
      o->subject = v;
    } else if (a == "--trials") {
      if (!number(1, 1000, &d)) return 2;
      o->trials = static_cast<int>(d);
    } else if (a == "--static-test") {
      o->static_test = true;
    } else if (a == "--static-minutes") {
      if (!number(0.01, 24 * 60, &d)) return 2;
      o->static_minutes = d;
    } else if (a == "--static-speed") {
      if (!number(0, 1e6, &d)) return 2;
      o->static_speed = d;
    } else if (a.rfind("--", 0) == 0) {
      std::fprintf(stderr, "steadyhand_demo: unknown option %s\n", a.c_str());
      print_usage(stderr);
      return 2;
    } else {
      o->uris.push_back(a);
    }
  }
  if (o->uris.empty()) o->uris.emplace_back("sim:?motion=cube_task");
  return -1;
}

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

/// Rolling history for the live plots.
struct History {
  static constexpr size_t kMax = 600;
  struct Row {
    double t;
    float q[3][4];   // palm, index proximal, index intermediate (corrected)
    float bias[3];   // |estimated gyro bias|, deg/s
    float alpha[3];  // stillness alpha
    float err[3];    // error to truth, deg (NaN if unknown)
  };
  std::deque<Row> rows;
  void push(const Row& r) {
    rows.push_back(r);
    if (rows.size() > kMax) rows.pop_front();
  }
};

float angle_deg(const sh_quat& a, const sh_quat& b) {
  double d = std::fabs(static_cast<double>(a.x) * b.x + static_cast<double>(a.y) * b.y +
                       static_cast<double>(a.z) * b.z + static_cast<double>(a.w) * b.w);
  return static_cast<float>(2.0 * std::acos(std::min(1.0, d)) * 180.0 / M_PI);
}

/// Several series in one ImGui plot box.
void plot_lines(const char* label, const std::vector<std::vector<float>>& series,
                const ImU32* colours, float lo, float hi, ImVec2 size) {
  ImGui::TextUnformatted(label);
  ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(p0, ImVec2(p0.x + size.x, p0.y + size.y), IM_COL32(25, 27, 32, 255));
  dl->AddRect(p0, ImVec2(p0.x + size.x, p0.y + size.y), IM_COL32(90, 90, 100, 255));
  for (size_t s = 0; s < series.size(); ++s) {
    const auto& v = series[s];
    if (v.size() < 2) continue;
    for (size_t i = 1; i < v.size(); ++i) {
      if (!std::isfinite(v[i - 1]) || !std::isfinite(v[i])) continue;
      auto pt = [&](size_t k) {
        float x = p0.x + size.x * static_cast<float>(k) / static_cast<float>(v.size() - 1);
        float y = p0.y + size.y * (1.0f - (std::clamp(v[k], lo, hi) - lo) / (hi - lo));
        return ImVec2(x, y);
      };
      dl->AddLine(pt(i - 1), pt(i), colours[s], 1.5f);
    }
  }
  ImGui::Dummy(size);
}

const char* state_name(sh_source_state s) {
  const char* name = sh_source_state_name(s);
  return name ? name : "?";
}

bool make_dir(const std::string& d) {
  return ::mkdir(d.c_str(), 0777) == 0 || errno == EEXIST;
}

bool save_png(const std::string& path, Context& ctx) {
  int w = 0, h = 0;
  std::vector<unsigned char> px = ctx.read_pixels(&w, &h);
  return stbi_write_png(path.c_str(), w, h, 3, px.data(), w * 3) != 0;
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
  int exit_code = 0;
  {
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

    std::unique_ptr<ex::CubeTask> task;
    char subject[64];
    std::snprintf(subject, sizeof subject, "%s", opt.subject.c_str());
    int trials = opt.trials;
    bool task_saved = false;
    std::string task_csv = opt.out + "/cube_results.csv", table_csv = opt.out + "/cube_table1.csv";
    auto start_task = [&]() {
      ex::CubeTaskConfig c;
      c.subject_id = subject;
      c.trials = trials;
      c.hand = opt.hand;
      task = std::make_unique<ex::CubeTask>(c);
      task_saved = false;
    };
    if (opt.cube_task) start_task();

    std::unique_ptr<ex::StaticTestSession> static_session;
    ex::StaticTest* static_test = nullptr;
    std::unique_ptr<ex::StaticTest> static_on_main;
    bool static_saved = false;
    std::string static_csv = opt.out + "/static_test.csv",
                static_png = opt.out + "/static_test.png";
    auto start_static = [&]() {
      ex::StaticTestOptions so;
      so.duration_s = opt.static_minutes * 60.0;
      static_saved = false;
      static_on_main.reset();
      static_session.reset();
      if (reproducible) {
        // A still glove in simulated time, paced so that it can be watched.
        char uri[160];
        std::snprintf(uri, sizeof uri, "sim:?motion=static&realtime=0&duration_s=%.3f&speed=%g",
                      so.duration_s, opt.static_speed);
        static_session = std::make_unique<ex::StaticTestSession>();
        std::string e;
        if (!static_session->open({uri}, true, so, &e)) {
          std::fprintf(stderr, "steadyhand_demo: static test: %s\n", e.c_str());
          static_session.reset();
          static_test = nullptr;
          return;
        }
        static_test = static_session->test();
      } else {
        // Live devices: keep them still; the main tracker gives its mode (--mode) and OFF.
        static_on_main =
            std::make_unique<ex::StaticTest>(tracker, opt.mode, nullptr, SH_FILTER_MODE_OFF, so);
        static_test = static_on_main.get();
      }
    };
    if (opt.static_test) start_static();

    History hist;
    std::string view = opt.view;
    bool correction_on_single = view != "off";
    long frame = 0;
    bool flexed_seen = false;
    auto t_start = std::chrono::steady_clock::now();
    std::string last_event;
    int flex_begins = 0;
    int frames_after_finish = 0;
    sh_hand_pose hp{}, hp_off{}, hp_truth{};
    for (;; ++frame) {
      if (ctx.should_close()) break;
      // 1. Input, exactly what a front end sees: the hand pose, then every event.
      sh_tracker_get_hand_pose(tracker, opt.hand, &hp);
      if (tracker_off) sh_tracker_get_hand_pose(tracker_off, opt.hand, &hp_off);
      bool have_truth = false;
      hp_truth = sh_hand_pose{};
      for (int s = 0; s < SH_SEGMENT_COUNT; ++s) {
        if (sh_tracker_get_segment_truth(tracker, opt.hand, static_cast<sh_segment>(s),
                                         &hp_truth.segments[s]) == SH_OK)
          have_truth = true;
      }
      if (task) task->on_pose(hp);
      sh_event ev;
      while (sh_tracker_poll_event(tracker, &ev) == SH_OK) {
        if (ev.type == SH_EVENT_FLEX_BEGIN && ev.hand == opt.hand) ++flex_begins;
        if (task) task->on_event(ev);
        if (ev.type == SH_EVENT_SOURCE_ERROR || ev.type == SH_EVENT_SOURCE_DISCONNECTED)
          last_event = "source problem";
      }
      if (tracker_off) {
        while (sh_tracker_poll_event(tracker_off, &ev) == SH_OK) {
        }
      }
      bool flexed = (hp.flags & SH_HAND_INDEX_FLEXED) != 0;
      flexed_seen = flexed_seen || flexed;
      // 2. Plot history from the IMU channels' states.
      {
        History::Row row{};
        row.t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
        const sh_segment segs[3] = {SH_SEGMENT_PALM, SH_SEGMENT_INDEX_PROXIMAL,
                                    SH_SEGMENT_INDEX_INTERMEDIATE};
        uint32_t n = 0;
        sh_channel_info ch[SH_MAX_CHANNELS];
        for (auto& c : ch) c.struct_size = sizeof c;
        sh_tracker_enumerate_channels(tracker, SH_MAX_CHANNELS, &n, ch);
        for (int k = 0; k < 3; ++k) {
          row.err[k] = NAN;
          const sh_pose& p = hp.segments[segs[k]];
          row.q[k][0] = p.orientation.x, row.q[k][1] = p.orientation.y,
          row.q[k][2] = p.orientation.z, row.q[k][3] = p.orientation.w;
          for (uint32_t i = 0; i < std::min<uint32_t>(n, SH_MAX_CHANNELS); ++i) {
            if (ch[i].kind != SH_CHANNEL_IMU || ch[i].hand != opt.hand || ch[i].segment != segs[k])
              continue;
            sh_channel_state st{};
            st.struct_size = sizeof st;
            if (sh_tracker_get_channel_state(tracker, ch[i].id, &st) != SH_OK) continue;
            sh_vec3 b = st.gyro_bias_rad_s;
            row.bias[k] =
                static_cast<float>(std::sqrt(b.x * b.x + b.y * b.y + b.z * b.z) * 180.0 / M_PI);
            row.alpha[k] = st.stillness_alpha;
            if (st.flags & SH_CHANNEL_HAS_TRUTH)
              row.err[k] = angle_deg(st.orientation, st.orientation_truth);
          }
        }
        hist.push(row);
      }
      // 3. The static test, polled many times a frame (its data arrive faster than frames).
      if (static_test && !static_test->done()) {
        auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(6);
        while (static_test->poll() && std::chrono::steady_clock::now() < until) {
        }
      }
      if (static_test && static_test->done() && !static_saved) {
        std::string e;
        static_saved = static_test->write_csv(static_csv, &e) &&
                       static_test->write_png(static_png, 1500, 900, &e);
        if (!static_saved) std::fprintf(stderr, "steadyhand_demo: %s\n", e.c_str());
        static_saved = true;
      }
      if (task && task->phase() == ex::CubePhase::Done && !task_saved) {
        std::string e;
        if (!ex::write_results_csv(task_csv, task->results(), &e) ||
            !ex::write_table1_csv(table_csv, ex::table1(task->results()), &e)) {
          std::fprintf(stderr, "steadyhand_demo: %s\n", e.c_str());
        }
        task_saved = true;
      }

      // 4. Render.
      int fw = 0, fh = 0;
      ctx.begin_frame(&fw, &fh);
      if (opt.headless || !ctx.window()) {
        ImGuiIO& io = ImGui::GetIO();
        io.DisplaySize = ImVec2(static_cast<float>(fw), static_cast<float>(fh));
        io.DeltaTime = 1.0f / 60.0f;
      }
      ImGui_ImplOpenGL3_NewFrame();
      if (ctx.window() && !opt.headless) ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      // Orbit / zoom with the mouse where no panel wants it.
      if (!opt.headless) {
        ImGuiIO& io = ImGui::GetIO();
        if (!io.WantCaptureMouse) {
          if (ImGui::IsMouseDragging(ImGuiMouseButton_Left)) {
            opt.camera.yaw_deg -= io.MouseDelta.x * 0.3f;
            opt.camera.pitch_deg =
                std::clamp(opt.camera.pitch_deg + io.MouseDelta.y * 0.3f, -89.0f, 89.0f);
          }
          if (io.MouseWheel != 0)
            opt.camera.distance_m =
                std::clamp(opt.camera.distance_m * std::pow(0.9f, io.MouseWheel), 0.1f, 20.0f);
        }
      }
      struct Pane {
        int x, w;
        bool corrected;
      };
      Pane panes[2] = {{0, fw, correction_on_single}, {0, 0, true}};
      size_t pane_count = 1;
      if (view == "split") {
        panes[0] = {0, fw / 2, false};
        panes[1] = {fw / 2, fw - fw / 2, true};
        pane_count = 2;
      }
      for (size_t i = 0; i < pane_count; ++i) {
        const Pane& p = panes[i];
        renderer.begin(p.x, 0, p.w, fh, opt.camera, true);
        if (opt.grid) renderer.grid_and_axes();
        const sh_hand_pose* shown = p.corrected ? &hp : (tracker_off ? &hp_off : nullptr);
        if (opt.draw_hand && shown) renderer.hand(*shown, flexed, false);
        if (opt.ghost && have_truth) renderer.hand(hp_truth, false, true);
        if (task && task->phase() != ex::CubePhase::WaitingForHand &&
            task->phase() != ex::CubePhase::Done) {
          ex::Vec3 c = task->current_cube_centre();
          Rgba col = task->phase() == ex::CubePhase::Blue ? Rgba{0.2f, 0.4f, 1.0f, 0.45f}
                                                          : Rgba{0.95f, 0.15f, 0.12f, 0.45f};
          renderer.cube({static_cast<float>(c.x), static_cast<float>(c.y), static_cast<float>(c.z)},
                        static_cast<float>(ex::kCubeEdge_m), col);
        }
        renderer.flush();
        if (opt.panels) {
          ImGui::SetNextWindowPos(ImVec2(static_cast<float>(p.x) + 8, static_cast<float>(fh) - 34));
          ImGui::SetNextWindowBgAlpha(0.5f);
          ImGui::Begin(p.corrected ? "##lblon" : "##lbloff", nullptr,
                       ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                           ImGuiWindowFlags_NoInputs);
          if (p.corrected) {
            ImGui::Text("correction ON (%s)%s", ex::mode_name(opt.mode),
                        have_truth && opt.ghost ? "  -  ghost: truth" : "");
          } else if (tracker_off) {
            ImGui::Text("correction OFF (gyro only)%s",
                        have_truth && opt.ghost ? "  -  ghost: truth" : "");
          } else {
            ImGui::Text("correction OFF: needs sim: or replay: sources");
          }
          ImGui::End();
        }
      }
      glViewport(0, 0, fw, fh);
      if (opt.panels) {
        ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
        ImGui::SetNextWindowSize(ImVec2(330, 0), ImGuiCond_FirstUseEver);
        ImGui::Begin("steadyhand");
        ImGui::Text("%s, %.0f fps", ctx.backend_name(),
                    static_cast<double>(ImGui::GetIO().Framerate));
        for (sh_source_id id : sources) {
          sh_source_status st{};
          st.struct_size = sizeof st;
          if (sh_tracker_get_source_status(tracker, id, &st) != SH_OK) continue;
          ImGui::Separator();
          ImGui::TextWrapped("%s", st.uri);
          ImGui::Text("%s  %.0f Hz  %llu packets  %llu errors", state_name(st.state),
                      st.sample_rate_hz, static_cast<unsigned long long>(st.packets),
                      static_cast<unsigned long long>(st.errors));
          if (st.last_error[0]) ImGui::TextColored(ImVec4(1, 0.5f, 0.4f, 1), "%s", st.last_error);
        }
        int stale = 0;
        for (const auto& s : hp.segments) stale += (s.flags & SH_POSE_STALE) ? 1 : 0;
        ImGui::Text("hand: %s%s, %d stale segments",
                    (hp.flags & SH_HAND_ACTIVE) ? "active" : "no data", flexed ? ", FLEXED" : "",
                    stale);
        if (ImGui::Button("Calibrate (flat hand)")) {
          sh_result r = sh_tracker_calibrate_flat_hand(tracker, opt.hand, 1);
          last_event = SH_SUCCEEDED(r) ? "calibrated"
                                       : std::string("calibration: ") + sh_get_last_error_message();
        }
        ImGui::SameLine();
        if (ImGui::Button(view == "split"        ? "Single view"
                          : correction_on_single ? "Correction: ON"
                                                 : "Correction: OFF")) {
          if (view == "split") {
            view = "on";
            correction_on_single = true;
          } else {
            correction_on_single = !correction_on_single;
          }
        }
        if (view != "split") {
          ImGui::SameLine();
          if (ImGui::Button("Split")) view = "split";
        }
        if (!last_event.empty()) ImGui::TextUnformatted(last_event.c_str());
        ImGui::End();

        // Live plots.
        ImGui::SetNextWindowPos(ImVec2(static_cast<float>(fw) - 368, 8), ImGuiCond_FirstUseEver);
        ImGui::SetNextWindowSize(ImVec2(360, 0), ImGuiCond_FirstUseEver);
        ImGui::Begin("Live plots (last 10 s)");
        const char* names[3] = {"palm", "index proximal", "index intermediate"};
        const ImU32 qcol[4] = {IM_COL32(230, 70, 60, 255), IM_COL32(80, 200, 90, 255),
                               IM_COL32(80, 140, 255, 255), IM_COL32(230, 230, 230, 255)};
        for (int k = 0; k < 3; ++k) {
          std::vector<std::vector<float>> s(4);
          for (const auto& r : hist.rows) {
            for (int c = 0; c < 4; ++c) s[static_cast<size_t>(c)].push_back(r.q[k][c]);
          }
          char label[64];
          std::snprintf(label, sizeof label, "%s quaternion (x y z w)", names[k]);
          plot_lines(label, s, qcol, -1.0f, 1.0f, ImVec2(340, 48));
        }
        std::vector<std::vector<float>> bias(3), alpha(3), errs(3);
        float bmax = 0.5f, emax = 1.0f;
        for (const auto& r : hist.rows) {
          for (size_t k = 0; k < 3; ++k) {
            bias[k].push_back(r.bias[k]);
            alpha[k].push_back(r.alpha[k]);
            errs[k].push_back(r.err[k]);
            bmax = std::max(bmax, r.bias[k]);
            if (std::isfinite(r.err[k])) emax = std::max(emax, r.err[k]);
          }
        }
        char lbl[80];
        std::snprintf(lbl, sizeof lbl, "estimated gyro bias, deg/s (0..%.1f)",
                      static_cast<double>(bmax));
        plot_lines(lbl, bias, qcol, 0, bmax, ImVec2(340, 40));
        plot_lines("stillness alpha (0..1)", alpha, qcol, 0, 1, ImVec2(340, 40));
        std::snprintf(lbl, sizeof lbl, "error to truth, deg (0..%.1f)", static_cast<double>(emax));
        plot_lines(lbl, errs, qcol, 0, emax, ImVec2(340, 40));
        ImGui::TextDisabled("red palm, green proximal, blue intermediate");
        ImGui::End();

        // The paper's experiments.
        ImGui::SetNextWindowPos(ImVec2(8, static_cast<float>(fh) - 330), ImGuiCond_FirstUseEver);
        ImGui::SetNextWindowSize(ImVec2(400, 0), ImGuiCond_FirstUseEver);
        ImGui::Begin("Experiments");
        if (ImGui::CollapsingHeader("Cube task (docs/cube-task.md)",
                                    ImGuiTreeNodeFlags_DefaultOpen)) {
          ImGui::InputText("subject id", subject, sizeof subject);
          ImGui::SliderInt("trials", &trials, 1, 30);
          if (ImGui::Button(task ? "Restart" : "Start")) start_task();
          if (task) {
            const char* ph[] = {"waiting for the hand", "blue start cube", "red cube", "done"};
            ImGui::SameLine();
            if (task->phase() == ex::CubePhase::Red) {
              ImGui::Text("trial %d: red cube %d (%s)%s", task->trial(), task->current_red() + 1,
                          ex::cube_name(task->current_red()),
                          task->touching() ? " - touching" : "");
            } else {
              ImGui::Text("trial %d: %s%s", task->trial(), ph[static_cast<int>(task->phase())],
                          task->touching() ? " - touching" : "");
            }
            std::string cur;
            for (size_t i = 0; i < task->current_times().size(); ++i) {
              char b[32];
              std::snprintf(b, sizeof b, "%s %.2f s  ", ex::cube_name(static_cast<int>(i)),
                            task->current_times()[i]);
              cur += b;
            }
            if (!cur.empty()) ImGui::TextUnformatted(cur.c_str());
            for (const auto& r : task->results()) {
              ImGui::Text("trial %d: %.2f %.2f %.2f %.2f %.2f  total %.2f s", r.trial, r.time_s[0],
                          r.time_s[1], r.time_s[2], r.time_s[3], r.time_s[4], r.total_s);
            }
            if (task->phase() == ex::CubePhase::Done) {
              ImGui::TextUnformatted(ex::format_table1(ex::table1(task->results())).c_str());
              ImGui::Text("saved %s", table_csv.c_str());
            }
          }
        }
        if (ImGui::CollapsingHeader("Static test (paper Figs. 11/12)",
                                    ImGuiTreeNodeFlags_DefaultOpen)) {
          if (ImGui::Button(static_test ? "Restart static test" : "Run static test"))
            start_static();
          if (static_test) {
            ImGui::SameLine();
            ImGui::Text("%.0f / %.0f s%s", static_test->elapsed_s(),
                        static_test->options().duration_s, static_test->done() ? " (done)" : "");
            const auto& ser = static_test->series();
            for (const auto& s : ser) {
              if (s.t_s.empty()) continue;
              ImGui::Text("%-19s %-8s drift %7.2f deg", s.segment.c_str(), ex::mode_name(s.mode),
                          s.drift_deg.back());
            }
            // Quaternion components of the palm, OFF vs corrected, as in Figs. 11/12.
            for (sh_filter_mode m :
                 {SH_FILTER_MODE_OFF, SH_FILTER_MODE_PAPER, SH_FILTER_MODE_IMPROVED}) {
              int idx = static_test->find("palm", m);
              if (idx < 0) continue;
              const auto& s = ser[static_cast<size_t>(idx)];
              std::vector<std::vector<float>> q(4);
              for (const auto& v : s.q) {
                for (size_t c = 0; c < 4; ++c) q[c].push_back(v[c]);
              }
              char b[64];
              std::snprintf(b, sizeof b, "palm quaternion, %s", ex::mode_name(m));
              plot_lines(b, q, qcol, -1, 1, ImVec2(400, 40));
            }
            if (static_saved) ImGui::Text("saved %s", static_csv.c_str());
          }
        }
        ImGui::End();
      }
      ImGui::Render();
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

      // 5. Headless bookkeeping: screenshots and the stop condition.
      bool last = false;
      if (opt.headless) {
        bool finished = true;
        for (sh_source_id id : sources) {
          sh_source_status st{};
          st.struct_size = sizeof st;
          if (sh_tracker_get_source_status(tracker, id, &st) == SH_OK &&
              st.state != SH_SOURCE_FINISHED && st.state != SH_SOURCE_FAILED)
            finished = false;
        }
        if (opt.until == "task-done")
          last = task && task_saved;
        else if (opt.until == "flexed")
          last = flexed;
        else if (opt.until == "static-done")
          last = static_test && static_saved;
        else if (opt.until == "finished")
          last = finished;
        // Nothing more will come once every source has finished: stop waiting for the task
        // or a flex (the static test ends with its own sources).
        bool awaits_main = opt.until == "task-done" || opt.until == "flexed";
        if (awaits_main && finished && !last && ++frames_after_finish > 5) {
          last = true;
          std::printf("# every source finished before --until %s was met\n", opt.until.c_str());
        }
        if (frame + 1 >= opt.frames) last = true;
        if (opt.shot_every > 0 && frame % opt.shot_every == 0) {
          char name[64];
          std::snprintf(name, sizeof name, "/frame_%05ld.png", frame);
          save_png(opt.out + name, ctx);
        }
        if (last) {
          if (!save_png(opt.out + "/demo.png", ctx)) {
            std::fprintf(stderr, "steadyhand_demo: cannot write %s/demo.png\n", opt.out.c_str());
            exit_code = 1;
          }
        }
      }
      if (!opt.headless && opt.frames_given && frame + 1 >= opt.frames) last = true;
      ctx.end_frame();
      if (last) break;
    }

    // Summary.
    const sh_pose& palm = hp.segments[SH_SEGMENT_PALM];
    std::printf("frames %ld\n", frame + 1);
    if (tracker_off) {
      std::printf("pose time %.3f s (correction off view: %.3f s)\n",
                  static_cast<double>(hp.timestamp_ns) * 1e-9,
                  static_cast<double>(hp_off.timestamp_ns) * 1e-9);
    }
    std::printf("palm %.4f %.4f %.4f flags 0x%x\n", static_cast<double>(palm.position_m.x),
                static_cast<double>(palm.position_m.y), static_cast<double>(palm.position_m.z),
                palm.flags);
    std::printf("flexed %d (seen %d, flex events %d)\n", (hp.flags & SH_HAND_INDEX_FLEXED) ? 1 : 0,
                flexed_seen ? 1 : 0, flex_begins);
    if (task) {
      std::printf("cube task: subject %s, %zu of %d trials, %d acquisitions, %d flexes\n", subject,
                  task->results().size(), trials, task->acquisitions(), task->flex_events());
      for (const auto& r : task->results()) {
        std::printf("trial %d: front %.3f left %.3f right %.3f up %.3f down %.3f total %.3f\n",
                    r.trial, r.time_s[0], r.time_s[1], r.time_s[2], r.time_s[3], r.time_s[4],
                    r.total_s);
      }
      if (!task->results().empty()) {
        std::fputs(ex::format_table1(ex::table1(task->results())).c_str(), stdout);
        if (!task_saved) {
          std::string e;
          ex::write_results_csv(task_csv, task->results(), &e);
          ex::write_table1_csv(table_csv, ex::table1(task->results()), &e);
        }
        std::printf("wrote %s and %s\n", task_csv.c_str(), table_csv.c_str());
      }
    }
    if (static_test) {
      std::printf("static test: %.1f of %.1f s\n", static_test->elapsed_s(),
                  static_test->options().duration_s);
      std::fputs(static_test->summary().c_str(), stdout);
      if (static_saved) std::printf("wrote %s and %s\n", static_csv.c_str(), static_png.c_str());
    }
    if (opt.headless) std::printf("wrote %s/demo.png\n", opt.out.c_str());

    ImGui_ImplOpenGL3_Shutdown();
    if (ctx.window() && !opt.headless) ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    static_session.reset();
    static_on_main.reset();
  }
  sh_tracker_destroy(tracker_off);
  sh_tracker_destroy(tracker);
  return exit_code;
}
