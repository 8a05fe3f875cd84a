// `steadyhand record URI... -o FILE`: records every raw sample of the sources, with a live
// progress line, until Ctrl-C, --duration or the end of every source.
#include <chrono>
#include <csignal>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_args.hpp"
#include "commands.hpp"

namespace steadyhand::cli {
namespace {
const char* kUsage =
    "usage: steadyhand record [options] URI... -o FILE\n"
    "  Records every raw sample of the sources (format: docs/recording.md). Replay the file\n"
    "  with the source 'replay:FILE'.\n"
    "  -o, --output FILE  the recording (created or replaced)\n"
    "  --duration S       stop after S seconds (default: Ctrl-C, or when every source ends)\n"
    "  --subject ID       subject id stored in the header\n"
    "  --notes TEXT       free-form notes stored in the header\n"
    "  --mode M           filter mode recorded with the session: improved (the library\n"
    "                     default) | paper | off\n"
    "  --quiet            no progress line\n";

std::string human_bytes(uint64_t b) {
  char buf[32];
  if (b < 10 * 1024)
    std::snprintf(buf, sizeof(buf), "%llu B", static_cast<unsigned long long>(b));
  else if (b < 10ull * 1024 * 1024)
    std::snprintf(buf, sizeof(buf), "%.1f kB", static_cast<double>(b) / 1024.0);
  else
    std::snprintf(buf, sizeof(buf), "%.1f MB", static_cast<double>(b) / (1024.0 * 1024.0));
  return buf;
}
}  // namespace

int cmd_record(int argc, char** argv) {
  // "-o" is accepted as a synonym of --output.
  std::vector<char*> args;
  std::string output_flag = "--output";
  for (int i = 0; i < argc; ++i)
    args.push_back(std::string(argv[i]) == "-o" ? &output_flag[0] : argv[i]);
  Args a = parse_args(static_cast<int>(args.size()), args.data(),
                      {"output", "duration", "subject", "notes", "mode"}, {"quiet", "help"});
  if (a.has("help")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  double duration = a.get_double("duration", 0);
  std::string path = a.get("output", "");
  if (!a.ok || a.positional.empty() || path.empty() || duration < 0) {
    std::fprintf(stderr, "%s%s%s", a.ok ? "" : a.error.c_str(), a.ok ? "" : "\n",
                 path.empty() && a.ok ? "steadyhand record: -o FILE is required\n" : "");
    std::fputs(kUsage, stderr);
    return 2;
  }
  sh_tracker_desc desc;
  sh_tracker_desc_init(&desc);
  if (!parse_filter_mode(a.get("mode", ""), desc.filter_mode)) return 2;
  nlohmann::json meta = nlohmann::json::object();
  if (a.has("subject")) meta["subject"] = a.get("subject", "");
  if (a.has("notes")) meta["notes"] = a.get("notes", "");
  meta["command"] = "steadyhand record";
  std::string meta_text = meta.dump();

  // A file-size limit must end the recording with an error, not kill the process.
#ifdef SIGXFSZ  // POSIX; Windows has no file-size signal
  std::signal(SIGXFSZ, SIG_IGN);
#endif
  sh_tracker* t = nullptr;
  sh_result r = sh_tracker_create(&desc, &t);
  if (SH_FAILED(r)) return report(r, "sh_tracker_create");
  std::vector<sh_source_id> sources;
  if (!add_sources(t, a.positional, sources)) {
    sh_tracker_destroy(t);
    return 1;
  }
  // Recording starts before the sources do, so that the first sample is in the file.
  r = sh_tracker_start_recording(t, path.c_str(), meta_text.c_str());
  if (SH_FAILED(r)) {
    int rc = report(r, "sh_tracker_start_recording");
    sh_tracker_destroy(t);
    return rc;
  }
  r = sh_tracker_start(t);
  if (SH_FAILED(r)) {
    sh_tracker_destroy(t);
    return report(r, "sh_tracker_start");
  }
  volatile int* stop = install_interrupt_flag();
  const bool quiet = a.has("quiet");
  std::fprintf(stderr, "recording %zu source(s) to %s (Ctrl-C stops)\n", sources.size(),
               path.c_str());
  auto start = std::chrono::steady_clock::now();
  int rc = 0;
  sh_recording_status rs{};
  auto print_progress = [&](double elapsed, bool final_line) {
    std::string line;
    char buf[96];
    std::snprintf(buf, sizeof(buf), "%7.1f s", elapsed);
    line += buf;
    for (sh_source_id id : sources) {
      uint64_t n = 0;
      sh_tracker_get_recorded_samples(t, id, &n);
      std::snprintf(buf, sizeof(buf), "  src%u %llu", id, static_cast<unsigned long long>(n));
      line += buf;
    }
    line += "  samples, " + human_bytes(rs.bytes_written);
    if (rs.dropped_samples) line += ", " + std::to_string(rs.dropped_samples) + " dropped";
    std::fprintf(stderr, "\r%s   %s", line.c_str(), final_line ? "\n" : "");
    std::fflush(stderr);
  };
  double elapsed = 0;
  while (!*stop) {
    elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    rs.struct_size = sizeof(rs);
    sh_tracker_get_recording_status(t, &rs);
    if (rs.state == SH_RECORDING_FAILED) {
      if (!quiet) print_progress(elapsed, true);
      std::fprintf(stderr, "steadyhand: recording failed: %s\n", rs.last_error);
      rc = 1;
      break;
    }
    if (duration > 0 && elapsed >= duration) break;
    if (all_sources_ended(t, sources)) break;
    if (!quiet) print_progress(elapsed, false);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  sh_tracker_stop(t);  // every sample pushed is queued before the recording stops
  sh_tracker_stop_recording(t);
  rs.struct_size = sizeof(rs);
  sh_tracker_get_recording_status(t, &rs);
  if (!quiet && rc == 0) print_progress(elapsed, true);
  for (sh_source_id id : sources) {
    sh_source_status st;
    st.struct_size = sizeof(st);
    if (SH_SUCCEEDED(sh_tracker_get_source_status(t, id, &st)) && st.state == SH_SOURCE_FAILED) {
      std::fprintf(stderr, "steadyhand: source %u (%s) failed: %s\n", id, st.uri, st.last_error);
    }
  }
  std::fprintf(
      stderr, "%s: %llu records, %llu samples, %llu dropped, %s\n", path.c_str(),
      static_cast<unsigned long long>(rs.records), static_cast<unsigned long long>(rs.samples),
      static_cast<unsigned long long>(rs.dropped_samples), human_bytes(rs.bytes_written).c_str());
  if (rs.dropped_samples) rc = 1;
  sh_tracker_destroy(t);
  return rc;
}

}  // namespace steadyhand::cli
