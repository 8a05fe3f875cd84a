// `steadyhand stream URI...`: live poses of every segment, printed as they update.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "cli_args.hpp"
#include "commands.hpp"

namespace steadyhand::cli {

namespace {
const char* kUsage =
    "usage: steadyhand stream [options] URI...\n"
    "  Opens the sources and prints each segment's pose when it changes.\n"
    "  --duration S      stop after S seconds (default: until Ctrl-C or all sources finish)\n"
    "  --rate HZ         print at most HZ times a second (default 10)\n"
    "  --convention C    yup (default) | unity | enu\n"
    "  --mode M          improved (the library default) | paper | off\n"
    "  --measured        print only the measured segments, the wrist and the index distal\n"
    "  A replay: URI at speed=max is stepped sample by sample (speed=step): every recorded pose\n"
    "  is seen, printed at most --rate times per second of recorded time, with that time.\n"
    "                    (default: all 26 segments of each active hand)\n"
    "  Flags column: O orientation valid, P position valid, T orientation tracked,\n"
    "  t position tracked, I inferred, S stale.\n";

const char* kEventNames[] = {"none",
                             "flex begin",
                             "flex end",
                             "source connected",
                             "source disconnected",
                             "source finished",
                             "source error",
                             "calibration done",
                             "channel added"};
}  // namespace

int cmd_stream(int argc, char** argv) {
  Args a = parse_args(argc, argv, {"duration", "rate", "convention", "mode"}, {"measured", "help"});
  double duration = a.get_double("duration", 0);
  double rate = a.get_double("rate", 10);
  if (a.has("help")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (!a.ok || a.positional.empty() || rate <= 0) {
    std::fprintf(stderr, "%s%s%s", a.ok ? "" : a.error.c_str(), a.ok ? "" : "\n", kUsage);
    return 2;
  }
  sh_tracker_desc desc;
  sh_tracker_desc_init(&desc);
  std::string conv = a.get("convention", "yup");
  if (conv == "unity")
    desc.convention = SH_CONVENTION_UNITY;
  else if (conv == "enu")
    desc.convention = SH_CONVENTION_ENU;
  else if (conv != "yup") {
    std::fprintf(stderr, "steadyhand: unknown convention '%s'\n", conv.c_str());
    return 2;
  }
  std::string mode = a.get("mode", "");
  if (!parse_filter_mode(mode, desc.filter_mode)) return 2;
  if (mode.empty()) mode = "default";
  sh_tracker* t = nullptr;
  sh_result r = sh_tracker_create(&desc, &t);
  if (SH_FAILED(r)) return report(r, "sh_tracker_create");
  // Replays at speed=max are stepped here, sample by sample: every recorded pose is printed
  // (at most --rate per second of recorded time), none lost to the polling.
  std::vector<std::string> uris = a.positional;
  std::vector<bool> is_stepped;
  for (auto& u : uris) is_stepped.push_back(replay_max_to_step(u));
  std::vector<sh_source_id> sources;
  if (!add_sources(t, uris, sources)) {
    sh_tracker_destroy(t);
    return 1;
  }
  std::vector<sh_source_id> stepped;
  for (size_t i = 0; i < sources.size() && i < is_stepped.size(); ++i) {
    if (is_stepped[i]) stepped.push_back(sources[i]);
  }
  r = sh_tracker_start(t);
  if (SH_FAILED(r)) {
    sh_tracker_destroy(t);
    return report(r, "sh_tracker_start");
  }
  volatile int* stop = install_interrupt_flag();
  std::printf("# steadyhand %s: streaming %zu source(s), convention %s, mode %s\n",
              sh_get_version_string(), sources.size(), conv.c_str(), mode.c_str());
  std::printf("# time_s hand segment px py pz qx qy qz qw flags\n");
  const bool all = !a.has("measured");
  uint64_t last_seq[SH_HAND_COUNT][SH_SEGMENT_COUNT] = {};
  auto start = std::chrono::steady_clock::now();
  auto period = std::chrono::duration<double>(1.0 / rate);
  // Stepped replays: time is the recording's (from its first pose), printed every 1/rate s.
  int64_t first_ns = -1;
  double next_print_s = 0;
  bool stepping = !stepped.empty();
  while (!*stop) {
    double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (stepping) {
      uint32_t pushed = 0;
      for (sh_source_id id : stepped) {
        uint32_t n = 0;
        if (SH_SUCCEEDED(sh_tracker_step_source(t, id, 1, &n))) pushed += n;
      }
      if (pushed == 0) stepping = false;  // every stepped recording has finished
      sh_hand_pose hp;
      int64_t now_ns = -1;
      for (int h = 0; h < SH_HAND_COUNT && now_ns < 0; ++h) {
        if (SH_SUCCEEDED(sh_tracker_get_hand_pose(t, static_cast<sh_hand>(h), &hp)) &&
            (hp.flags & SH_HAND_ACTIVE)) {
          now_ns = hp.timestamp_ns;
        }
      }
      if (now_ns >= 0 && first_ns < 0) first_ns = now_ns;
      elapsed = now_ns >= 0 ? static_cast<double>(now_ns - first_ns) * 1e-9 : 0.0;
      if (stepping && elapsed + 1e-9 < next_print_s) continue;
      next_print_s = (std::floor(elapsed * rate + 1e-9) + 1.0) / rate;
    }
    if (duration > 0 && elapsed >= duration) break;
    sh_event e;
    while (sh_tracker_poll_event(t, &e) == SH_OK) {
      std::printf("# event %s (hand %d, source %u, value %.3f)\n",
                  e.type < 9 ? kEventNames[e.type] : "?", static_cast<int>(e.hand), e.source,
                  static_cast<double>(e.value));
    }
    for (int h = 0; h < SH_HAND_COUNT; ++h) {
      sh_hand_pose hp;
      if (SH_FAILED(sh_tracker_get_hand_pose(t, static_cast<sh_hand>(h), &hp))) continue;
      if (!(hp.flags & SH_HAND_ACTIVE)) continue;
      for (int s = 0; s < SH_SEGMENT_COUNT; ++s) {
        const sh_pose& p = hp.segments[s];
        bool show = all || s == SH_SEGMENT_WRIST || s == SH_SEGMENT_PALM ||
                    s == SH_SEGMENT_INDEX_PROXIMAL || s == SH_SEGMENT_INDEX_INTERMEDIATE ||
                    s == SH_SEGMENT_INDEX_DISTAL;
        if (!show || p.flags == 0 || p.sequence == last_seq[h][s]) continue;
        last_seq[h][s] = p.sequence;
        std::printf("%.3f %s %s %.4f %.4f %.4f %.4f %.4f %.4f %.4f %s\n", elapsed,
                    h == SH_HAND_LEFT ? "left" : "right",
                    sh_segment_name(static_cast<sh_segment>(s)),
                    static_cast<double>(p.position_m.x), static_cast<double>(p.position_m.y),
                    static_cast<double>(p.position_m.z), static_cast<double>(p.orientation.x),
                    static_cast<double>(p.orientation.y), static_cast<double>(p.orientation.z),
                    static_cast<double>(p.orientation.w), pose_flags_string(p.flags).c_str());
      }
    }
    std::fflush(stdout);
    if (all_sources_ended(t, sources)) break;
    if (!stepping) std::this_thread::sleep_for(period);
  }
  for (sh_source_id id : sources) {
    sh_source_status st;
    st.struct_size = sizeof(st);
    if (SH_SUCCEEDED(sh_tracker_get_source_status(t, id, &st))) {
      std::printf("# source %u %s: %.1f Hz, %llu packets, %llu errors%s%s\n", id, st.uri,
                  st.sample_rate_hz, static_cast<unsigned long long>(st.packets),
                  static_cast<unsigned long long>(st.errors),
                  st.last_error[0] ? ", last error: " : "", st.last_error);
    }
  }
  sh_tracker_destroy(t);
  return 0;
}

}  // namespace steadyhand::cli
