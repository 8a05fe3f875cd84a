// `steadyhand cube-stats RESULTS.csv... [-o TABLE.csv]`: the paper's Table 1 (mean, SD, min,
// max per red cube and for the total) from cube-task results files (docs/cube-task.md).
#include <cstdio>
#include <string>
#include <vector>

#include "cli_args.hpp"
#include "commands.hpp"
#include "steadyhand_experiments/cube_task.hpp"

namespace steadyhand::cli {

namespace {
const char* kCubeUsage =
    "usage: steadyhand cube-stats [-o TABLE.csv] RESULTS.csv...\n"
    "  Reads cube-task results (docs/cube-task.md: subject_id,trial,front_s,left_s,right_s,\n"
    "  up_s,down_s,total_s) and prints the paper's Table 1 over all their trials.\n"
    "  -o FILE, --out FILE   also write the table as CSV (statistic,front_s,...,total_s)\n";
}  // namespace

int cmd_cube_stats(int argc, char** argv) {
  std::vector<std::string> storage;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i)
    storage.emplace_back(std::string(argv[i]) == "-o" ? "--out" : argv[i]);
  for (auto& s : storage) args.push_back(s.data());
  Args a = parse_args(static_cast<int>(args.size()), args.data(), {"out"}, {"help"});
  if (a.has("help")) {
    std::fputs(kCubeUsage, stdout);
    return 0;
  }
  if (!a.ok || a.positional.empty()) {
    std::fprintf(stderr, "%s%s%s", a.ok ? "" : a.error.c_str(), a.ok ? "" : "\n", kCubeUsage);
    return 2;
  }
  std::vector<experiments::TrialResult> results;
  std::string err;
  for (const auto& path : a.positional) {
    if (!experiments::read_results_csv(path, &results, &err)) {
      std::fprintf(stderr, "steadyhand cube-stats: %s\n", err.c_str());
      return 1;
    }
  }
  if (results.empty()) {
    std::fprintf(stderr, "steadyhand cube-stats: no trials in the given file(s)\n");
    return 1;
  }
  experiments::Table1 t = experiments::table1(results);
  std::printf("Table 1: time to acquire the red cubes (%zu file(s))\n", a.positional.size());
  std::fputs(experiments::format_table1(t).c_str(), stdout);
  if (a.has("out")) {
    std::string out = a.get("out", "");
    if (!experiments::write_table1_csv(out, t, &err)) {
      std::fprintf(stderr, "steadyhand cube-stats: %s\n", err.c_str());
      return 1;
    }
    std::printf("# wrote %s\n", out.c_str());
  }
  return 0;
}

}  // namespace steadyhand::cli
