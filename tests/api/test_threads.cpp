// Threads and the pose store: readers on several threads at high rate while sources start,
// stop, are added and removed; they see fresh, consistent values and never a torn one.
// TSan runs this in CI.
#include <atomic>
#include <cmath>
#include <cstring>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "common/api_helpers.hpp"

using namespace steadyhand::testing;

namespace {

/// A hand pose from one snapshot is internally consistent: the wrist, palm and finger
/// metacarpals share the palm sensor's orientation and timestamp exactly, every quaternion is
/// unit, and the index joints form a chain of the configured bone lengths.
bool consistent(const sh_hand_pose& hp) {
  const sh_pose& palm = hp.segments[SH_SEGMENT_PALM];
  if (!(palm.flags & SH_POSE_ORIENTATION_VALID)) return true;  // nothing yet
  for (int s : {SH_SEGMENT_WRIST, SH_SEGMENT_INDEX_METACARPAL, SH_SEGMENT_LITTLE_METACARPAL}) {
    const sh_pose& p = hp.segments[s];
    if (std::memcmp(&p.orientation, &palm.orientation, sizeof(sh_quat)) != 0) return false;
    if (p.timestamp_ns != palm.timestamp_ns) return false;
  }
  for (const sh_pose& p : hp.segments) {
    double n =
        double(p.orientation.x) * p.orientation.x + double(p.orientation.y) * p.orientation.y +
        double(p.orientation.z) * p.orientation.z + double(p.orientation.w) * p.orientation.w;
    if (std::abs(n - 1.0) > 1e-4) return false;
  }
  const sh_pose& a = hp.segments[SH_SEGMENT_INDEX_PROXIMAL];
  const sh_pose& b = hp.segments[SH_SEGMENT_INDEX_INTERMEDIATE];
  double dx = a.position_m.x - b.position_m.x, dy = a.position_m.y - b.position_m.y,
         dz = a.position_m.z - b.position_m.z;
  return std::abs(std::sqrt(dx * dx + dy * dy + dz * dz) - 0.040) < 1e-4;
}

}  // namespace

TEST(Threads, ReadersSeeFreshConsistentPosesWhileSourcesComeAndGo) {
  int threads_before = thread_count();
  sh_tracker* t = make_tracker();
  sh_source_id a;
  ASSERT_EQ(sh_tracker_add_source(t, "sim:?rate_hz=1000&motion=demo", &a), SH_OK);
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  std::atomic<bool> done{false};
  std::atomic<uint64_t> reads{0}, bad{0}, fresh{0}, backwards{0};
  std::atomic<uint64_t> fresh_per_reader[4] = {};
  std::vector<std::thread> readers;
  for (int r = 0; r < 4; ++r) {
    readers.emplace_back([&, r] {
      uint64_t last_seq = 0;
      int64_t last_t = 0;
      while (!done.load(std::memory_order_relaxed)) {
        sh_hand_pose hp;
        if (sh_tracker_get_hand_pose(t, SH_HAND_RIGHT, &hp) != SH_OK) {
          bad.fetch_add(1);
          continue;
        }
        reads.fetch_add(1, std::memory_order_relaxed);
        if (!consistent(hp)) bad.fetch_add(1);
        const sh_pose& palm = hp.segments[SH_SEGMENT_PALM];
        if (palm.sequence != last_seq && palm.flags) {
          fresh.fetch_add(1, std::memory_order_relaxed);
          fresh_per_reader[r].fetch_add(1, std::memory_order_relaxed);
        }
        // Within one source's life the palm's stamp never goes back.
        if (palm.flags && palm.timestamp_ns < last_t && palm.sequence > last_seq)
          backwards.fetch_add(1);
        last_seq = palm.sequence;
        last_t = palm.timestamp_ns;
        if (r == 0) {
          sh_pose single;
          if (sh_tracker_get_segment_pose(t, SH_HAND_RIGHT, SH_SEGMENT_INDEX_TIP, &single) != SH_OK)
            bad.fetch_add(1);
        }
      }
    });
  }
  // Meanwhile the configuring thread churns: stop/start, add/remove a second source.
  for (int round = 0; round < 10; ++round) {
    sh_source_id b;
    ASSERT_EQ(sh_tracker_add_source(t, "sim:?hand=left&rate_hz=500", &b), SH_OK);
    std::this_thread::sleep_for(std::chrono::milliseconds(40));
    ASSERT_EQ(sh_tracker_stop(t), SH_OK);
    ASSERT_EQ(sh_tracker_start(t), SH_OK);
    std::this_thread::sleep_for(std::chrono::milliseconds(40));
    ASSERT_EQ(sh_tracker_remove_source(t, b), SH_OK);
  }
  // Keep streaming until every reader has seen fresh values (a loaded machine may starve
  // some reader threads for a while), at most 30 s.
  wait_until(
      [&] {
        for (auto& f : fresh_per_reader) {
          if (f.load() <= 50) return false;
        }
        return true;
      },
      std::chrono::seconds(30));
  done = true;
  for (auto& th : readers) th.join();
  std::printf("reads %llu, fresh palm values %llu, inconsistent %llu\n",
              static_cast<unsigned long long>(reads.load()),
              static_cast<unsigned long long>(fresh.load()),
              static_cast<unsigned long long>(bad.load()));
  EXPECT_EQ(bad.load(), 0u);
  EXPECT_EQ(backwards.load(), 0u);
  for (int r = 0; r < 4; ++r) EXPECT_GT(fresh_per_reader[r].load(), 50u) << "reader " << r;
  EXPECT_GT(reads.load(), 1000u);
  sh_tracker_destroy(t);
  EXPECT_EQ(thread_count(), threads_before);  // no thread of ours is left
}

TEST(Threads, LogCallbackRunsOnDriverThreadsAndStopsAtDestroy) {
  struct Sink {
    std::atomic<int> messages{0};
  } sink;
  sh_tracker_desc d;
  sh_tracker_desc_init(&d);
  d.log_level = SH_LOG_DEBUG;
  d.log_user = &sink;
  d.log_callback = [](void* user, sh_log_level, const char* msg) {
    ASSERT_NE(msg, nullptr);
    static_cast<Sink*>(user)->messages.fetch_add(1);
  };
  sh_tracker* t = nullptr;
  ASSERT_EQ(sh_tracker_create(&d, &t), SH_OK);
  ASSERT_EQ(sh_tracker_add_source(t, "sim:", nullptr), SH_OK);
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  sh_tracker_destroy(t);
  int after = sink.messages.load();
  EXPECT_GT(after, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(sink.messages.load(), after);
}
