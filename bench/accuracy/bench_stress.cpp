// The filter stress suite as a benchmark (docs/filter.md "Stress suite"): every scenario of
// tests/common/stress_harness.hpp at 50, 100, 286 and 800 Hz and
// seeds 1-2, through sh_filter_* (IMPROVED, the defaults unless --set), each of the glove's
// three IMUs; prints the worst case per scenario against the bounds. --export DIR also
// writes each run's samples (palm IMU) so the Python half can run VQF on the same data:
// DIR/<scenario>_<rate>_<seed>.f64 = N x 18 float64: t, dt, gyr[3], acc[3], mag[3],
// truth quaternion [w x y z], the disturbance's end (s, as the scorer takes it), 2 zeros.
//   steadyhand_bench_stress [--set name=value]... [--export DIR] [--json FILE]
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "accuracy_eval.hpp"
#include "common/stress_harness.hpp"
#include "steadyhand/steadyhand.h"

using namespace steadyhand;
using namespace steadyhand::testing;

int main(int argc, char** argv) {
  sh_filter_params p = bench::bench_params(SH_FILTER_MODE_IMPROVED);
  std::string export_dir, json_path;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--set" && i + 1 < argc) {
      if (!bench::set_param(p, argv[++i])) {
        std::fprintf(stderr, "unknown parameter or bad value in --set %s\n", argv[i]);
        return 2;
      }
    } else if (a == "--export" && i + 1 < argc) {
      export_dir = argv[++i];
    } else if (a == "--json" && i + 1 < argc) {
      json_path = argv[++i];
    } else {
      std::fprintf(stderr,
                   "usage: steadyhand_bench_stress [--set name=value]... [--export DIR] "
                   "[--json FILE]\n");
      return 2;
    }
  }
  const double rates[] = {50.0, 100.0, 286.0, 800.0};
  const uint64_t seeds[] = {1, 2};
  StressBounds bounds;
  nlohmann::json j = nlohmann::json::object();
  int failed_scenarios = 0;
  for (const StressScenario& s : stress_scenarios()) {
    StressOutcome worst;
    worst.initialised = true;
    bool all_within = true;
    for (double rate : rates) {
      for (uint64_t seed : seeds) {
        sh_filter* f[sim::kImuCount] = {};
        for (auto& fi : f) {
          if (sh_filter_create(&p, &fi) != SH_OK) {
            std::fprintf(stderr, "bad parameters: %s\n", sh_get_last_error_message());
            return 2;
          }
        }
        sim::GloveModel model(stress_glove(s, seed));
        const double end_s = disturbance_end_s(s, model);
        std::vector<StressScorer> sc(sim::kImuCount, StressScorer(s, end_s));
        std::vector<double> rows;
        for_each_stress_sample(
            s, rate, seed,
            [&](int i, double t, double dt, const sim::GloveReading& r,
                const Eigen::Quaterniond& truth) {
              Eigen::Vector3f g = r.gyro_rad_s.cast<float>(), a = r.accel_m_s2.cast<float>(),
                              m = r.mag_uT.cast<float>();
              sh_filter_update(f[i], g.data(), a.data(), m.data(), dt);
              if (dt > 3.0 / rate) sc[static_cast<size_t>(i)].gap(t);
              if (i == 0 && !export_dir.empty()) {
                // The float32 values the filter saw, so both filters get the same input.
                double row[18] = {t,         dt,        g.x(),     g.y(), g.z(), a.x(),
                                  a.y(),     a.z(),     m.x(),     m.y(), m.z(), truth.w(),
                                  truth.x(), truth.y(), truth.z(), end_s, 0,     0};
                rows.insert(rows.end(), row, row + 18);
              }
              sh_quat q;
              if (sh_filter_get_orientation(f[i], &q) != SH_OK) return;
              sc[static_cast<size_t>(i)].add(
                  t, orientation_error(Eigen::Quaterniond(q.w, q.x, q.y, q.z), truth));
            });
        for (int i = 0; i < sim::kImuCount; ++i) {
          sh_filter_destroy(f[i]);
          const StressOutcome& o = sc[static_cast<size_t>(i)].outcome();
          all_within = all_within && o.within(bounds);
          worst.longest_incl_span_s = std::max(worst.longest_incl_span_s, o.longest_incl_span_s);
          worst.incl_after_settle_deg =
              std::max(worst.incl_after_settle_deg, o.incl_after_settle_deg);
          worst.heading_undisturbed_deg =
              std::max(worst.heading_undisturbed_deg, o.heading_undisturbed_deg);
          worst.heading_disturbed_deg =
              std::max(worst.heading_disturbed_deg, o.heading_disturbed_deg);
          worst.heading_after_recover_deg =
              std::max(worst.heading_after_recover_deg, o.heading_after_recover_deg);
          worst.max_incl_deg = std::max(worst.max_incl_deg, o.max_incl_deg);
          worst.finite = worst.finite && o.finite;
        }
        if (!export_dir.empty()) {
          char name[256];
          std::snprintf(name, sizeof name, "%s/%s_%d_%llu.f64", export_dir.c_str(), s.name,
                        static_cast<int>(rate), static_cast<unsigned long long>(seed));
          std::ofstream(name, std::ios::binary)
              .write(reinterpret_cast<const char*>(rows.data()),
                     static_cast<std::streamsize>(rows.size() * sizeof(double)));
        }
      }
    }
    if (!all_within) ++failed_scenarios;
    std::printf("%-20s %-8s %s\n", s.name, all_within ? "within" : "EXCEEDED",
                worst.describe().c_str());
    j[s.name] = {{"within", all_within},
                 {"incl_span_s", worst.longest_incl_span_s},
                 {"incl_after_settle_deg", worst.incl_after_settle_deg},
                 {"max_incl_deg", worst.max_incl_deg},
                 {"heading_deg", worst.heading_undisturbed_deg},
                 {"heading_disturbed_deg", worst.heading_disturbed_deg},
                 {"heading_after_deg", worst.heading_after_recover_deg},
                 {"magnetic", s.magnetic},
                 {"t0_s", s.disturbance_t0_s},
                 {"t1_s", s.disturbance_t1_s},
                 {"gaps", s.gaps}};
  }
  std::printf("stress suite: %d scenario(s) exceeded a bound\n", failed_scenarios);
  if (!json_path.empty()) std::ofstream(json_path) << j.dump(1) << "\n";
  return 0;
}
