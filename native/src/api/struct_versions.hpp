// The struct_size rules of the C ABI (steadyhand.h, docs/abi.md "Growing a struct"): each
// growable boundary struct has a minimum size — its first released layout, which never
// changes — and the current size, sizeof as this library was compiled. A caller's struct_size
// anywhere from the minimum up is accepted: an input struct is read for that many bytes with
// the rest taken as the defaults, an output struct is written for at most that many bytes.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>

#include "base/error.hpp"
#include "steadyhand/steadyhand.h"

namespace steadyhand::api {

/// kMin: the struct's size in its first released layout (0.2). Appending a field grows
/// sizeof, never kMin.
template <typename T>
struct StructVersion;
#define SH_STRUCT_VERSION(T, min_size)                                                 \
  template <>                                                                          \
  struct StructVersion<T> {                                                            \
    static constexpr uint32_t kMin = (min_size);                                       \
    static_assert(sizeof(T) >= kMin, #T " is smaller than its first released layout"); \
  }
SH_STRUCT_VERSION(sh_tracker_desc, 40);
SH_STRUCT_VERSION(sh_channel_info, 120);
SH_STRUCT_VERSION(sh_channel_state, 184);
SH_STRUCT_VERSION(sh_source_status, 736);
SH_STRUCT_VERSION(sh_filter_params, 96);
SH_STRUCT_VERSION(sh_filter_state, 128);
SH_STRUCT_VERSION(sh_recording_status, 568);
SH_STRUCT_VERSION(sh_channel_statistics, 280);
SH_STRUCT_VERSION(sh_output_status, 600);
SH_STRUCT_VERSION(sh_recording_info, 64);
SH_STRUCT_VERSION(sh_cube_task_desc, 88);
SH_STRUCT_VERSION(sh_cube_task_state, 272);
SH_STRUCT_VERSION(sh_cube_trial, 72);
SH_STRUCT_VERSION(sh_cube_summary, 248);
SH_STRUCT_VERSION(sh_serial_port_info, 464);
#undef SH_STRUCT_VERSION

template <typename T>
constexpr uint32_t min_struct_size() {
  return StructVersion<T>::kMin;
}

/// Throws Error(SH_ERROR_STRUCT_SIZE) naming `what` unless size is at least T's minimum.
template <typename T>
void check_size_value(uint32_t size, const char* what) {
  if (size < min_struct_size<T>()) {
    throw Error(SH_ERROR_STRUCT_SIZE,
                std::string(what) + "->struct_size is " + std::to_string(size) +
                    ", expected at least " + std::to_string(min_struct_size<T>()) +
                    " (this library's size is " + std::to_string(sizeof(T)) + ")");
  }
}

/// Throws Error(SH_ERROR_STRUCT_SIZE) unless the caller's struct_size is at least the minimum
/// (checked before any work, so a bad call has no effect).
template <typename T>
void check_struct_size(const T& s, const char* what) {
  check_size_value<T>(s.struct_size, what);
}

/// Copies a versioned input struct: its first min(struct_size, sizeof) bytes over `defaults`
/// (a shorter, older caller's missing tail is the defaults; a longer, newer caller's unknown
/// tail is ignored). The copy's struct_size is this library's sizeof. The caller's struct is
/// read only as far as its struct_size says.
template <typename T>
T read_versioned(const T* in, const char* what, const T& defaults) {
  if (!in) throw Error(SH_ERROR_INVALID_ARGUMENT, std::string(what) + " is NULL");
  uint32_t size = in->struct_size;
  check_size_value<T>(size, what);
  T out = defaults;
  std::memcpy(static_cast<void*>(&out), in, size < sizeof(T) ? size : sizeof(T));
  out.struct_size = sizeof(T);
  return out;
}

/// Writes a versioned output struct into the caller's: at most its struct_size bytes (a
/// newer caller's tail is left as it was), then struct_size = the bytes written.
template <typename T>
void write_versioned(T* out, const T& value, const char* what) {
  if (!out) throw Error(SH_ERROR_INVALID_ARGUMENT, std::string(what) + " is NULL");
  uint32_t size = out->struct_size;
  check_size_value<T>(size, what);
  uint32_t n = size < sizeof(T) ? size : static_cast<uint32_t>(sizeof(T));
  std::memcpy(static_cast<void*>(out), &value, n);
  out->struct_size = n;
}

/// Fills a caller's struct of `size` bytes with the first min(size, sizeof) bytes of the
/// defaults (the *_init functions). Throws SH_ERROR_STRUCT_SIZE below the minimum.
template <typename T>
void init_versioned(T* out, uint32_t size, const T& defaults, const char* what) {
  if (!out) throw Error(SH_ERROR_INVALID_ARGUMENT, std::string(what) + " is NULL");
  check_size_value<T>(size, what);
  uint32_t n = size < sizeof(T) ? size : static_cast<uint32_t>(sizeof(T));
  std::memcpy(static_cast<void*>(out), &defaults, n);
  out->struct_size = n;
}

}  // namespace steadyhand::api
