// A latest-value cell for one writer and any number of readers (the pose store's building
// block). Two slots, each guarded by its own sequence counter: the writer fills the slot the
// readers are not being pointed at, then publishes it, so a reader only retries if the writer
// completed a whole further update during its copy (a writer preempted mid-write never holds
// readers up), and a reader only returns the slot that is still published after its copy
// (so successive reads never go back in time). The payload is stored as relaxed atomic
// words, so there is no data race in the C++ memory model (TSan-clean) and no torn value.
// Readers never block the writer, never allocate, and give up after a bounded number of
// retries (reported as failure; in practice unreachable).
#pragma once

#include <atomic>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace steadyhand {

template <typename T>
class LatestValue {
  static_assert(std::is_trivially_copyable_v<T>, "LatestValue needs a trivially copyable T");
  static constexpr size_t kWords = (sizeof(T) + sizeof(uint64_t) - 1) / sizeof(uint64_t);

 public:
  LatestValue() {
    store(T{});  // both slots, so no word is ever read uninitialised
    store(T{});
  }

  /// Single writer. Wait-free.
  void store(const T& value) noexcept {
    uint32_t next = 1u - published_.load(std::memory_order_relaxed);
    Slot& s = slots_[next];
    uint64_t seq = s.seq.load(std::memory_order_relaxed);
    s.seq.store(seq + 1, std::memory_order_relaxed);  // odd: being written
    uint64_t words[kWords] = {};
    std::memcpy(words, &value, sizeof(T));
    // Release stores: the odd sequence number is visible before any new word (no fences,
    // which ThreadSanitizer does not model).
    for (size_t i = 0; i < kWords; ++i) s.data[i].store(words[i], std::memory_order_release);
    s.seq.store(seq + 2, std::memory_order_release);  // even: complete
    published_.store(next, std::memory_order_release);
  }

  /// Any thread. Returns false only if `max_retries` consecutive attempts collided with the
  /// writer (out is then unchanged).
  bool load(T& out, int max_retries = 64) const noexcept {
    for (int attempt = 0; attempt < max_retries; ++attempt) {
      const uint32_t index = published_.load(std::memory_order_acquire);
      const Slot& s = slots_[index];
      uint64_t before = s.seq.load(std::memory_order_acquire);
      if (before & 1u) continue;
      uint64_t words[kWords];
      // Acquire loads: the second sequence read cannot move before any word read.
      for (size_t i = 0; i < kWords; ++i) words[i] = s.data[i].load(std::memory_order_acquire);
      if (s.seq.load(std::memory_order_relaxed) != before) continue;
      // The slot must still be the published one: with a stale index the copy could be a
      // newer value than the one published, and a later read could then go back in time.
      if (published_.load(std::memory_order_acquire) != index) continue;
      std::memcpy(&out, words, sizeof(T));
      return true;
    }
    return false;
  }

  /// Any thread: parts of one stored value. `fn(part)` may call part(offset, size, out) any
  /// number of times; each copies `size` bytes (at most kMaxPart) at byte `offset` of the value.
  /// What fn copied is from one stored value when this returns true; fn runs again after a
  /// collision with the writer, so it must only copy (what it copied on a failed attempt may be
  /// torn). False after `max_retries` collisions.
  static constexpr size_t kMaxPart = 64;
  template <typename Fn>
  bool load_parts(Fn&& fn, int max_retries = 64) const noexcept {
    for (int attempt = 0; attempt < max_retries; ++attempt) {
      const uint32_t index = published_.load(std::memory_order_acquire);
      const Slot& s = slots_[index];
      uint64_t before = s.seq.load(std::memory_order_acquire);
      if (before & 1u) continue;
      auto part = [&s](size_t offset, size_t size, void* out) {
        uint64_t words[kMaxPart / sizeof(uint64_t) + 1] = {};
        const size_t first = offset / sizeof(uint64_t);
        const size_t last = (offset + size - 1) / sizeof(uint64_t);
        for (size_t i = first; i <= last && i < kWords; ++i) {
          words[i - first] = s.data[i].load(std::memory_order_acquire);
        }
        std::memcpy(out, reinterpret_cast<const char*>(words) + offset % sizeof(uint64_t), size);
      };
      fn(part);
      if (s.seq.load(std::memory_order_relaxed) != before) continue;
      if (published_.load(std::memory_order_acquire) != index) continue;
      return true;
    }
    return false;
  }

 private:
  struct Slot {
    std::atomic<uint64_t> seq{0};
    std::atomic<uint64_t> data[kWords];
  };
  Slot slots_[2];
  std::atomic<uint32_t> published_{0};
};

}  // namespace steadyhand
