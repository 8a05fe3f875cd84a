// Accuracy of steadyhand's filter modes on the BROAD trials and on the simulator, through the
// public standalone filter. Prints a line per trial and mode, and writes, for tools/bench.sh,
// a JSON summary and each run's estimated quaternions (raw little-endian float64, N x 4,
// [w x y z]) so the anchors are scored by one and the same metric code.
//
//   steadyhand_bench_accuracy [--data DIR] [--out DIR] [--set name=value]... [--no-sim]
//
// --set changes a parameter of the IMPROVED run (for exploring; published runs use none).
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "accuracy_eval.hpp"
#include "broad_trial.hpp"
#include "common/sim_harness.hpp"

using namespace steadyhand;
using namespace steadyhand::bench;

#ifndef STEADYHAND_BROAD_DIR_DEFAULT
#  define STEADYHAND_BROAD_DIR_DEFAULT ""
#endif

namespace {

int usage() {
  std::fprintf(stderr,
               "usage: steadyhand_bench_accuracy [--data DIR] [--out DIR] [--set name=value]... "
               "[--no-sim] [--trial NAME]\n");
  return 2;
}

struct SimCase {
  const char* name;
  sim::Motion motion;
  bool disturbance;
  double duration_s;
};

const SimCase kSimCases[] = {
    {"static_5min_bias", sim::Motion::Static, false, 300.0},
    {"slow_rotation", sim::Motion::SlowRotation, false, 60.0},
    {"fast_rotation", sim::Motion::FastRotation, false, 60.0},
    {"fast_motion_linear_acc", sim::Motion::FastMotion, false, 60.0},
    {"mag_disturbance", sim::Motion::SlowRotation, true, 60.0},
};

const char* mode_name(sh_filter_mode m) {
  return m == SH_FILTER_MODE_PAPER ? "paper" : m == SH_FILTER_MODE_IMPROVED ? "improved" : "off";
}

}  // namespace

int main(int argc, char** argv) {
  std::string data = STEADYHAND_BROAD_DIR_DEFAULT;
  std::string out_dir;
  std::string only_trial;
  bool with_sim = true;
  std::vector<std::string> sets;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--data" && i + 1 < argc) {
      data = argv[++i];
    } else if (a == "--out" && i + 1 < argc) {
      out_dir = argv[++i];
    } else if (a == "--set" && i + 1 < argc) {
      sets.push_back(argv[++i]);
    } else if (a == "--trial" && i + 1 < argc) {
      only_trial = argv[++i];
    } else if (a == "--no-sim") {
      with_sim = false;
    } else {
      return usage();
    }
  }
  const sh_filter_mode modes[] = {SH_FILTER_MODE_PAPER, SH_FILTER_MODE_IMPROVED};
  std::vector<sh_filter_params> params;
  for (sh_filter_mode m : modes) params.push_back(bench_params(m));
  for (const auto& s : sets) {
    if (!set_param(params[1], s)) {
      std::fprintf(stderr, "unknown parameter or bad value in --set %s\n", s.c_str());
      return 2;
    }
  }
  for (const auto& p : params) {
    sh_filter* f = nullptr;
    if (sh_filter_create(&p, &f) != SH_OK) {
      std::fprintf(stderr, "bad parameters: %s\n", sh_get_last_error_message());
      return 2;
    }
    sh_filter_destroy(f);
  }
  nlohmann::json j;
  j["broad_dir_present"] = false;
  try {
    if (!out_dir.empty()) std::filesystem::create_directories(out_dir);
    if (data.empty() || !broad_dir_present(data)) {
      std::printf("BROAD data not found at '%s': skipping the BROAD trials (pass --data DIR)\n",
                  data.c_str());
    } else {
      j["broad_dir_present"] = true;
      BroadIndex idx = index_broad_dir(data);
      double sums[2][2] = {{0, 0}, {0, 0}};
      int counts[2] = {0, 0};
      for (const auto& name : idx.trials) {
        if (!only_trial.empty() && name != only_trial) continue;
        BroadTrial t = load_broad_trial(data, name);
        nlohmann::json jt;
        jt["group"] = idx.group[name];
        jt["samples"] = t.size();
        jt["rate_hz"] = t.rate_hz;
        int gi = idx.group[name] == "undisturbed" ? 0 : 1;
        ++counts[gi];
        for (size_t mi = 0; mi < 2; ++mi) {
          TrialRun r = run_trial(t, params[mi]);
          sums[gi][mi] += r.rmse.total_deg;
          std::printf("%-40s %-9s total %6.2f  heading %6.2f  inclination %5.2f  (%zu samples)\n",
                      name.c_str(), mode_name(modes[mi]), r.rmse.total_deg, r.rmse.heading_deg,
                      r.rmse.inclination_deg, r.rmse.samples);
          jt[mode_name(modes[mi])] = {{"total_deg", r.rmse.total_deg},
                                      {"heading_deg", r.rmse.heading_deg},
                                      {"inclination_deg", r.rmse.inclination_deg},
                                      {"samples", r.rmse.samples},
                                      {"rejected_samples", r.rejected_samples}};
          if (!out_dir.empty()) {
            auto path =
                std::filesystem::path(out_dir) / (name + "." + mode_name(modes[mi]) + ".f64");
            std::ofstream o(path, std::ios::binary);
            o.write(reinterpret_cast<const char*>(r.quat_wxyz.data()),
                    static_cast<std::streamsize>(r.quat_wxyz.size() * sizeof(r.quat_wxyz[0])));
            if (!o) throw std::runtime_error("cannot write " + path.string());
          }
        }
        j["trials"][name] = jt;
      }
      for (int gi = 0; gi < 2; ++gi) {
        if (!counts[gi]) continue;
        std::printf("mean %-11s paper %6.2f  improved %6.2f\n", gi ? "disturbed" : "undisturbed",
                    sums[gi][0] / counts[gi], sums[gi][1] / counts[gi]);
      }
      if (counts[0] + counts[1]) {
        std::printf("mean %-11s paper %6.2f  improved %6.2f\n", "all",
                    (sums[0][0] + sums[1][0]) / (counts[0] + counts[1]),
                    (sums[0][1] + sums[1][1]) / (counts[0] + counts[1]));
      }
    }
    if (with_sim) {
      for (const SimCase& c : kSimCases) {
        sim::GloveConfig g;
        g.motion = c.motion;
        g.seed = 11;
        g.mag_disturbance = c.disturbance;
        for (size_t mi = 0; mi < 2; ++mi) {
          testing::ScenarioResult r =
              testing::run_scenario(g, params[mi], c.duration_s, 100.0, 3.0);
          for (int i = 0; i < sim::kImuCount; ++i) {
            const char* seg = i == 0 ? "palm" : i == 1 ? "index_proximal" : "index_intermediate";
            std::printf("sim %-24s %-19s %-9s total %6.2f  heading %6.2f  inclination %5.2f\n",
                        c.name, seg, mode_name(modes[mi]), r.error[i].rms_total(),
                        r.error[i].rms_heading(), r.error[i].rms_incl());
            j["sim"][c.name][seg][mode_name(modes[mi])] = {
                {"total_deg", r.error[i].rms_total()},
                {"heading_deg", r.error[i].rms_heading()},
                {"inclination_deg", r.error[i].rms_incl()}};
          }
        }
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  if (!out_dir.empty()) {
    std::ofstream o(std::filesystem::path(out_dir) / "steadyhand.json");
    o << j.dump(2) << "\n";
  }
  return 0;
}
