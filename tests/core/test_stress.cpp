// Readers on four threads call every per-frame read at high rate while the configuring thread
// adds, starts, stops, unplugs (emulated Yost sensors), replugs and removes sources; then the
// readers stop and the tracker is destroyed. Must be TSan-clean, deadlock-free (a watchdog
// aborts after 120 s), leave no thread of ours, and every read must succeed.
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "common/api_helpers.hpp"
#include "common/robustness_log.hpp"
#include "yost_rig.hpp"

using namespace steadyhand::testing;
using yost_test::Rig;
using yost_test::Via;

TEST(Stress, ReadersWhileSourcesChurnAndUnplug) {
  std::atomic<bool> finished{false};
  std::thread watchdog([&] {
    for (int i = 0; i < 1200 && !finished.load(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (!finished.load()) {
      std::fprintf(stderr, "stress test: no progress for 120 s (deadlock?)\n");
      std::abort();
    }
  });
  steadyhand::yost_emu::Config cfg;
  cfg.sensors = 3;
  Rig rig(cfg);
  int threads_before = thread_count();  // the emulator's own thread is named "sh-yost-emu"
  rig.make_tracker(SH_FILTER_MODE_PAPER, SH_CONVENTION_UNITY);
  sh_tracker* t = rig.tracker;

  std::atomic<bool> stop{false};
  std::atomic<uint64_t> reads{0}, failures{0}, bad_quats{0};
  std::vector<std::thread> readers;
  for (int r = 0; r < 4; ++r) {
    readers.emplace_back([&, r] {
      while (!stop.load(std::memory_order_relaxed)) {
        sh_hand_pose hp;
        if (sh_tracker_get_hand_pose(t, static_cast<sh_hand>(r % 2), &hp) != SH_OK)
          failures.fetch_add(1);
        for (const sh_pose& p : hp.segments) {
          if (!(p.flags & SH_POSE_ORIENTATION_VALID)) continue;
          double n = double(p.orientation.x) * p.orientation.x +
                     double(p.orientation.y) * p.orientation.y +
                     double(p.orientation.z) * p.orientation.z +
                     double(p.orientation.w) * p.orientation.w;
          if (std::abs(n - 1.0) > 1e-4 || !std::isfinite(p.position_m.x)) bad_quats.fetch_add(1);
        }
        sh_pose p;
        if (sh_tracker_get_segment_pose(t, SH_HAND_RIGHT, SH_SEGMENT_INDEX_TIP, &p) != SH_OK)
          failures.fetch_add(1);
        if (r == 3) {  // also the slower reads an inspector makes
          uint32_t n = 0;
          sh_channel_info ch[SH_MAX_CHANNELS];
          for (auto& c : ch) c.struct_size = sizeof c;
          sh_result e = sh_tracker_enumerate_channels(t, SH_MAX_CHANNELS, &n, ch);
          if (e != SH_OK) failures.fetch_add(1);
          for (uint32_t i = 0; i < n && e == SH_OK; ++i) {
            sh_channel_state s{};
            s.struct_size = sizeof s;
            sh_result cs = sh_tracker_get_channel_state(t, ch[i].id, &s);
            if (cs != SH_OK && cs != SH_ERROR_NOT_FOUND)
              failures.fetch_add(1);  // may vanish meanwhile
          }
          sh_event ev;
          while (sh_tracker_poll_event(t, &ev) == SH_OK) {}
        }
        reads.fetch_add(1, std::memory_order_relaxed);
      }
    });
  }

  auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  int rounds = 0, clean_rounds = 0;
  for (; rounds < 6; ++rounds) {
    const uint64_t failures_before = failures.load() + bad_quats.load();
    rig.add_all(Via::Termios);
    sh_source_id sim = SH_INVALID_ID;
    ASSERT_EQ(sh_tracker_add_source(t, "sim:?hand=left&rate_hz=500", &sim), SH_OK);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    rig.emu->unplug(rounds % 3);
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    ASSERT_EQ(sh_tracker_stop(t), SH_OK);
    rig.emu->replug(rounds % 3);
    ASSERT_EQ(sh_tracker_start(t), SH_OK);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    for (sh_source_id id : rig.sources) ASSERT_EQ(sh_tracker_remove_source(t, id), SH_OK);
    rig.sources.clear();
    ASSERT_EQ(sh_tracker_remove_source(t, sim), SH_OK);
    EXPECT_EQ(thread_count(), threads_before);  // every removed source's thread is gone
    if (thread_count() == threads_before && failures.load() + bad_quats.load() == failures_before)
      ++clean_rounds;
  }
  rig.add_all(Via::Termios);  // destroyed while running, below
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  stop = true;
  for (auto& th : readers) th.join();
  sh_tracker_destroy(t);
  rig.tracker = nullptr;
  double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  finished = true;
  watchdog.join();
  std::printf(
      "stress: %d rounds in %.1f s, %llu reads on 4 threads, %llu failed, %llu bad values\n",
      rounds, secs, static_cast<unsigned long long>(reads.load()),
      static_cast<unsigned long long>(failures.load()),
      static_cast<unsigned long long>(bad_quats.load()));
  char observed[200];
  std::snprintf(observed, sizeof observed,
                "%llu reads on 4 threads in %.1f s, %llu failed, %llu bad values",
                static_cast<unsigned long long>(reads.load()), secs,
                static_cast<unsigned long long>(failures.load()),
                static_cast<unsigned long long>(bad_quats.load()));
  log_fault(
      "threads", "source churn under 4 reader threads (add, unplug, stop, replug, start, remove)",
      static_cast<uint64_t>(rounds), static_cast<uint64_t>(clean_rounds),
      "every read succeeds with a unit quaternion, no thread left behind, destroy while running",
      observed);
  EXPECT_EQ(failures.load(), 0u);
  EXPECT_EQ(bad_quats.load(), 0u);
  EXPECT_GT(reads.load(), 1000u);
  EXPECT_EQ(thread_count(), threads_before);
}
