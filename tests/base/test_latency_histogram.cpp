// The latency histogram behind sh_channel_statistics: bucket edges, percentiles, reset.
#include <gtest/gtest.h>

#include <cstdint>

#include "base/latency_histogram.hpp"

namespace steadyhand {
namespace {

TEST(LatencyHistogram, EveryValueLiesInItsBucketWithinAnEighthOfAnOctave) {
  for (int64_t v :
       {int64_t{0}, int64_t{1}, int64_t{7}, int64_t{8}, int64_t{9}, int64_t{15}, int64_t{16},
        int64_t{1000}, int64_t{123456}, int64_t{999999937}, int64_t{1} << 35}) {
    const int b = LatencyHistogram::bucket_of(v);
    const int64_t upper = LatencyHistogram::upper_edge(b);
    const int64_t lower = b == 0 ? 0 : LatencyHistogram::upper_edge(b - 1) + 1;
    EXPECT_LE(lower, v) << v;
    EXPECT_GE(upper, v) << v;
    EXPECT_LE(static_cast<double>(upper - lower), 0.125 * static_cast<double>(v) + 1.0) << v;
  }
  // Buckets are contiguous and increasing.
  for (int b = 1; b < LatencyHistogram::kBuckets; ++b) {
    EXPECT_EQ(LatencyHistogram::bucket_of(LatencyHistogram::upper_edge(b - 1) + 1), b) << b;
  }
  // Beyond the range: the last bucket; negative: the first.
  EXPECT_EQ(LatencyHistogram::bucket_of(int64_t{1} << 50), LatencyHistogram::kBuckets - 1);
  EXPECT_EQ(LatencyHistogram::bucket_of(-5), 0);
}

TEST(LatencyHistogram, PercentilesOfAKnownDistribution) {
  LatencyHistogram h;
  // 1 .. 1000 microseconds, once each, shuffled by a stride.
  for (int i = 0; i < 1000; ++i) h.record((static_cast<int64_t>(i) * 389 % 1000 + 1) * 1000);
  LatencySummary s = h.summary();
  EXPECT_EQ(s.count, 1000u);
  EXPECT_EQ(s.max_ns, 1000 * 1000);
  EXPECT_GE(s.p50_ns, 500 * 1000);
  EXPECT_LE(s.p50_ns, 500 * 1000 * 9 / 8);
  EXPECT_GE(s.p99_ns, 990 * 1000);
  EXPECT_LE(s.p99_ns, 1000 * 1000);  // never above the maximum
  EXPECT_EQ(s.last_ns, (999LL * 389 % 1000 + 1) * 1000);
}

TEST(LatencyHistogram, OneOutlierMovesTheMaximumNotTheMedian) {
  LatencyHistogram h;
  for (int i = 0; i < 999; ++i) h.record(20000);
  h.record(5000000);
  LatencySummary s = h.summary();
  EXPECT_EQ(s.max_ns, 5000000);
  EXPECT_LE(s.p50_ns, 20000 * 9 / 8);
  EXPECT_LE(s.p99_ns, 20000 * 9 / 8);
}

TEST(LatencyHistogram, EmptyAndResetReadZero) {
  LatencyHistogram h;
  LatencySummary s = h.summary();
  EXPECT_EQ(s.count, 0u);
  EXPECT_EQ(s.p99_ns, 0);
  h.record(42);
  h.record(-3);  // counted as 0
  EXPECT_EQ(h.summary().count, 2u);
  h.reset();
  s = h.summary();
  EXPECT_EQ(s.count, 0u);
  EXPECT_EQ(s.max_ns, 0);
  EXPECT_EQ(s.p50_ns, 0);
  EXPECT_EQ(s.last_ns, 0);
}

}  // namespace
}  // namespace steadyhand
