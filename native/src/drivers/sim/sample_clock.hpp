// When the simulated glove's samples are taken: a nominal rate, optionally with time-step
// jitter and with sample gaps (a radio or USB hiccup) — the filter stress suite's timing
// faults. Deterministic for a seed. Header-only; used by the sim: source and the tests.
#pragma once

#include <cstdint>
#include <random>

namespace steadyhand::sim {

struct SampleTiming {
  double rate_hz = 100.0;
  /// Each step is (1 + u) / rate with u uniform in [-jitter, jitter]; 0 = regular.
  double jitter = 0.0;
  /// Gaps: every 4-8 s (after the first 3 s) 50-200 ms pass without a sample.
  bool gaps = false;
  uint64_t seed = 1;
};

class SampleClock {
 public:
  explicit SampleClock(const SampleTiming& t)
      : t_(t), rng_(t.seed * 0x94D049BB133111EBull + 5), next_gap_s_(3.0 + between(0.0, 2.0)) {}

  /// The time of the next sample (s since the start; the first is 0).
  double next() {
    if (first_) {
      first_ = false;
      return now_s_;
    }
    double step = 1.0 / t_.rate_hz;
    if (t_.jitter > 0) step *= 1.0 + between(-t_.jitter, t_.jitter);
    now_s_ += step;
    if (t_.gaps && now_s_ >= next_gap_s_) {
      now_s_ += between(0.05, 0.2);
      next_gap_s_ = now_s_ + between(4.0, 8.0);
    }
    return now_s_;
  }

 private:
  double between(double lo, double hi) {
    return lo + (hi - lo) * std::uniform_real_distribution<double>(0.0, 1.0)(rng_);
  }
  SampleTiming t_;
  std::mt19937_64 rng_;
  double now_s_ = 0.0;
  double next_gap_s_;
  bool first_ = true;
};

}  // namespace steadyhand::sim
