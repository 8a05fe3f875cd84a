#include "options.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "steadyhand_experiments/static_test.hpp"

namespace ex = steadyhand::experiments;

namespace demo {
namespace {

// The usage text, in two parts around the --mode line (print_usage names the default there).
const char* kUsageHead =
    "usage: steadyhand_demo [options] [URI...]\n"
    "  Sources: URIs (docs/uris.md); default sim:?motion=cube_task (the simulated glove with a\n"
    "  simulated participant doing the cube task).\n"
    "  --headless            render offscreen (hidden GLFW window under X, else EGL surfaceless)\n"
    "  --frames N            stop after N frames (headless default 300; windowed: until closed)\n"
    "  --until WHAT          headless: stop at task-done | flexed | static-done | finished |\n"
    "                        stale (a segment of the hand is stale: a sensor went silent)\n"
    "  --out DIR             where screenshots and CSVs go (default demo_out; created)\n"
    "  --shot-every K        headless: a screenshot every K frames as well (default 0: last only)\n"
    "  --size WxH            frame size (default 1280x720)\n"
    "  --hand left|right     the hand shown and used by the task (default right)\n";
const char* kUsageTail =
    "  --view split|off|paper|improved   the three filters side by side (default), or one\n"
    "                        large pane (keys 1 2 3, V toggles; on = improved, off = off)\n"
    "  --no-panels --no-hand --no-ghost --no-grid   hide parts of the frame (tests; no panels:\n"
    "                        no pane labels either)\n"
    "  --camera YAW,PITCH,DIST,TX,TY,TZ   a fixed orbit camera (degrees, metres); without it\n"
    "                        the camera frames the hand and follows it\n"
    "  --no-follow           frame the hand once, then keep the camera still\n"
    "  --masks               headless: demo_mask_<MODE>_hand.png / _truth.png silhouettes\n"
    "  --layout-out FILE     write the layout JSON to FILE (and the frame to FILE.png) every 0.3 "
    "s\n"
    "  --cube-task           start the cube task at once   --subject ID   --trials N (default 3)\n"
    "  --static-test         start the static test at once --static-minutes M (default 5)\n"
    "  --static-speed K      simulated static test: K times real time (default 30)\n";

/// What --mode accepts: the user's explicit choice of a mode, by name.
const struct {
  const char* name;
  sh_filter_mode mode;
} kModes[] = {{"improved", SH_FILTER_MODE_IMPROVED}, {"paper", SH_FILTER_MODE_PAPER}};

/// The usage text, naming the library's default mode as it is.
void print_usage(FILE* f) {
  const char* name = ex::mode_name(library_default_mode());
  for (const auto& m : kModes) {
    if (m.mode == library_default_mode()) name = m.name;
  }
  std::fputs(kUsageHead, f);
  std::fprintf(f,
               "  --mode improved|paper the tracker's own mode (events, cube task; default: the "
               "library's,\n                        %s)\n",
               name);
  std::fputs(kUsageTail, f);
}

bool parse_number(const char* s, double* out) {
  char* end = nullptr;
  double v = std::strtod(s, &end);
  if (end == s || *end != '\0' || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

}  // namespace

/// The library's own default correction mode (sh_tracker_desc_init), used unless --mode says.
sh_filter_mode library_default_mode() {
  sh_tracker_desc desc;
  sh_tracker_desc_init(&desc);
  return desc.filter_mode;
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
          o->until != "finished" && o->until != "stale") {
        std::fprintf(stderr,
                     "steadyhand_demo: --until takes task-done, flexed, static-done, finished or "
                     "stale\n");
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
      // "on": the tracker's own mode's pane (the name before three panes)
      if (o->view != "split" && o->view != "on" && o->view != "off" && o->view != "paper" &&
          o->view != "improved") {
        return std::fprintf(stderr, "steadyhand_demo: --view split|on|off|paper|improved\n"), 2;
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
      o->camera_given = true;
    } else if (a == "--no-follow") {
      o->follow = false;
    } else if (a == "--masks") {
      o->masks = true;
    } else if (a == "--layout-out") {
      if (!value(&v)) return 2;
      o->layout_out = v;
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

}  // namespace demo
