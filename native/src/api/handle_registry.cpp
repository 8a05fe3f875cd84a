#include "api/handle_registry.hpp"

#include <atomic>
#include <mutex>

#include "steadyhand/steadyhand.h"

namespace steadyhand::api {
namespace {

// A slot is empty (never used since the last clean-up), a tombstone (its handle was removed;
// probes continue past it), or a live handle: the pointer with its HandleKind in the low bits
// (handles are at least 8-byte aligned, so kind bits and the tombstone never collide).
constexpr uintptr_t kEmpty = 0;
constexpr uintptr_t kTombstone = 1;
constexpr uintptr_t kKindBits = 7;
constexpr size_t kMask = HandleRegistry::kSlots - 1;

constexpr int log2_of(size_t n) { return n <= 1 ? 0 : 1 + log2_of(n / 2); }
constexpr int kBits = log2_of(HandleRegistry::kSlots);

static_assert((HandleRegistry::kSlots & kMask) == 0, "kSlots must be a power of two");
static_assert(HandleRegistry::kCapacity < HandleRegistry::kSlots,
              "the table needs a free slot to end every probe");
static_assert(HandleRegistry::kCapacity == SH_MAX_HANDLES, "the header documents the capacity");
static_assert(std::atomic<uintptr_t>::is_always_lock_free, "slots must be lock-free");

struct Table {
  std::mutex mu;          // writers only
  size_t live = 0;        // under mu
  size_t tombstones = 0;  // under mu
  std::atomic<uintptr_t> slots[HandleRegistry::kSlots] = {};
};

// Static storage, constant-initialised (every slot kEmpty before any code runs), never
// destroyed before other static objects: usable from any constructor or destructor.
Table g_table;

uintptr_t key_of(const void* handle, HandleKind kind) {
  return reinterpret_cast<uintptr_t>(handle) | static_cast<uintptr_t>(kind);
}

/// Fibonacci hashing of the pointer without its (always zero) alignment bits.
size_t home_of(uintptr_t key) {
  uint64_t h = static_cast<uint64_t>(key >> 4) * 0x9E3779B97F4A7C15ull;
  return static_cast<size_t>(h >> (64 - kBits));
}

bool valid_pointer(const void* handle) {
  return handle && (reinterpret_cast<uintptr_t>(handle) & kKindBits) == 0;
}

}  // namespace

bool HandleRegistry::insert(const void* handle, HandleKind kind) noexcept {
  if (!valid_pointer(handle)) return false;
  const uintptr_t key = key_of(handle, kind);
  std::lock_guard<std::mutex> lock(g_table.mu);
  if (g_table.live >= kCapacity) return false;
  // The first free slot (empty or tombstone) on the probe path takes it. A live handle is
  // never inserted twice (its memory is not handed out again while it lives).
  size_t i = home_of(key);
  for (;;) {
    uintptr_t v = g_table.slots[i].load(std::memory_order_relaxed);
    if (v == kEmpty || v == kTombstone) {
      if (v == kTombstone) --g_table.tombstones;
      g_table.slots[i].store(key, std::memory_order_release);
      ++g_table.live;
      return true;
    }
    i = (i + 1) & kMask;
  }
}

bool HandleRegistry::remove(const void* handle, HandleKind kind) noexcept {
  if (!valid_pointer(handle)) return false;
  const uintptr_t key = key_of(handle, kind);
  std::lock_guard<std::mutex> lock(g_table.mu);
  size_t i = home_of(key);
  for (size_t n = 0; n < kSlots; ++n, i = (i + 1) & kMask) {
    uintptr_t v = g_table.slots[i].load(std::memory_order_relaxed);
    if (v == kEmpty) return false;
    if (v != key) continue;
    g_table.slots[i].store(kTombstone, std::memory_order_release);
    --g_table.live;
    ++g_table.tombstones;
    // Tombstones that end a cluster (the next slot is empty) become empty again, walking
    // back. No live handle lies beyond an empty slot on its probe path (it was placed at the
    // first free slot, and slots before it only turn empty once their successor is), so a
    // concurrent lookup that now stops earlier still finds every live handle.
    size_t j = i;
    while (g_table.slots[j].load(std::memory_order_relaxed) == kTombstone &&
           g_table.slots[(j + 1) & kMask].load(std::memory_order_relaxed) == kEmpty) {
      g_table.slots[j].store(kEmpty, std::memory_order_release);
      --g_table.tombstones;
      j = (j - 1) & kMask;
    }
    return true;
  }
  return false;
}

bool HandleRegistry::contains(const void* handle, HandleKind kind) noexcept {
  if (!valid_pointer(handle)) return false;
  const uintptr_t key = key_of(handle, kind);
  size_t i = home_of(key);
  for (size_t n = 0; n < kSlots; ++n, i = (i + 1) & kMask) {
    uintptr_t v = g_table.slots[i].load(std::memory_order_acquire);
    if (v == key) return true;
    if (v == kEmpty) return false;
  }
  return false;
}

}  // namespace steadyhand::api
