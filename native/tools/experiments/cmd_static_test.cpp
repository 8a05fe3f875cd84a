// `steadyhand static-test [URI...|--replay FILE] --minutes M [-o DIR]`: the paper's static
// test (§4.1, Figs. 11/12) with correction off and on, side by side.
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "base/os_file.hpp"
#include "cli_args.hpp"
#include "commands.hpp"
#include "steadyhand_experiments/static_test.hpp"

namespace steadyhand::cli {

namespace {
const char* kStaticUsage =
    "usage: steadyhand static-test [options] [URI...]\n"
    "  The paper's static test: keep the sensors still; every IMU's orientation is recorded\n"
    "  with correction OFF and PAPER (and IMPROVED on simulated or recorded data) side by side.\n"
    "  Writes DIR/static_test.csv (t_s,segment,mode,qx,qy,qz,qw,drift_deg,error_deg) and\n"
    "  DIR/static_test.png (quaternion components, as the paper's Figs. 11 and 12).\n"
    "  URI...            sources (default: the simulated glove lying still, in simulated time:\n"
    "                    sim:?motion=static&realtime=0&duration_s=<minutes*60>)\n"
    "  --replay FILE     a recording instead: replay:FILE?speed=step&filter=tracker (stepped\n"
    "                    sample by sample as fast as possible, re-filtered in each mode; give\n"
    "                    replay: URIs filter=tracker too; their speed=max is stepped as well)\n"
    "  --minutes M       length of the test (default 5)\n"
    "  --period S        one row per segment and mode every S seconds (default 1)\n"
    "  -o DIR, --out DIR output directory (default .; created if missing)\n"
    "  --no-improved     only OFF and PAPER\n"
    "  --width W, --height H   PNG size (default 1500 x 900)\n";

bool make_dir(const std::string& d) {
  if (d.empty() || d == ".") return true;
  return os::make_directory(d);
}
}  // namespace

int cmd_static_test(int argc, char** argv) {
  // Accept -o as --out.
  std::vector<std::string> storage;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    storage.emplace_back(std::string(argv[i]) == "-o" ? "--out" : argv[i]);
  }
  for (auto& s : storage) args.push_back(s.data());
  Args a = parse_args(static_cast<int>(args.size()), args.data(),
                      {"replay", "minutes", "period", "out", "width", "height"},
                      {"no-improved", "help"});
  if (a.has("help")) {
    std::fputs(kStaticUsage, stdout);
    return 0;
  }
  double minutes = a.get_double("minutes", 5.0);
  double period = a.get_double("period", 1.0);
  double width = a.get_double("width", 1500), height = a.get_double("height", 900);
  if (!a.ok || !(minutes > 0) || minutes > 24 * 60 || !(period > 0) || width < 200 ||
      height < 150 || width > 8000 || height > 8000) {
    std::fprintf(stderr, "%s%s%s", a.ok ? "steadyhand static-test: bad value\n" : a.error.c_str(),
                 a.ok ? "" : "\n", kStaticUsage);
    return 2;
  }
  std::vector<std::string> uris = a.positional;
  for (auto& u : uris) replay_max_to_step(u);  // stepped: no sample is missed
  if (a.has("replay")) {
    // As fast as possible, filtered in each tracker's own mode (not the recorded one), so
    // that OFF, PAPER and IMPROVED are compared on the same samples.
    std::string path = a.get("replay", ""), enc;
    for (char ch : path) {
      if (ch == '%' || ch == '?' || ch == '#' || ch == '&') {
        char hex[4];
        std::snprintf(hex, sizeof hex, "%%%02X", static_cast<unsigned char>(ch));
        enc += hex;
      } else {
        enc += ch;
      }
    }
    uris.push_back("replay:" + enc + "?speed=step&filter=tracker");
  }
  char buf[128];
  if (uris.empty()) {
    std::snprintf(buf, sizeof buf, "sim:?motion=static&realtime=0&duration_s=%.3f", minutes * 60.0);
    uris.emplace_back(buf);
  }
  std::string dir = a.get("out", ".");
  if (!make_dir(dir)) {
    std::fprintf(stderr, "steadyhand static-test: cannot create directory '%s'\n", dir.c_str());
    return 1;
  }
  experiments::StaticTestOptions opt;
  opt.duration_s = minutes * 60.0;
  opt.record_period_s = period;
  experiments::StaticTestSession session;
  std::string err;
  if (!session.open(uris, !a.has("no-improved"), opt, &err)) {
    std::fprintf(stderr, "steadyhand static-test: %s\n", err.c_str());
    return 1;
  }
  std::printf("# static test: %.1f min on %zu source(s), modes OFF, PAPER%s\n", minutes,
              uris.size(), session.has_improved() ? ", IMPROVED" : "");
  volatile int* stop = install_interrupt_flag();
  experiments::StaticTest& test = *session.test();
  auto last_print = std::chrono::steady_clock::now();
  while (!*stop && test.poll()) {
    auto now = std::chrono::steady_clock::now();
    if (now - last_print > std::chrono::seconds(2)) {
      last_print = now;
      std::printf("# %.0f / %.0f s\n", test.elapsed_s(), opt.duration_s);
      std::fflush(stdout);
    }
    // A stepped replay moves one sample per poll (none is missed); simulated data arrive
    // faster than real time: poll often.
    if (!session.step()) std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  if (*stop)
    std::printf("# interrupted after %.1f s; writing what was recorded\n", test.elapsed_s());
  std::string csv = dir + "/static_test.csv", png = dir + "/static_test.png";
  if (!test.write_csv(csv, &err) ||
      !test.write_png(png, static_cast<int>(width), static_cast<int>(height), &err)) {
    std::fprintf(stderr, "steadyhand static-test: %s\n", err.c_str());
    return 1;
  }
  std::fputs(test.summary().c_str(), stdout);
  std::printf("# wrote %s and %s\n", csv.c_str(), png.c_str());
  bool any = false;
  for (const auto& s : test.series()) any = any || !s.t_s.empty();
  if (!any) {
    std::fprintf(
        stderr,
        "steadyhand static-test: no IMU sample was recorded (are the sources connected?)\n");
    return 1;
  }
  return 0;
}

}  // namespace steadyhand::cli
