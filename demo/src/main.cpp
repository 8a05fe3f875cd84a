// steadyhand demo: one tracker, the hand as the three correction modes (OFF, PAPER, IMPROVED)
// see it from the same samples, side by side, with the ground truth on the simulator, live
// plots, the sources (serial ports, NatNet, recordings) and the paper's experiments. Links only
// the public C API (libsteadyhand) and the experiments library. Options:
// `steadyhand_demo --help`; what it shows, camera, layout JSON: demo/README.md.
#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <string>

#include "context.hpp"
#include "demo_app.hpp"
#include "gl.hpp"
#include "options.hpp"
#include "steadyhand_experiments/static_test.hpp"
#include "tracking.hpp"

int main(int argc, char** argv) {
  demo::Options opt;
  int rc = demo::parse(argc, argv, &opt);
  if (rc >= 0) return rc;
  if (::mkdir(opt.out.c_str(), 0777) != 0 && errno != EEXIST) {
    std::fprintf(stderr, "steadyhand_demo: cannot create '%s'\n", opt.out.c_str());
    return 1;
  }
  bool reproducible = true;
  for (const auto& u : opt.uris)
    reproducible = reproducible && steadyhand::experiments::uri_is_reproducible(u);
  std::string err;
  demo::Tracking tracking;
  demo::Context ctx;
  if (!tracking.open(opt.uris, opt.mode, opt.hand, &err) ||
      !ctx.create(opt.headless, opt.width, opt.height, &err)) {
    std::fprintf(stderr, "steadyhand_demo: %s\n", err.c_str());
    return 1;
  }
  std::printf("# steadyhand demo %s on %s: %s\n", sh_get_version_string(), ctx.backend_name(),
              reinterpret_cast<const char*>(glGetString(GL_RENDERER)));
  demo::DemoApp app(opt, ctx, tracking, reproducible);
  if (!app.init(&err)) {
    std::fprintf(stderr, "steadyhand_demo: %s\n", err.c_str());
    return 1;
  }
  int exit_code = app.run();
  app.print_summary();
  return exit_code;
}
