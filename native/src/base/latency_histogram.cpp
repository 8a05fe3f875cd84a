#include "base/latency_histogram.hpp"

namespace steadyhand {

int LatencyHistogram::bucket_of(int64_t ns) noexcept {
  if (ns < kSubBuckets) return ns < 0 ? 0 : static_cast<int>(ns);
  const uint64_t v = static_cast<uint64_t>(ns);
  const int octave = 63 - __builtin_clzll(v);  // >= 3
  const int sub = static_cast<int>((v >> (octave - 3)) & (kSubBuckets - 1));
  const int bucket = (octave - 2) * kSubBuckets + sub;
  return bucket < kBuckets ? bucket : kBuckets - 1;
}

int64_t LatencyHistogram::upper_edge(int bucket) noexcept {
  if (bucket < kSubBuckets) return bucket;
  const int octave = bucket / kSubBuckets + 2;
  const int64_t sub = bucket % kSubBuckets;
  return ((kSubBuckets + sub + 1) << (octave - 3)) - 1;
}

void LatencyHistogram::record(int64_t ns) noexcept {
  if (ns < 0) ns = 0;
  buckets_[bucket_of(ns)].fetch_add(1, std::memory_order_relaxed);
  count_.fetch_add(1, std::memory_order_relaxed);
  last_.store(ns, std::memory_order_relaxed);
  int64_t m = max_.load(std::memory_order_relaxed);
  while (ns > m && !max_.compare_exchange_weak(m, ns, std::memory_order_relaxed)) {}
}

LatencySummary LatencyHistogram::summary() const noexcept {
  LatencySummary s;
  uint64_t counts[kBuckets];
  uint64_t total = 0;
  for (int b = 0; b < kBuckets; ++b) {
    counts[b] = buckets_[b].load(std::memory_order_relaxed);
    total += counts[b];
  }
  s.count = total;
  s.last_ns = last_.load(std::memory_order_relaxed);
  s.max_ns = max_.load(std::memory_order_relaxed);
  if (total == 0) return s;
  // The smallest bucket whose cumulative count reaches the rank (nearest-rank percentile).
  const uint64_t rank50 = (total + 1) / 2;
  const uint64_t rank99 = total - total / 100;
  uint64_t seen = 0;
  bool have50 = false;
  for (int b = 0; b < kBuckets; ++b) {
    seen += counts[b];
    if (!have50 && seen >= rank50) {
      s.p50_ns = upper_edge(b);
      have50 = true;
    }
    if (seen >= rank99) {
      s.p99_ns = upper_edge(b);
      break;
    }
  }
  // A bucket's edge may exceed the largest value in it.
  if (s.p50_ns > s.max_ns) s.p50_ns = s.max_ns;
  if (s.p99_ns > s.max_ns) s.p99_ns = s.max_ns;
  return s;
}

void LatencyHistogram::reset() noexcept {
  for (auto& b : buckets_) b.store(0, std::memory_order_relaxed);
  count_.store(0, std::memory_order_relaxed);
  last_.store(0, std::memory_order_relaxed);
  max_.store(0, std::memory_order_relaxed);
}

}  // namespace steadyhand
