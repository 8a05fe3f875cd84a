// Per-channel latency statistics through the C API (sh_tracker_get_channel_statistics): every
// stage measured on live sources, none of the host-clock ones on simulated time, the stages
// inside the total, the sequence gaps, reset, and the errors.
#include <gtest/gtest.h>

#include <vector>

#include "common/api_helpers.hpp"
#include "steadyhand/steadyhand.h"

namespace steadyhand::testing {
namespace {

sh_channel_statistics stats_of(sh_tracker* t, sh_channel_id id) {
  sh_channel_statistics s{};
  s.struct_size = sizeof s;
  EXPECT_EQ(sh_tracker_get_channel_statistics(t, id, &s), SH_OK) << sh_get_last_error_message();
  return s;
}

TEST(ChannelStatistics, ALiveSourceMeasuresEveryStageInsideTheTotal) {
  sh_tracker* t = make_tracker();
  sh_source_id src = 0;
  ASSERT_EQ(sh_tracker_add_source(t, "sim:?motion=demo&rate_hz=200", &src), SH_OK);
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  auto list = channels_of(t);
  ASSERT_EQ(list.size(), 4u);  // three IMUs and the wrist marker
  ASSERT_TRUE(wait_until([&] {
    for (const auto& c : list) {
      if (stats_of(t, c.id).total.count < 50) return false;
    }
    return true;
  }));
  ASSERT_EQ(sh_tracker_stop(t), SH_OK);
  const int64_t now = sh_get_time_ns();
  for (const auto& c : list) {
    SCOPED_TRACE(c.name);
    sh_channel_statistics s = stats_of(t, c.id);
    EXPECT_EQ(s.struct_size, sizeof s);
    EXPECT_EQ(s.id, c.id);
    EXPECT_GE(s.samples, 50u);
    EXPECT_EQ(s.sequence_gaps, 0u);
    // Every published sample measured in every stage (the filter is 0 for the marker).
    for (const sh_latency_stats* l :
         {&s.transport_wait, &s.decode, &s.filter, &s.solve, &s.publish, &s.total}) {
      EXPECT_EQ(l->count, s.samples);
      EXPECT_LE(l->p50_ns, l->p99_ns);
      EXPECT_LE(l->p99_ns, l->max_ns);
      EXPECT_GE(l->last_ns, 0);
      // A sample's stages are parts of its total: no stage's worst exceeds the worst total.
      EXPECT_LE(l->max_ns, s.total.max_ns);
    }
    EXPECT_GT(s.total.p50_ns, 0);
    EXPECT_GT(s.solve.max_ns, 0);  // every channel drives the right hand
    EXPECT_GT(s.publish.max_ns, 0);
    // The newest sample's pose became readable after its time stamp, and before now.
    EXPECT_GE(s.last_published_ns, s.last_sample_ns);
    EXPECT_LE(s.last_published_ns, now);
    EXPECT_EQ(s.last_published_ns - s.last_sample_ns, s.total.last_ns);
  }
  sh_tracker_destroy(t);
}

TEST(ChannelStatistics, SimulatedTimeMeasuresOnlyTheHostStages) {
  sh_tracker* t = make_tracker();
  sh_source_id src = 0;
  ASSERT_EQ(sh_tracker_add_source(t, "sim:?motion=flex&realtime=0&duration_s=2&rate_hz=100", &src),
            SH_OK);
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  ASSERT_TRUE(wait_for_state(t, src, SH_SOURCE_FINISHED));
  for (const auto& c : channels_of(t)) {
    SCOPED_TRACE(c.name);
    sh_channel_statistics s = stats_of(t, c.id);
    EXPECT_EQ(s.samples, 201u);  // t = 0, 0.01, ..., 2.00 s
    EXPECT_EQ(s.sequence_gaps, 0u);
    // The source's clock is not the host's: no transport wait, no total.
    EXPECT_EQ(s.transport_wait.count, 0u);
    EXPECT_EQ(s.total.count, 0u);
    EXPECT_EQ(s.total.max_ns, 0);
    EXPECT_EQ(s.filter.count, s.samples);
    EXPECT_EQ(s.solve.count, s.samples);
    EXPECT_GT(s.last_published_ns, 0);
  }
  sh_tracker_destroy(t);
}

TEST(ChannelStatistics, ResetForgetsOneChannelOrAll) {
  sh_tracker* t = make_tracker();
  sh_source_id src = 0;
  ASSERT_EQ(sh_tracker_add_source(t, "sim:?realtime=0&duration_s=1&rate_hz=100", &src), SH_OK);
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  ASSERT_TRUE(wait_for_state(t, src, SH_SOURCE_FINISHED));
  auto list = channels_of(t);
  ASSERT_GE(list.size(), 2u);
  ASSERT_EQ(sh_tracker_reset_channel_statistics(t, list[0].id), SH_OK);
  sh_channel_statistics a = stats_of(t, list[0].id), b = stats_of(t, list[1].id);
  EXPECT_EQ(a.filter.count, 0u);
  EXPECT_EQ(a.filter.max_ns, 0);
  EXPECT_EQ(a.samples, 101u);  // the channel's sample count is its state, not a statistic
  EXPECT_EQ(b.filter.count, 101u);
  ASSERT_EQ(sh_tracker_reset_channel_statistics(t, SH_INVALID_ID), SH_OK);
  for (const auto& c : list) EXPECT_EQ(stats_of(t, c.id).solve.count, 0u);
  sh_tracker_destroy(t);
}

TEST(ChannelStatistics, MisuseIsAnErrorThatChangesNothing) {
  sh_tracker* t = make_tracker();
  sh_source_id src = 0;
  ASSERT_EQ(sh_tracker_add_source(t, "sim:?realtime=0&duration_s=1", &src), SH_OK);
  sh_channel_statistics s{};
  s.struct_size = sizeof s;
  EXPECT_EQ(sh_tracker_get_channel_statistics(t, 9999, &s), SH_ERROR_NOT_FOUND);
  EXPECT_EQ(sh_tracker_get_channel_statistics(nullptr, 0, &s), SH_ERROR_INVALID_HANDLE);
  auto list = channels_of(t);
  ASSERT_FALSE(list.empty());
  EXPECT_EQ(sh_tracker_get_channel_statistics(t, list[0].id, nullptr), SH_ERROR_INVALID_ARGUMENT);
  s.struct_size = 16;  // below the first released layout
  EXPECT_EQ(sh_tracker_get_channel_statistics(t, list[0].id, &s), SH_ERROR_STRUCT_SIZE);
  EXPECT_EQ(s.struct_size, 16u);
  EXPECT_EQ(sh_tracker_reset_channel_statistics(t, 9999), SH_ERROR_NOT_FOUND);
  EXPECT_EQ(sh_tracker_reset_channel_statistics(nullptr, SH_INVALID_ID), SH_ERROR_INVALID_HANDLE);
  // A channel that has seen nothing yet reads all zero.
  s.struct_size = sizeof s;
  ASSERT_EQ(sh_tracker_get_channel_statistics(t, list[0].id, &s), SH_OK);
  EXPECT_EQ(s.samples, 0u);
  EXPECT_EQ(s.total.count, 0u);
  EXPECT_EQ(s.last_published_ns, 0);
  sh_tracker_destroy(t);
}

}  // namespace
}  // namespace steadyhand::testing
