// Helpers of the API misuse tests (test_misuse_*.cpp): every bad call returns the result its
// documentation (steadyhand.h, @errors) names, with a message saying what was wrong, and
// nothing crashes or reads freed memory (the api tests also run under ASan+UBSan and TSan).
// Every case is logged to the robustness ledger (common/robustness_log.hpp).
#pragma once

#include <pthread.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "common/api_helpers.hpp"
#include "common/robustness_log.hpp"
#include "common/run_process.hpp"

namespace steadyhand::testing::misuse {

/// An enum argument with any 32-bit value, as a C caller or a binding can pass it.
template <typename E>
E bad(int64_t v) {
  return static_cast<E>(static_cast<int32_t>(v));
}

/// The bits of an enum field that may hold garbage (read as the enum, it would be undefined).
template <typename E>
inline uint32_t raw32(const E& e) {
  uint32_t v;
  std::memcpy(&v, &e, sizeof(v));
  return v;
}

/// The number a message prints for an out-of-range enum value.
inline std::string num(int64_t v) { return std::to_string(static_cast<int32_t>(v)); }

inline constexpr int64_t kBadHands[] = {-1, INT32_MIN, SH_HAND_COUNT, 3, SH_HAND_MAX_ENUM};
inline constexpr int64_t kBadSegments[] = {SH_SEGMENT_NONE, -2, INT32_MIN, SH_SEGMENT_COUNT,
                                           SH_SEGMENT_MAX_ENUM};

/// A running tracker with one sim glove whose palm has a valid pose.
inline sh_tracker* running_glove(sh_source_id* src, const char* uri = "sim:?rate_hz=200") {
  sh_tracker* t = make_tracker();
  EXPECT_EQ(sh_tracker_add_source(t, uri, src), SH_OK) << sh_get_last_error_message();
  EXPECT_EQ(sh_tracker_start(t), SH_OK);
  EXPECT_TRUE(wait_until([&] {
    sh_pose p;
    return sh_tracker_get_segment_pose(t, SH_HAND_RIGHT, SH_SEGMENT_PALM, &p) == SH_OK &&
           (p.flags & SH_POSE_ORIENTATION_VALID);
  }));
  return t;
}

inline sh_filter_params default_filter_params() {
  sh_filter_params p;
  EXPECT_EQ(sh_filter_params_init(&p), SH_OK);
  return p;
}

/// struct_size values below the layout's size: 0 (unless 0 means "current"), a few bytes, one
/// short.
inline std::vector<uint32_t> too_small(size_t size, bool zero = true) {
  std::vector<uint32_t> v = {4, 8, static_cast<uint32_t>(size - 1)};
  if (zero) v.insert(v.begin(), 0);
  return v;
}

inline std::vector<uint8_t> read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

inline uint32_t le32(const uint8_t* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

/// A recording walked by its framing (docs/recording.md: a 16-byte preamble, then records of
/// sync:u32 length:u32 type:u16 flags:u16 crc:u32 payload). The CRCs are checked by replay.
struct RecordingShape {
  bool preamble_ok = false;
  bool framing_ok = false;  ///< every record well framed and the file ends after the last
  size_t records = 0;
  uint16_t last_type = 0;
  std::string last_payload;
};

inline RecordingShape shape_of(const std::vector<uint8_t>& b) {
  RecordingShape s;
  static const uint8_t kMagic[8] = {'S', 'H', 'R', 'E', 'C', '\r', '\n', 0x1A};
  s.preamble_ok = b.size() >= 16 && std::memcmp(b.data(), kMagic, 8) == 0;
  if (!s.preamble_ok) return s;
  size_t pos = 16;
  while (pos + 16 <= b.size()) {
    if (le32(&b[pos]) != 0x43455253u) return s;
    uint32_t length = le32(&b[pos + 4]);
    if (pos + 16 + length > b.size()) return s;
    s.last_type = static_cast<uint16_t>(b[pos + 8] | b[pos + 9] << 8);
    s.last_payload.assign(b.begin() + static_cast<long>(pos + 16),
                          b.begin() + static_cast<long>(pos + 16 + length));
    ++s.records;
    pos += 16 + length;
  }
  s.framing_ok = pos == b.size();
  return s;
}

/// A number member of a flat JSON object ("samples":123), -1 if absent.
inline int64_t json_number(const std::string& json, const std::string& key) {
  size_t at = json.find("\"" + key + "\":");
  if (at == std::string::npos) return -1;
  return std::stoll(json.substr(at + key.size() + 3));
}

inline std::string thread_name() {
  char name[32] = {};
  pthread_getname_np(pthread_self(), name, sizeof(name));
  return name;
}

}  // namespace steadyhand::testing::misuse
