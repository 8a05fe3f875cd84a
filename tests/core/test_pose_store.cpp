// The pose store (core/pose_reader.hpp): the hand is solved on the writer side after every
// sample (once per frame for a source that pushes frames) and reads copy it. A read right after a
// sample's publication reflects that sample; a hand no new sample replaces still turns STALE, and
// its position untracked, on the reader's clock; a hand read is one solve.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "api/api_common.hpp"
#include "common/api_helpers.hpp"
#include "common/watch_tap.hpp"
#include "core/tracker.hpp"
#include "steadyhand/steadyhand.h"

using namespace steadyhand;
using namespace steadyhand::testing;

namespace {

/// The channel bound to the right palm (SH_INVALID_ID if none).
sh_channel_id palm_channel(const sh_tracker* t) {
  for (const sh_channel_info& c : channels_of(t)) {
    if (c.hand == SH_HAND_RIGHT && c.segment == SH_SEGMENT_PALM) return c.id;
  }
  return SH_INVALID_ID;
}

/// Runs a finite source to its end with `watch` attached to the pipeline; false if it did not
/// finish. The tracker is stopped and the tap detached afterwards.
bool run_watched(sh_tracker* t, sh_source_id src, WatchTap& watch) {
  t->impl.attach_tap(watch);
  bool ok = sh_tracker_start(t) == SH_OK &&
            wait_for_state(t, src, SH_SOURCE_FINISHED, std::chrono::seconds(60));
  ok = sh_tracker_stop(t) == SH_OK && ok;
  t->impl.detach_tap(watch);
  return ok;
}

}  // namespace

// Inside the tap's `published` (the driver thread, right after the sample): the hand read then
// carries that very sample — its time stamp and its sample count — for every palm sample.
TEST(PoseStore, AReadAfterASamplesPublicationReflectsIt) {
  sh_tracker* t = make_tracker();
  sh_source_id src;
  ASSERT_EQ(sh_tracker_add_source(t, "sim:?motion=demo&realtime=0&marker=0&duration_s=3", &src),
            SH_OK);
  const sh_channel_id palm = palm_channel(t);
  ASSERT_NE(palm, SH_INVALID_ID);
  std::mutex mu;
  int checked = 0, behind = 0;
  WatchTap watch([&](sh_channel_id id, const ChannelSnapshot& snap) {
    if (id != palm || !(snap.flags & SH_CHANNEL_VALID)) return;
    sh_pose p;
    EXPECT_EQ(sh_tracker_get_segment_pose(t, SH_HAND_RIGHT, SH_SEGMENT_PALM, &p), SH_OK);
    std::lock_guard<std::mutex> lock(mu);
    ++checked;
    if (p.timestamp_ns != snap.timestamp_ns || p.sequence != snap.samples) ++behind;
  });
  ASSERT_TRUE(run_watched(t, src, watch));
  EXPECT_GT(checked, 200);
  EXPECT_EQ(behind, 0) << "reads that did not show the sample just published, of " << checked;
  sh_tracker_destroy(t);
}

// The simulator pushes each instant's channels as one frame: the hand is solved once, at the
// frame's end, so a hand read when the palm's sample is published already holds the finger
// samples of the same instant (solving after every sample, it would hold the previous ones).
TEST(PoseStore, AFrameOfChannelsIsSolvedOnceWithAllOfThem) {
  sh_tracker* t = make_tracker();
  sh_source_id src;
  ASSERT_EQ(sh_tracker_add_source(t, "sim:?motion=flex&realtime=0&marker=0&duration_s=2", &src),
            SH_OK);
  const sh_channel_id palm = palm_channel(t);
  ASSERT_NE(palm, SH_INVALID_ID);
  std::mutex mu;
  int checked = 0, mixed = 0;
  WatchTap watch([&](sh_channel_id id, const ChannelSnapshot& snap) {
    if (id != palm || !(snap.flags & SH_CHANNEL_VALID)) return;
    sh_hand_pose hp;
    EXPECT_EQ(sh_tracker_get_hand_pose(t, SH_HAND_RIGHT, &hp), SH_OK);
    // The intermediate's sequence sums the palm's, the proximal's and its own sample counts.
    const uint64_t inter = hp.segments[SH_SEGMENT_INDEX_INTERMEDIATE].sequence;
    std::lock_guard<std::mutex> lock(mu);
    ++checked;
    if (inter != 3 * snap.samples) ++mixed;
  });
  ASSERT_TRUE(run_watched(t, src, watch));
  EXPECT_GT(checked, 150);
  EXPECT_EQ(mixed, 0) << "hand reads mixing two instants, of " << checked;
  sh_tracker_destroy(t);
}

// A source that stops sending (a finished real-time sim: the host's clock goes on): without a
// new sample, and so without a new solve, the hand turns STALE after the stale time-out and
// its position untracked after the lost time-out — judged by the reads.
TEST(PoseStore, AHandNoSampleReplacesTurnsStaleOnTheReadersClock) {
  sh_tracker* t = make_tracker();
  ASSERT_EQ(sh_tracker_set_timeouts(t, 0.2, 0.6), SH_OK);
  sh_source_id src;
  ASSERT_EQ(sh_tracker_add_source(t, "sim:?motion=static&duration_s=0.5", &src), SH_OK);
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  auto wrist = [&] {
    sh_pose p;
    EXPECT_EQ(sh_tracker_get_segment_pose(t, SH_HAND_RIGHT, SH_SEGMENT_WRIST, &p), SH_OK);
    return p;
  };
  ASSERT_TRUE(wait_for_state(t, src, SH_SOURCE_FINISHED, std::chrono::seconds(10)));
  const auto finished = std::chrono::steady_clock::now();
  const sh_pose last = wrist();
  ASSERT_TRUE(last.flags & SH_POSE_ORIENTATION_VALID);
  ASSERT_TRUE(
      wait_until([&] { return (wrist().flags & SH_POSE_STALE) != 0; }, std::chrono::seconds(2)));
  const double stale_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - finished).count();
  sh_hand_pose hp;
  ASSERT_EQ(sh_tracker_get_hand_pose(t, SH_HAND_RIGHT, &hp), SH_OK);
  for (const sh_pose& p : hp.segments) EXPECT_TRUE(p.flags & SH_POSE_STALE);
  ASSERT_TRUE(wait_until([&] { return (wrist().flags & SH_POSE_POSITION_TRACKED) == 0; },
                         std::chrono::seconds(3)));
  const sh_pose lost = wrist();
  EXPECT_TRUE(lost.flags & SH_POSE_POSITION_VALID);  // held where last seen
  EXPECT_EQ(lost.sequence, last.sequence);           // no new solve: the same snapshot
  EXPECT_EQ(lost.position_m.x, last.position_m.x);
  std::printf("stale %.2f s after the source finished (time-out 0.2 s)\n", stale_s);
  sh_tracker_destroy(t);
}

// Two readers against four writers: every hand read is one solve — all its measured segments
// carry the sample counts of one moment (the palm and the finger channels advance together in
// the simulator, so a torn read would mix counts from different solves).
TEST(PoseStore, AHandReadIsOneSolve) {
  sh_tracker* t = make_tracker();
  sh_source_id src;
  ASSERT_EQ(sh_tracker_add_source(t, "sim:?motion=flex&rate_hz=1000&marker=0&duration_s=2", &src),
            SH_OK);
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  std::atomic<bool> done{false};
  std::atomic<long> reads{0}, torn{0};
  auto reader = [&] {
    while (!done.load()) {
      sh_hand_pose hp;
      sh_tracker_get_hand_pose(t, SH_HAND_RIGHT, &hp);
      const sh_pose& palm = hp.segments[SH_SEGMENT_PALM];
      const sh_pose& prox = hp.segments[SH_SEGMENT_INDEX_PROXIMAL];
      const sh_pose& tip = hp.segments[SH_SEGMENT_INDEX_TIP];
      if (!(palm.flags & SH_POSE_ORIENTATION_VALID)) continue;
      ++reads;
      // The tip's sequence sums the palm's and the chain's measured samples of its solve.
      if (tip.sequence < prox.sequence || prox.sequence < palm.sequence) ++torn;
      if (tip.timestamp_ns < palm.timestamp_ns) ++torn;
    }
  };
  std::thread r1(reader), r2(reader);
  wait_for_state(t, src, SH_SOURCE_FINISHED, std::chrono::seconds(20));
  done = true;
  r1.join();
  r2.join();
  EXPECT_GT(reads.load(), 1000);
  EXPECT_EQ(torn.load(), 0);
  sh_tracker_destroy(t);
}
