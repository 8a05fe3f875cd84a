// A channel's latency statistics (sh_channel_statistics): one histogram per stage of a
// sample's way to a readable pose, and the gaps in the device's own sample numbering. The
// channel's driver thread records; any thread reads or resets.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>

#include "base/latency_histogram.hpp"

namespace steadyhand {

enum class LatencyStage { TransportWait = 0, Decode, Filter, Solve, Publish, Total, Count };

/// Host monotonic times of one sample on its way (0 = not known).
struct SampleTimes {
  int64_t sample_ns = 0;   ///< the sample's own time, when on the host clock (else 0)
  int64_t arrival_ns = 0;  ///< the driver's read() returned
  int64_t entry_ns = 0;    ///< the pipeline took the decoded sample
  int64_t filtered_ns = 0;
  int64_t solve_ns = 0;    ///< time spent solving hands
  int64_t publish_ns = 0;  ///< time spent writing snapshots
  int64_t done_ns = 0;     ///< readable
};

class ChannelLatency {
 public:
  LatencyHistogram& stage(LatencyStage s) { return stages_[static_cast<int>(s)]; }
  const LatencyHistogram& stage(LatencyStage s) const { return stages_[static_cast<int>(s)]; }

  /// The writer: one published sample's stages.
  void record(const SampleTimes& t) noexcept {
    if (t.sample_ns > 0 && t.arrival_ns > 0) {
      stage(LatencyStage::TransportWait).record(t.arrival_ns - t.sample_ns);
    }
    if (t.arrival_ns > 0) stage(LatencyStage::Decode).record(t.entry_ns - t.arrival_ns);
    stage(LatencyStage::Filter).record(t.filtered_ns - t.entry_ns);
    stage(LatencyStage::Solve).record(t.solve_ns);
    stage(LatencyStage::Publish).record(t.publish_ns);
    if (t.sample_ns > 0) stage(LatencyStage::Total).record(t.done_ns - t.sample_ns);
    last_published_ns_.store(t.done_ns, std::memory_order_relaxed);
  }
  /// The writer: the device numbers its samples (from 1); counts the numbers skipped.
  void device_sequence(uint64_t seq) noexcept {
    if (seq == 0) return;
    if (last_sequence_ != 0 && seq > last_sequence_ + 1) {
      gaps_.fetch_add(seq - last_sequence_ - 1, std::memory_order_relaxed);
    }
    last_sequence_ = seq;
  }

  uint64_t sequence_gaps() const noexcept { return gaps_.load(std::memory_order_relaxed); }
  int64_t last_published_ns() const noexcept {
    return last_published_ns_.load(std::memory_order_relaxed);
  }
  /// Any thread (the writer's last sequence number stays: the next gap still counts).
  void reset() noexcept {
    for (auto& h : stages_) h.reset();
    gaps_.store(0, std::memory_order_relaxed);
  }
  /// A slot taken by a new channel: everything, the writer's state too (no writer then).
  void clear() noexcept {
    reset();
    last_sequence_ = 0;
    last_published_ns_.store(0, std::memory_order_relaxed);
  }

 private:
  std::array<LatencyHistogram, static_cast<int>(LatencyStage::Count)> stages_;
  std::atomic<uint64_t> gaps_{0};
  std::atomic<int64_t> last_published_ns_{0};
  uint64_t last_sequence_ = 0;  ///< the writer's
};

}  // namespace steadyhand
