// A CPU hog for the latency benchmarks: one spinning thread per hardware thread, for the
// object's lifetime (nothing when constructed with false).
#pragma once

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

namespace steadyhand::bench {

class CpuHog {
 public:
  explicit CpuHog(bool on) {
    if (!on) return;
    for (unsigned i = 0; i < std::max(1u, std::thread::hardware_concurrency()); ++i) {
      threads_.emplace_back([this] {
        volatile double x = 1;
        while (!stop_.load(std::memory_order_relaxed)) x = x * 1.0000001 + 1e-9;
      });
    }
  }
  CpuHog(const CpuHog&) = delete;
  CpuHog& operator=(const CpuHog&) = delete;
  ~CpuHog() {
    stop_ = true;
    for (auto& t : threads_) t.join();
  }

 private:
  std::atomic<bool> stop_{false};
  std::vector<std::thread> threads_;
};

}  // namespace steadyhand::bench
