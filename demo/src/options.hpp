// The demo's command line: its options, their defaults and the usage text.
#pragma once

#include <string>
#include <vector>

#include "math3d.hpp"
#include "steadyhand/steadyhand.h"

namespace demo {

/// The library's own default correction mode (sh_tracker_desc_init), used unless --mode says.
sh_filter_mode library_default_mode();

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
  std::string view = "split";                    // split | off | paper | improved
  bool panels = true, draw_hand = true, ghost = true, grid = true;
  OrbitCamera camera;
  bool camera_given = false;  // --camera: fixed, no framing
  bool follow = true;         // without --camera: the camera follows the hand (--no-follow)
  bool masks = false;         // headless: silhouette PNGs beside demo.png
  std::string layout_out;     // the layout JSON (and FILE.png) every ~0.3 s (windowed tests)
  bool cube_task = false, static_test = false;
  std::string subject = "sim01";
  int trials = 3;
  double static_minutes = 5.0, static_speed = 30.0;
};

/// Parses the command line into `o`: -1 to go on, else the exit code (0 after --help, 2 with a
/// message on stderr for a bad option).
int parse(int argc, char** argv, Options* o);

}  // namespace demo
