// A latency histogram that a writer thread fills and any thread reads, without locks: counts
// in log-linear buckets (8 per octave, so a percentile is known to within 12.5 % of its
// value), the exact maximum and the last value. Wait-free on both sides; a read while the
// writer records may see that one record in some fields and not others.
#pragma once

#include <atomic>
#include <cstdint>

namespace steadyhand {

struct LatencySummary {
  uint64_t count = 0;
  int64_t last_ns = 0;
  int64_t p50_ns = 0;  ///< the upper edge of the bucket holding the median
  int64_t p99_ns = 0;
  int64_t max_ns = 0;
};

class LatencyHistogram {
 public:
  /// 8 exact buckets for 0..7 ns, then 8 per octave up to 2^36 ns (69 s); longer values
  /// count in the last bucket (the maximum stays exact).
  static constexpr int kSubBuckets = 8;
  static constexpr int kOctaves = 34;
  static constexpr int kBuckets = kSubBuckets * (kOctaves + 1);

  /// Records one value (negative values count as 0). Any thread; meant for one writer.
  void record(int64_t ns) noexcept;
  /// Any thread.
  LatencySummary summary() const noexcept;
  /// Forgets every value. Any thread; a value recorded meanwhile may survive or not.
  void reset() noexcept;

  /// Bucket arithmetic, exposed for tests.
  static int bucket_of(int64_t ns) noexcept;
  static int64_t upper_edge(int bucket) noexcept;

 private:
  std::atomic<uint64_t> buckets_[kBuckets] = {};
  std::atomic<uint64_t> count_{0};
  std::atomic<int64_t> last_{0};
  std::atomic<int64_t> max_{0};
};

}  // namespace steadyhand
