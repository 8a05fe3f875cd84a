// Core costs: filter update per sample (each mode) and the per-frame pose reads while a
// simulated glove streams at 1 kHz. Prints figures; asserts nothing.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

#include "drivers/sim/glove_model.hpp"
#include "filter/filter_params_map.hpp"
#include "filter/orientation_filter.hpp"
#include "steadyhand/steadyhand.h"

using namespace steadyhand;
using Clock = std::chrono::steady_clock;

namespace {

double filter_ns_per_sample(sh_filter_mode mode) {
  sim::GloveConfig g;
  g.motion = sim::Motion::FastRotation;
  sim::GloveModel model(g);
  const int n = 200000;
  std::vector<sim::GloveReading> data;
  data.reserve(n);
  for (int k = 0; k < n; ++k) data.push_back(model.measure(0, k * 0.005));
  sh_filter_params p = default_abi_filter_params();
  p.mode = mode;
  OrientationFilter f(filter_params_from_abi(p));
  auto t0 = Clock::now();
  for (const auto& r : data) f.update(r.gyro_rad_s, r.accel_m_s2, &r.mag_uT, 0.005);
  auto t1 = Clock::now();
  volatile double sink = f.orientation_enu().w();
  (void)sink;
  return std::chrono::duration<double, std::nano>(t1 - t0).count() / n;
}

}  // namespace

int main() {
  std::printf("steadyhand %s core benchmark\n", sh_get_version_string());
  for (auto [name, mode] :
       {std::pair{"OFF", SH_FILTER_MODE_OFF}, std::pair{"PAPER", SH_FILTER_MODE_PAPER},
        std::pair{"IMPROVED", SH_FILTER_MODE_IMPROVED}}) {
    std::printf("filter update, mode %-8s %8.1f ns/sample\n", name, filter_ns_per_sample(mode));
  }
  sh_tracker_desc d;
  sh_tracker_desc_init(&d);
  sh_tracker* t = nullptr;
  sh_tracker_create(&d, &t);
  sh_tracker_add_source(t, "sim:?rate_hz=1000&motion=demo", nullptr);
  sh_tracker_start(t);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  for (int readers : {1, 2}) {
    std::atomic<bool> go{true};
    std::vector<std::vector<double>> lat(readers);
    std::vector<std::thread> th;
    for (int r = 0; r < readers; ++r) {
      th.emplace_back([&, r] {
        sh_hand_pose hp;
        while (go.load(std::memory_order_relaxed)) {
          auto a = Clock::now();
          sh_tracker_get_hand_pose(t, SH_HAND_RIGHT, &hp);
          auto b = Clock::now();
          if (lat[r].size() < 2000000)
            lat[r].push_back(std::chrono::duration<double, std::nano>(b - a).count());
        }
      });
    }
    std::this_thread::sleep_for(std::chrono::seconds(1));
    go = false;
    for (auto& x : th) x.join();
    std::vector<double> all;
    for (auto& v : lat) all.insert(all.end(), v.begin(), v.end());
    std::sort(all.begin(), all.end());
    std::printf(
        "get_hand_pose (26 joints), %d reader(s) while streaming 1 kHz: %zu reads/s, p50 %.0f ns, "
        "p99 %.0f ns, max %.0f ns\n",
        readers, all.size(), all[all.size() / 2], all[all.size() * 99 / 100], all.back());
  }
  sh_pose p;
  auto a = Clock::now();
  const int n = 200000;
  for (int i = 0; i < n; ++i)
    sh_tracker_get_segment_pose(t, SH_HAND_RIGHT, SH_SEGMENT_INDEX_TIP, &p);
  auto b = Clock::now();
  std::printf("get_segment_pose: %.0f ns per call\n",
              std::chrono::duration<double, std::nano>(b - a).count() / n);
  // The handle check alone (registry lookup and magic word): the cheapest call on a handle.
  volatile int running = 0;
  a = Clock::now();
  for (int i = 0; i < n; ++i) running = running + sh_tracker_is_running(t);
  b = Clock::now();
  std::printf("is_running (handle check): %.1f ns per call\n",
              std::chrono::duration<double, std::nano>(b - a).count() / n);
  sh_tracker_destroy(t);
  return 0;
}
