// Shared machinery of the C shims: the handle wrappers, the per-thread error message, and
// `guard`, which runs a body and turns every exception into an sh_result.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <new>
#include <string>
#include <vector>

#include "api/handle_registry.hpp"
#include "api/struct_versions.hpp"
#include "base/error.hpp"
#include "base/names.hpp"
#include "base/raw_enum.hpp"
#include "core/tracker.hpp"
#include "filter/filter_params_map.hpp"
#include "filter/orientation_filter.hpp"
#include "output/output_set.hpp"
#include "record/recording_tap.hpp"
#include "steadyhand/steadyhand.h"

/// A tracker, its recording (a tap attached for the tracker's lifetime) and its pose outputs.
/// The recording is closed after every source has stopped (so every sample pushed is in it)
/// and before the tracker it reports errors to is gone; the outputs, which read the tracker,
/// stop first (members are destroyed in reverse order).
struct sh_tracker {
  static constexpr uint64_t kMagic = 0x5348545241434B52ull;  // "SHTRACKR"
  uint64_t magic = kMagic;
  steadyhand::Tracker impl;
  steadyhand::record::RecordingTap recording;
  steadyhand::output::OutputSet outputs;
  explicit sh_tracker(const sh_tracker_desc& d);
  ~sh_tracker();
  sh_tracker(const sh_tracker&) = delete;
  sh_tracker& operator=(const sh_tracker&) = delete;
};

struct sh_filter {
  static constexpr uint64_t kMagic = 0x534846494C544552ull;  // "SHFILTER"
  uint64_t magic = kMagic;
  sh_filter_params abi;  ///< as the caller set them (sh_filter_get_params)
  steadyhand::OrientationFilter impl;
  explicit sh_filter(const sh_filter_params& p)
      : abi(p), impl(steadyhand::filter_params_from_abi(p)) {
    abi.struct_size = sizeof(sh_filter_params);
  }
};

// The registry keeps a handle's kind in the pointer's three low bits.
static_assert(alignof(sh_tracker) >= 8 && alignof(sh_filter) >= 8, "handles must be 8-aligned");

namespace steadyhand::api {

/// Records the message for this thread and returns the code.
sh_result fail(sh_result code, const std::string& message);
const char* last_error_message();

template <typename F>
sh_result guard(F&& body) noexcept {
  try {
    // A success leaves the last failure's message (steadyhand.h: valid until the next failure).
    return body();
  } catch (const Error& e) {
    return fail(e.code(), e.what());
  } catch (const std::bad_alloc&) {
    return fail(SH_ERROR_OUT_OF_MEMORY, "out of memory");
  } catch (const std::exception& e) {
    return fail(SH_ERROR_INTERNAL, std::string("internal error: ") + e.what());
  } catch (...) {
    return fail(SH_ERROR_INTERNAL, "internal error: unknown exception");
  }
}

/// Throws Error(SH_ERROR_INVALID_HANDLE) unless t is a live tracker: not NULL, in the handle
/// registry (checked without touching *t), and with the tracker magic.
steadyhand::Tracker& tracker_of(sh_tracker* t);
const steadyhand::Tracker& tracker_of(const sh_tracker* t);
steadyhand::OrientationFilter& filter_of(sh_filter* f);
const steadyhand::OrientationFilter& filter_of(const sh_filter* f);

/// Throws Error(SH_ERROR_INVALID_ARGUMENT) naming `what` if p is NULL.
template <typename T>
void require(const T* p, const char* what) {
  if (!p) throw Error(SH_ERROR_INVALID_ARGUMENT, std::string(what) + " is NULL");
}

/// Writes a list of growable structs with the two-call idiom and the caller's stride
/// (sh_tracker_enumerate_channels' rules): the stride is out[0].struct_size (0: this
/// library's sizeof), which every other entry repeats or leaves 0; checked before anything is
/// written. `name` is the out parameter's name, `items` the list's noun, for the messages.
/// Throws Error as sh_tracker_enumerate_channels documents.
template <typename T>
void write_array(const std::vector<T>& list, uint32_t capacity, uint32_t* out_count, T* out,
                 const char* name, const char* items) {
  require(out_count, "out_count");
  if (capacity > 0) require(out, name);
  const size_t n = std::min<size_t>(capacity, list.size());
  const std::string nm(name);
  uint32_t stride =
      n > 0 && out[0].struct_size != 0 ? out[0].struct_size : static_cast<uint32_t>(sizeof(T));
  check_size_value<T>(stride, (nm + "[0]").c_str());
  if (stride % alignof(T) != 0) {
    throw Error(SH_ERROR_STRUCT_SIZE, nm + "[0]->struct_size " + std::to_string(stride) +
                                          " is not a multiple of " + std::to_string(alignof(T)));
  }
  auto* base = reinterpret_cast<unsigned char*>(out);
  auto entry = [&](size_t i) { return reinterpret_cast<T*>(base + i * size_t{stride}); };
  for (size_t i = 1; i < n; ++i) {
    const uint32_t s = entry(i)->struct_size;
    if (s != 0 && s != stride) {
      throw Error(SH_ERROR_STRUCT_SIZE, nm + "[" + std::to_string(i) + "]->struct_size is " +
                                            std::to_string(s) + ", expected " +
                                            std::to_string(stride) + " like " + nm + "[0] (or 0)");
    }
  }
  *out_count = static_cast<uint32_t>(list.size());
  for (size_t i = 0; i < n; ++i) {
    entry(i)->struct_size = stride;
    write_versioned(entry(i), list[i], (nm + "[i]").c_str());
  }
  if (capacity < list.size()) {
    throw Error(SH_ERROR_SIZE_INSUFFICIENT, "capacity " + std::to_string(capacity) + " < " +
                                                std::to_string(list.size()) + " " + items);
  }
}

/// write_array for channel lists (sh_tracker_enumerate_channels, sh_recording_*).
void write_channel_infos(const std::vector<sh_channel_info>& list, uint32_t capacity,
                         uint32_t* out_count, sh_channel_info* out);

/// Whether the handle is live (registry and magic), without throwing.
bool is_live(const sh_tracker* t) noexcept;
bool is_live(const sh_filter* f) noexcept;

using steadyhand::check_hand;  // base/names.hpp
using steadyhand::check_segment;

}  // namespace steadyhand::api
