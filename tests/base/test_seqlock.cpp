// The pose store's cell: many readers, one writer, no torn values (run under TSan in CI).
#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "base/seqlock.hpp"

using steadyhand::LatestValue;

namespace {
struct Stamped {
  uint64_t words[24];  // 192 bytes: every word carries the same stamp
};
}  // namespace

TEST(LatestValue, ReadersNeverSeeATornValue) {
  LatestValue<Stamped> cell;
  std::atomic<bool> done{false};
  std::atomic<uint64_t> torn{0}, reads{0}, fresh{0};
  std::atomic<uint64_t> fresh_per_reader[3] = {};
  std::vector<std::thread> readers;
  for (int r = 0; r < 3; ++r) {
    readers.emplace_back([&, r] {
      uint64_t last = 0;
      while (!done.load(std::memory_order_relaxed)) {
        Stamped s;
        if (!cell.load(s)) continue;
        reads.fetch_add(1, std::memory_order_relaxed);
        for (uint64_t w : s.words) {
          if (w != s.words[0]) {
            torn.fetch_add(1);
            std::printf("torn: word %llu vs first %llu\n", (unsigned long long)w,
                        (unsigned long long)s.words[0]);
          }
        }
        if (s.words[0] < last) {
          torn.fetch_add(1);  // never goes back in time
          std::printf("backwards: %llu after %llu\n", (unsigned long long)s.words[0],
                      (unsigned long long)last);
        }
        if (s.words[0] != last) {
          fresh.fetch_add(1);
          fresh_per_reader[r].fetch_add(1, std::memory_order_relaxed);
        }
        last = s.words[0];
      }
    });
  }
  // Write until every reader has seen plenty of fresh values (or 20 s pass): on a loaded
  // machine the readers may start late.
  uint64_t writes = 0;
  auto start = std::chrono::steady_clock::now();
  auto enough = [&] {
    for (auto& f : fresh_per_reader) {
      if (f.load(std::memory_order_relaxed) < 100) return false;
    }
    return writes >= 200000;
  };
  while (!enough() && std::chrono::steady_clock::now() - start < std::chrono::seconds(20)) {
    Stamped s;
    ++writes;
    for (auto& w : s.words) w = writes;
    cell.store(s);
    if (writes % 1024 == 0) std::this_thread::yield();
  }
  const uint64_t kWrites = writes;
  done = true;
  for (auto& t : readers) t.join();
  std::printf("reads %llu, fresh values seen %llu, torn %llu\n",
              static_cast<unsigned long long>(reads.load()),
              static_cast<unsigned long long>(fresh.load()),
              static_cast<unsigned long long>(torn.load()));
  EXPECT_EQ(torn.load(), 0u);
  for (auto& f : fresh_per_reader) EXPECT_GE(f.load(), 100u);  // each reader saw fresh values
  Stamped last;
  ASSERT_TRUE(cell.load(last));
  EXPECT_EQ(last.words[0], kWrites);
}
