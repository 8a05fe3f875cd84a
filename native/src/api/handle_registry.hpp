// The process-wide registry of live handles: every sh_tracker, sh_filter and sh_cube_task handed
// out by sh_*_create is in it until its sh_*_destroy. The shims ask it before they touch a handle,
// so a NULL, never-created or destroyed handle is rejected without reading the memory it points to
// (the magic word in the object stays as a second line, against corruption).
//
// An open-addressing table of kSlots atomic words (linear probing, keyed by a hash of the
// pointer, tombstones for removed entries). Lookups are lock-free and wait-free (bounded by
// kSlots probes, in practice one or two: the table is at most half full); inserts and removes
// take a mutex. A word holds the pointer with the handle's kind in its low bits, so a filter
// handle passed as a tracker is not found either.
//
// The registry cannot tell a destroyed handle from a new one that the allocator placed at the
// same address, and a call racing with the destroy of its handle on another thread remains
// undefined behaviour (documented in steadyhand.h and docs/threading.md).
#pragma once

#include <cstddef>
#include <cstdint>

namespace steadyhand::api {

enum class HandleKind : uintptr_t { kTracker = 2, kFilter = 4, kRecording = 6, kCubeTask = 7 };

class HandleRegistry {
 public:
  /// Live trackers, filters and cube tasks together; sh_*_create beyond it fails with
  /// SH_ERROR_LIMIT.
  static constexpr size_t kCapacity = 4096;
  /// Table size: a power of two, twice the capacity (load factor at most 1/2).
  static constexpr size_t kSlots = 2 * kCapacity;

  /// Adds a handle. False if kCapacity handles are live (nothing changes).
  static bool insert(const void* handle, HandleKind kind) noexcept;
  /// Removes a handle. False if it was not live (nothing changes).
  static bool remove(const void* handle, HandleKind kind) noexcept;
  /// Lock-free: whether the handle is live. Never dereferences it.
  static bool contains(const void* handle, HandleKind kind) noexcept;
};

}  // namespace steadyhand::api
