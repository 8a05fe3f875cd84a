// `steadyhand serve vmc|osc URI... --to HOST:PORT`: live hands from any sources (replay:
// included) streamed to another program over the VMC protocol or our plain OSC address space
// (docs/vmc.md), through the library's pose output (sh_tracker_add_output).
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "cli_args.hpp"
#include "commands.hpp"

namespace steadyhand::cli {

namespace {
const char* kUsage =
    "usage: steadyhand serve vmc|osc [options] URI... --to HOST:PORT\n"
    "  Opens the sources and streams both hands to HOST:PORT over UDP:\n"
    "    vmc  the VMC protocol (VSeeFace, Warudo, EVMC4U, VMC receivers): the 16 humanoid\n"
    "         bones of each hand, the wrists as trackers, /VMC/Ext/OK and /VMC/Ext/T\n"
    "         (a VMC Marionette listens on port 39539)\n"
    "    osc  steadyhand's own OSC address space: PREFIX/left|right/SEGMENT, every segment\n"
    "  --to HOST:PORT    where to send (required)\n"
    "  --rate HZ         ticks a second, 1-1000 (default 60)\n"
    "  --hands H         both (default) | left | right\n"
    "  --duration S      stop after S seconds (default: until Ctrl-C or all sources finish)\n"
    "  --convention C    osc only: yup (default) | unity | enu\n"
    "  --prefix /P       osc only: the address prefix (default /steadyhand)\n"
    "  --no-trackers     vmc only: leave out the wrists' /VMC/Ext/Tra/Pos\n"
    "  --mode M          improved (the library default) | paper | off\n"
    "  Prints the output's counters once a second.\n";

void print_status(sh_tracker* t, sh_output_id id, double elapsed) {
  sh_output_status s;
  s.struct_size = sizeof s;
  if (SH_FAILED(sh_tracker_get_output_status(t, id, &s))) return;
  std::printf(
      "%.1f s: %llu ticks, %llu datagrams, %llu messages, %llu bytes, %llu send errors, "
      "%llu missed ticks%s%s\n",
      elapsed, static_cast<unsigned long long>(s.ticks),
      static_cast<unsigned long long>(s.datagrams), static_cast<unsigned long long>(s.messages),
      static_cast<unsigned long long>(s.bytes), static_cast<unsigned long long>(s.send_errors),
      static_cast<unsigned long long>(s.missed_ticks), s.last_error[0] ? ", last: " : "",
      s.last_error);
  std::fflush(stdout);
}
}  // namespace

int cmd_serve(int argc, char** argv) {
  Args a =
      parse_args(argc, argv, {"to", "rate", "hands", "duration", "convention", "prefix", "mode"},
                 {"no-trackers", "help"});
  if (a.has("help")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  const std::string protocol = a.positional.empty() ? "" : a.positional[0];
  if (!a.ok || (protocol != "vmc" && protocol != "osc") || a.positional.size() < 2 ||
      !a.has("to")) {
    if (!a.ok) std::fprintf(stderr, "%s\n", a.error.c_str());
    std::fputs(kUsage, stderr);
    return 2;
  }
  const double duration = a.get_double("duration", 0);
  std::string out_uri = protocol + "://" + a.get("to", "");
  std::vector<std::string> query;
  if (a.has("rate")) query.push_back("rate_hz=" + a.get("rate", ""));
  if (a.has("hands")) query.push_back("hands=" + a.get("hands", ""));
  if (protocol == "vmc" && a.has("no-trackers")) query.push_back("trackers=0");
  if (protocol == "osc" && a.has("prefix")) query.push_back("prefix=" + a.get("prefix", ""));
  if (protocol == "vmc" && (a.has("prefix") || a.has("convention"))) {
    std::fprintf(stderr,
                 "steadyhand: --prefix and --convention are for osc (VMC is Unity's frame)\n");
    return 2;
  }
  if (protocol == "osc" && a.has("no-trackers")) {
    std::fprintf(stderr, "steadyhand: --no-trackers is for vmc\n");
    return 2;
  }
  for (size_t i = 0; i < query.size(); ++i) out_uri += (i == 0 ? "?" : "&") + query[i];

  sh_tracker_desc desc;
  sh_tracker_desc_init(&desc);
  const std::string conv = a.get("convention", "yup");
  if (conv == "unity") {
    desc.convention = SH_CONVENTION_UNITY;
  } else if (conv == "enu") {
    desc.convention = SH_CONVENTION_ENU;
  } else if (conv != "yup") {
    std::fprintf(stderr, "steadyhand: unknown convention '%s'\n", conv.c_str());
    return 2;
  }
  if (!parse_filter_mode(a.get("mode", ""), desc.filter_mode)) return 2;
  sh_tracker* t = nullptr;
  sh_result r = sh_tracker_create(&desc, &t);
  if (SH_FAILED(r)) return report(r, "sh_tracker_create");
  std::vector<std::string> uris(a.positional.begin() + 1, a.positional.end());
  std::vector<sh_source_id> sources;
  if (!add_sources(t, uris, sources)) {
    sh_tracker_destroy(t);
    return 1;
  }
  sh_output_id output = SH_INVALID_ID;
  r = sh_tracker_add_output(t, out_uri.c_str(), &output);
  if (SH_FAILED(r)) {
    report(r, "sh_tracker_add_output");
    sh_tracker_destroy(t);
    return r == SH_ERROR_URI || r == SH_ERROR_UNKNOWN_SCHEME ? 2 : 1;
  }
  r = sh_tracker_start(t);
  if (SH_FAILED(r)) {
    sh_tracker_destroy(t);
    return report(r, "sh_tracker_start");
  }
  volatile int* stop = install_interrupt_flag();
  std::printf("# steadyhand %s: serving %zu source(s) to %s\n", sh_get_version_string(),
              sources.size(), out_uri.c_str());
  std::fflush(stdout);
  const auto start = std::chrono::steady_clock::now();
  double next_print = 1.0;
  int ended_polls = 0;
  while (!*stop) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (duration > 0 && elapsed >= duration) break;
    if (elapsed >= next_print) {
      print_status(t, output, elapsed);
      next_print += 1.0;
    }
    // Every source finished: the last poses go out a few more ticks, then stop.
    if (all_sources_ended(t, sources) && ++ended_polls >= 4) break;
  }
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  print_status(t, output, elapsed);
  sh_tracker_remove_output(t, output);
  sh_tracker_destroy(t);
  return 0;
}

}  // namespace steadyhand::cli
