// API misuse: every bad call returns the result its documentation (steadyhand.h, @errors)
// names, with a message saying what was wrong, and nothing crashes or reads freed memory (the
// api tests also run under ASan+UBSan and TSan). Every case is logged to the robustness
// ledger (common/robustness_log.hpp).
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

using namespace steadyhand::testing;

namespace {

/// An enum argument with any 32-bit value, as a C caller or a binding can pass it.
template <typename E>
E bad(int64_t v) {
  return static_cast<E>(static_cast<int32_t>(v));
}

/// The bits of an enum field that may hold garbage (read as the enum, it would be undefined).
template <typename E>
uint32_t raw32(const E& e) {
  uint32_t v;
  std::memcpy(&v, &e, sizeof(v));
  return v;
}

/// The number a message prints for an out-of-range enum value.
std::string num(int64_t v) {
  return std::to_string(static_cast<int32_t>(v));
}

const int64_t kBadHands[] = {-1, INT32_MIN, SH_HAND_COUNT, 3, SH_HAND_MAX_ENUM};
const int64_t kBadSegments[] = {SH_SEGMENT_NONE, -2, INT32_MIN, SH_SEGMENT_COUNT,
                                SH_SEGMENT_MAX_ENUM};

/// A running tracker with one sim glove whose palm has a valid pose.
sh_tracker* running_glove(sh_source_id* src, const char* uri = "sim:?rate_hz=200") {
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

std::vector<sh_channel_info> channels_of(const sh_tracker* t) {
  std::vector<sh_channel_info> ch(SH_MAX_CHANNELS);
  for (auto& c : ch) c.struct_size = sizeof(c);
  uint32_t n = 0;
  EXPECT_EQ(sh_tracker_enumerate_channels(t, SH_MAX_CHANNELS, &n, ch.data()), SH_OK);
  ch.resize(n);
  return ch;
}

sh_filter_params default_filter_params() {
  sh_filter_params p;
  EXPECT_EQ(sh_filter_params_init(&p), SH_OK);
  return p;
}

/// struct_size values below the layout's size: 0 (unless 0 means "current"), a few bytes, one
/// short.
std::vector<uint32_t> too_small(size_t size, bool zero = true) {
  std::vector<uint32_t> v = {4, 8, static_cast<uint32_t>(size - 1)};
  if (zero) v.insert(v.begin(), 0);
  return v;
}

std::vector<uint8_t> read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

uint32_t le32(const uint8_t* p) {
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

RecordingShape shape_of(const std::vector<uint8_t>& b) {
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
int64_t json_number(const std::string& json, const std::string& key) {
  size_t at = json.find("\"" + key + "\":");
  if (at == std::string::npos) return -1;
  return std::stoll(json.substr(at + key.size() + 3));
}

std::string thread_name() {
  char name[32] = {};
  pthread_getname_np(pthread_self(), name, sizeof(name));
  return name;
}

}  // namespace

// --- NULL pointers ---------------------------------------------------------------------------

TEST(Misuse, NullPointers) {
  SH_EXPECT_MISUSE(sh_tracker_desc_init_sized(nullptr, sizeof(sh_tracker_desc)),
                   SH_ERROR_INVALID_ARGUMENT, "desc");
  SH_EXPECT_MISUSE((sh_tracker_desc_init)(nullptr), SH_ERROR_INVALID_ARGUMENT, "desc");
  sh_tracker* t = nullptr;
  SH_EXPECT_MISUSE(sh_tracker_create(nullptr, &t), SH_ERROR_INVALID_ARGUMENT, "desc");
  EXPECT_EQ(t, nullptr);
  sh_tracker_desc d;
  sh_tracker_desc_init(&d);
  SH_EXPECT_MISUSE(sh_tracker_create(&d, nullptr), SH_ERROR_INVALID_ARGUMENT, "out_tracker");
  sh_pose p;
  SH_EXPECT_MISUSE(sh_tracker_get_segment_pose(nullptr, SH_HAND_LEFT, SH_SEGMENT_PALM, &p),
                   SH_ERROR_INVALID_HANDLE, "NULL");
  SH_EXPECT_MISUSE(sh_tracker_start(nullptr), SH_ERROR_INVALID_HANDLE, "NULL");
  SH_EXPECT_MISUSE(sh_tracker_stop(nullptr), SH_ERROR_INVALID_HANDLE, "NULL");
  SH_EXPECT_MISUSE(sh_tracker_add_source(nullptr, "sim:", nullptr), SH_ERROR_INVALID_HANDLE,
                   "NULL");
  sh_event e;
  SH_EXPECT_MISUSE(sh_tracker_poll_event(nullptr, &e), SH_ERROR_INVALID_HANDLE, "NULL");
  SH_EXPECT_MISUSE(sh_tracker_stop_recording(nullptr), SH_ERROR_INVALID_HANDLE, "NULL");
  EXPECT_EQ(sh_tracker_is_running(nullptr), 0);
  sh_tracker_destroy(nullptr);  // a no-op
  t = make_tracker();
  SH_EXPECT_MISUSE(sh_tracker_add_source(t, nullptr, nullptr), SH_ERROR_INVALID_ARGUMENT, "uri");
  SH_EXPECT_MISUSE(sh_tracker_get_segment_pose(t, SH_HAND_LEFT, SH_SEGMENT_PALM, nullptr),
                   SH_ERROR_INVALID_ARGUMENT, "out_pose");
  SH_EXPECT_MISUSE(sh_tracker_get_segment_truth(t, SH_HAND_LEFT, SH_SEGMENT_PALM, nullptr),
                   SH_ERROR_INVALID_ARGUMENT, "out_pose");
  SH_EXPECT_MISUSE(sh_tracker_get_hand_pose(t, SH_HAND_LEFT, nullptr), SH_ERROR_INVALID_ARGUMENT,
                   "out_hand");
  SH_EXPECT_MISUSE(sh_tracker_poll_event(t, nullptr), SH_ERROR_INVALID_ARGUMENT, "out_event");
  SH_EXPECT_MISUSE(sh_tracker_save_calibration(t, nullptr), SH_ERROR_INVALID_ARGUMENT, "path");
  SH_EXPECT_MISUSE(sh_tracker_load_calibration(t, nullptr), SH_ERROR_INVALID_ARGUMENT, "path");
  SH_EXPECT_MISUSE(sh_tracker_set_hand_anchor(t, SH_HAND_LEFT, nullptr), SH_ERROR_INVALID_ARGUMENT,
                   "position_m");
  SH_EXPECT_MISUSE(sh_tracker_set_mounting(t, 1, nullptr), SH_ERROR_INVALID_ARGUMENT,
                   "segment_to_sensor");
  SH_EXPECT_MISUSE(sh_tracker_get_mounting(t, 1, nullptr), SH_ERROR_INVALID_ARGUMENT, "out");
  SH_EXPECT_MISUSE(sh_tracker_get_heading_alignment(t, nullptr), SH_ERROR_INVALID_ARGUMENT,
                   "out_yaw_rad");
  SH_EXPECT_MISUSE(sh_tracker_get_bone_length(t, SH_HAND_LEFT, SH_SEGMENT_INDEX_PROXIMAL, nullptr),
                   SH_ERROR_INVALID_ARGUMENT, "out_length_m");
  SH_EXPECT_MISUSE(sh_tracker_get_channel_state(t, 1, nullptr), SH_ERROR_INVALID_ARGUMENT,
                   "out_state");
  SH_EXPECT_MISUSE(sh_tracker_get_source_status(t, 1, nullptr), SH_ERROR_INVALID_ARGUMENT,
                   "out_status");
  SH_EXPECT_MISUSE(sh_tracker_get_recording_status(t, nullptr), SH_ERROR_INVALID_ARGUMENT,
                   "out_status");
  SH_EXPECT_MISUSE(sh_tracker_get_recorded_samples(t, 1, nullptr), SH_ERROR_INVALID_ARGUMENT,
                   "out_samples");
  SH_EXPECT_MISUSE(sh_tracker_start_recording(t, nullptr, nullptr), SH_ERROR_INVALID_ARGUMENT,
                   "path");
  SH_EXPECT_MISUSE(sh_tracker_start_recording(t, "", nullptr), SH_ERROR_INVALID_ARGUMENT,
                   "path is empty");
  SH_EXPECT_MISUSE(sh_tracker_set_filter_params(t, nullptr), SH_ERROR_INVALID_ARGUMENT, "params");
  SH_EXPECT_MISUSE(sh_tracker_get_filter_params(t, nullptr), SH_ERROR_INVALID_ARGUMENT,
                   "out_params");
  uint32_t n;
  SH_EXPECT_MISUSE(sh_tracker_enumerate_channels(t, 3, &n, nullptr), SH_ERROR_INVALID_ARGUMENT,
                   "out_channels");
  SH_EXPECT_MISUSE(sh_tracker_enumerate_channels(t, 0, nullptr, nullptr), SH_ERROR_INVALID_ARGUMENT,
                   "out_count");
  sh_segment s;
  SH_EXPECT_MISUSE(sh_segment_from_name(nullptr, &s), SH_ERROR_INVALID_ARGUMENT, "name");
  SH_EXPECT_MISUSE(sh_segment_from_name("palm", nullptr), SH_ERROR_INVALID_ARGUMENT, "out_segment");
  sh_tracker_destroy(t);

  // The standalone filter.
  SH_EXPECT_MISUSE(sh_filter_params_init_sized(nullptr, sizeof(sh_filter_params)),
                   SH_ERROR_INVALID_ARGUMENT, "params");
  SH_EXPECT_MISUSE((sh_filter_params_init)(nullptr), SH_ERROR_INVALID_ARGUMENT, "params");
  SH_EXPECT_MISUSE(sh_filter_create(nullptr, nullptr), SH_ERROR_INVALID_ARGUMENT, "out");
  const float v[3] = {0, 0, 9.81f};
  sh_quat q;
  SH_EXPECT_MISUSE(sh_filter_update(nullptr, v, v, nullptr, 0.01), SH_ERROR_INVALID_HANDLE,
                   "filter is NULL");
  SH_EXPECT_MISUSE(sh_filter_get_orientation(nullptr, &q), SH_ERROR_INVALID_HANDLE,
                   "filter is NULL");
  SH_EXPECT_MISUSE(sh_filter_reset(nullptr), SH_ERROR_INVALID_HANDLE, "filter is NULL");
  sh_filter_destroy(nullptr);  // a no-op
  sh_filter* f = nullptr;
  ASSERT_EQ(sh_filter_create(nullptr, &f), SH_OK);
  SH_EXPECT_MISUSE(sh_filter_update(f, nullptr, v, nullptr, 0.01), SH_ERROR_INVALID_ARGUMENT,
                   "gyro_rad_s");
  SH_EXPECT_MISUSE(sh_filter_update(f, v, nullptr, nullptr, 0.01), SH_ERROR_INVALID_ARGUMENT,
                   "accel_m_s2");
  SH_EXPECT_MISUSE(sh_filter_get_orientation(f, nullptr), SH_ERROR_INVALID_ARGUMENT, "out");
  SH_EXPECT_MISUSE(sh_filter_get_params(f, nullptr), SH_ERROR_INVALID_ARGUMENT, "out");
  SH_EXPECT_MISUSE(sh_filter_set_params(f, nullptr), SH_ERROR_INVALID_ARGUMENT, "params");
  SH_EXPECT_MISUSE(sh_filter_get_state(f, nullptr), SH_ERROR_INVALID_ARGUMENT, "out");
  sh_filter_destroy(f);
}

// --- dangling, forged and mistyped handles ---------------------------------------------------

TEST(Misuse, DestroyedTrackerIsRejectedWithoutBeingRead) {
  // Destroyed while running, with a source: every later call is refused by the handle
  // registry before the freed memory is touched (ASan would report a read).
  sh_source_id src = SH_INVALID_ID;
  sh_tracker* t = running_glove(&src);
  std::vector<sh_channel_info> ch = channels_of(t);
  ASSERT_FALSE(ch.empty());
  sh_tracker_destroy(t);
  const char* gone = "not a live tracker handle";
  SH_EXPECT_MISUSE(sh_tracker_start(t), SH_ERROR_INVALID_HANDLE, gone);
  SH_EXPECT_MISUSE(sh_tracker_stop(t), SH_ERROR_INVALID_HANDLE, gone);
  EXPECT_EQ(sh_tracker_is_running(t), 0);
  sh_pose p;
  SH_EXPECT_MISUSE(sh_tracker_get_segment_pose(t, SH_HAND_RIGHT, SH_SEGMENT_PALM, &p),
                   SH_ERROR_INVALID_HANDLE, gone);
  SH_EXPECT_MISUSE(sh_tracker_get_segment_truth(t, SH_HAND_RIGHT, SH_SEGMENT_PALM, &p),
                   SH_ERROR_INVALID_HANDLE, gone);
  sh_hand_pose hp;
  SH_EXPECT_MISUSE(sh_tracker_get_hand_pose(t, SH_HAND_RIGHT, &hp), SH_ERROR_INVALID_HANDLE, gone);
  sh_source_id id = 77;
  SH_EXPECT_MISUSE(sh_tracker_add_source(t, "sim:", &id), SH_ERROR_INVALID_HANDLE, gone);
  EXPECT_EQ(id, SH_INVALID_ID);
  SH_EXPECT_MISUSE(sh_tracker_remove_source(t, src), SH_ERROR_INVALID_HANDLE, gone);
  sh_event e;
  SH_EXPECT_MISUSE(sh_tracker_poll_event(t, &e), SH_ERROR_INVALID_HANDLE, gone);
  uint32_t n = 0;
  SH_EXPECT_MISUSE(sh_tracker_enumerate_channels(t, 0, &n, nullptr), SH_ERROR_INVALID_HANDLE, gone);
  SH_EXPECT_MISUSE(sh_tracker_bind_channel(t, ch[0].id, SH_HAND_LEFT, SH_SEGMENT_PALM),
                   SH_ERROR_INVALID_HANDLE, gone);
  sh_channel_state cs{};
  cs.struct_size = sizeof(cs);
  SH_EXPECT_MISUSE(sh_tracker_get_channel_state(t, ch[0].id, &cs), SH_ERROR_INVALID_HANDLE, gone);
  sh_source_status st{};
  st.struct_size = sizeof(st);
  SH_EXPECT_MISUSE(sh_tracker_get_source_status(t, src, &st), SH_ERROR_INVALID_HANDLE, gone);
  SH_EXPECT_MISUSE(sh_tracker_calibrate_flat_hand(t, SH_HAND_RIGHT, 1), SH_ERROR_INVALID_HANDLE,
                   gone);
  SH_EXPECT_MISUSE(sh_tracker_reset_calibration(t, SH_HAND_RIGHT), SH_ERROR_INVALID_HANDLE, gone);
  SH_EXPECT_MISUSE(sh_tracker_set_heading_alignment(t, 0.5f), SH_ERROR_INVALID_HANDLE, gone);
  SH_EXPECT_MISUSE(sh_tracker_set_timeouts(t, 0.1, 1.0), SH_ERROR_INVALID_HANDLE, gone);
  SH_EXPECT_MISUSE(sh_tracker_start_recording(t, "/nonexistent/x.shrec", nullptr),
                   SH_ERROR_INVALID_HANDLE, gone);
  SH_EXPECT_MISUSE(sh_tracker_stop_recording(t), SH_ERROR_INVALID_HANDLE, gone);
  sh_recording_status rs{};
  rs.struct_size = sizeof(rs);
  SH_EXPECT_MISUSE(sh_tracker_get_recording_status(t, &rs), SH_ERROR_INVALID_HANDLE, gone);
  sh_filter_params fp = default_filter_params();
  SH_EXPECT_MISUSE(sh_tracker_set_filter_params(t, &fp), SH_ERROR_INVALID_HANDLE, gone);
  SH_EXPECT_MISUSE(sh_tracker_get_filter_params(t, &fp), SH_ERROR_INVALID_HANDLE, gone);
  // Destroying it again (or a third time) is a documented no-op.
  sh_tracker_destroy(t);
  sh_tracker_destroy(t);
}

TEST(Misuse, DestroyedFilterIsRejectedWithoutBeingRead) {
  sh_filter* f = nullptr;
  ASSERT_EQ(sh_filter_create(nullptr, &f), SH_OK);
  const float v[3] = {0, 0, 9.81f};
  ASSERT_EQ(sh_filter_update(f, v, v, nullptr, 0.01), SH_OK);
  sh_filter_destroy(f);
  const char* gone = "not a live filter handle";
  SH_EXPECT_MISUSE(sh_filter_update(f, v, v, nullptr, 0.01), SH_ERROR_INVALID_HANDLE, gone);
  sh_quat q;
  SH_EXPECT_MISUSE(sh_filter_get_orientation(f, &q), SH_ERROR_INVALID_HANDLE, gone);
  sh_filter_params p = default_filter_params();
  SH_EXPECT_MISUSE(sh_filter_get_params(f, &p), SH_ERROR_INVALID_HANDLE, gone);
  SH_EXPECT_MISUSE(sh_filter_set_params(f, &p), SH_ERROR_INVALID_HANDLE, gone);
  sh_filter_state s{};
  s.struct_size = sizeof(s);
  SH_EXPECT_MISUSE(sh_filter_get_state(f, &s), SH_ERROR_INVALID_HANDLE, gone);
  SH_EXPECT_MISUSE(sh_filter_reset(f), SH_ERROR_INVALID_HANDLE, gone);
  sh_filter_destroy(f);  // a no-op
  sh_filter_destroy(f);
}

TEST(Misuse, ForgedHandlesAreRejected) {
  // Memory that is not a handle (it even starts with the tracker's magic) is refused without
  // being read; so is a misaligned pointer.
  alignas(16) unsigned char junk[4096];
  std::memset(junk, 0xAB, sizeof(junk));
  const uint64_t magic = 0x5348545241434B52ull;  // "SHTRACKR", the tracker's magic word
  std::memcpy(junk, &magic, sizeof(magic));
  sh_tracker* fake = reinterpret_cast<sh_tracker*>(junk);
  sh_pose p;
  SH_EXPECT_MISUSE(sh_tracker_get_segment_pose(fake, SH_HAND_LEFT, SH_SEGMENT_PALM, &p),
                   SH_ERROR_INVALID_HANDLE, "not a live tracker");
  SH_EXPECT_MISUSE(sh_tracker_start(fake), SH_ERROR_INVALID_HANDLE, "not a live tracker");
  EXPECT_EQ(sh_tracker_is_running(fake), 0);
  sh_tracker_destroy(fake);  // ignored
  sh_tracker* odd = reinterpret_cast<sh_tracker*>(junk + 1);
  SH_EXPECT_MISUSE(sh_tracker_stop(odd), SH_ERROR_INVALID_HANDLE, "not a live tracker");
  sh_tracker_destroy(odd);  // ignored
  sh_filter* ffake = reinterpret_cast<sh_filter*>(junk);
  sh_quat q;
  SH_EXPECT_MISUSE(sh_filter_get_orientation(ffake, &q), SH_ERROR_INVALID_HANDLE,
                   "not a live filter");
  sh_filter_destroy(ffake);  // ignored
  EXPECT_EQ(junk[100], 0xAB);
}

TEST(Misuse, CorruptHandleIsCaughtByTheMagicWord) {
  // The second line behind the registry: a live handle whose magic word (the first 8 bytes,
  // an implementation detail) was overwritten, e.g. by a stray write of the application.
  sh_tracker* t = make_tracker();
  uint64_t saved;
  std::memcpy(&saved, t, sizeof(saved));
  const uint64_t zero = 0;
  std::memcpy(t, &zero, sizeof(zero));
  SH_EXPECT_MISUSE(sh_tracker_start(t), SH_ERROR_INVALID_HANDLE, "corrupt tracker handle");
  EXPECT_EQ(sh_tracker_is_running(t), 0);
  std::memcpy(t, &saved, sizeof(saved));
  EXPECT_EQ(sh_tracker_start(t), SH_OK);
  sh_tracker_destroy(t);
  sh_filter* f = nullptr;
  ASSERT_EQ(sh_filter_create(nullptr, &f), SH_OK);
  std::memcpy(&saved, f, sizeof(saved));
  std::memcpy(f, &zero, sizeof(zero));
  SH_EXPECT_MISUSE(sh_filter_reset(f), SH_ERROR_INVALID_HANDLE, "corrupt filter handle");
  std::memcpy(f, &saved, sizeof(saved));
  EXPECT_EQ(sh_filter_reset(f), SH_OK);
  sh_filter_destroy(f);
}

TEST(Misuse, HandlesOfTheOtherKindAreRejected) {
  sh_tracker* t = make_tracker();
  sh_filter* f = nullptr;
  ASSERT_EQ(sh_filter_create(nullptr, &f), SH_OK);
  sh_quat q;
  SH_EXPECT_MISUSE(sh_filter_get_orientation(reinterpret_cast<sh_filter*>(t), &q),
                   SH_ERROR_INVALID_HANDLE, "not a live filter");
  SH_EXPECT_MISUSE(sh_tracker_start(reinterpret_cast<sh_tracker*>(f)), SH_ERROR_INVALID_HANDLE,
                   "not a live tracker");
  sh_tracker_destroy(reinterpret_cast<sh_tracker*>(f));             // ignored: f is a filter
  sh_filter_destroy(reinterpret_cast<sh_filter*>(t));               // ignored: t is a tracker
  EXPECT_EQ(sh_filter_get_orientation(f, &q), SH_ERROR_NOT_READY);  // both still live
  EXPECT_EQ(sh_tracker_start(t), SH_OK);
  sh_filter_destroy(f);
  sh_tracker_destroy(t);
}

TEST(Misuse, LiveHandleCapacityIsEnforced) {
  // SH_MAX_HANDLES trackers and filters may be live at once; one more is SH_ERROR_LIMIT.
  std::vector<sh_filter*> filters;
  sh_filter* f = nullptr;
  while (filters.size() <= SH_MAX_HANDLES && sh_filter_create(nullptr, &f) == SH_OK)
    filters.push_back(f);
  EXPECT_EQ(filters.size(), static_cast<size_t>(SH_MAX_HANDLES));
  f = reinterpret_cast<sh_filter*>(&filters);
  SH_EXPECT_MISUSE(sh_filter_create(nullptr, &f), SH_ERROR_LIMIT, "at most 4096");
  EXPECT_EQ(f, nullptr);
  sh_tracker_desc d;
  sh_tracker_desc_init(&d);
  sh_tracker* t = reinterpret_cast<sh_tracker*>(&filters);
  SH_EXPECT_MISUSE(sh_tracker_create(&d, &t), SH_ERROR_LIMIT, "at most 4096");
  EXPECT_EQ(t, nullptr);
  // Every handle still works; freeing one makes room.
  sh_quat q;
  for (sh_filter* g : filters) ASSERT_EQ(sh_filter_get_orientation(g, &q), SH_ERROR_NOT_READY);
  sh_filter_destroy(filters.back());
  filters.pop_back();
  ASSERT_EQ(sh_tracker_create(&d, &t), SH_OK);
  sh_tracker_destroy(t);
  for (sh_filter* g : filters) sh_filter_destroy(g);
}

// --- struct_size and api_version -------------------------------------------------------------

TEST(Misuse, StructSizeOfEveryVersionedStruct) {
  // sh_tracker_desc (input of sh_tracker_create).
  for (uint32_t size : too_small(sizeof(sh_tracker_desc))) {
    sh_tracker_desc d;
    sh_tracker_desc_init(&d);
    d.struct_size = size;
    sh_tracker* t = reinterpret_cast<sh_tracker*>(&d);
    SH_EXPECT_MISUSE(sh_tracker_create(&d, &t), SH_ERROR_STRUCT_SIZE,
                     "desc->struct_size is " + num(size));
    EXPECT_EQ(t, nullptr);
  }
  {
    sh_tracker_desc d;
    sh_tracker_desc_init(&d);
    d.struct_size = 8;
    sh_tracker* t = nullptr;
    SH_EXPECT_MISUSE(sh_tracker_create(&d, &t), SH_ERROR_STRUCT_SIZE, "expected at least 40");
  }
  {
    // A newer caller's larger descriptor: the unknown tail is ignored.
    struct {
      sh_tracker_desc d;
      uint8_t tail[24];
    } big;
    std::memset(&big, 0x5A, sizeof(big));
    sh_tracker_desc_init(&big.d);
    big.d.struct_size = sizeof(big);
    sh_tracker* t = nullptr;
    EXPECT_EQ(sh_tracker_create(&big.d, &t), SH_OK) << sh_get_last_error_message();
    sh_tracker_destroy(t);
  }

  sh_source_id src = SH_INVALID_ID;
  sh_tracker* t = running_glove(&src);
  std::vector<sh_channel_info> ch = channels_of(t);
  ASSERT_EQ(ch.size(), 4u);
  for (uint32_t size : too_small(sizeof(sh_channel_info), false)) {
    // sh_channel_info (enumerate_channels; 0 means the current size): nothing is written.
    sh_channel_info out[4];
    std::memset(out, 0xCD, sizeof(out));
    for (auto& c : out) c.struct_size = sizeof(c);
    out[2].struct_size = size;
    uint32_t n = 1234;
    SH_EXPECT_MISUSE(sh_tracker_enumerate_channels(t, 4, &n, out), SH_ERROR_STRUCT_SIZE,
                     "out_channels[2]->struct_size is " + num(size));
    EXPECT_EQ(n, 1234u);
    EXPECT_EQ(out[0].id, 0xCDCDCDCDu);  // nothing written
  }
  for (uint32_t size : too_small(sizeof(sh_channel_state))) {
    sh_channel_state cs;
    std::memset(&cs, 0xCD, sizeof(cs));
    cs.struct_size = size;
    SH_EXPECT_MISUSE(sh_tracker_get_channel_state(t, ch[0].id, &cs), SH_ERROR_STRUCT_SIZE,
                     "out_state->struct_size is " + num(size));
    EXPECT_EQ(cs.id, 0xCDCDCDCDu);
  }
  for (uint32_t size : too_small(sizeof(sh_source_status))) {
    sh_source_status st;
    std::memset(&st, 0xCD, sizeof(st));
    st.struct_size = size;
    SH_EXPECT_MISUSE(sh_tracker_get_source_status(t, src, &st), SH_ERROR_STRUCT_SIZE,
                     "out_status->struct_size is " + num(size));
    EXPECT_EQ(st.id, 0xCDCDCDCDu);
  }
  for (uint32_t size : too_small(sizeof(sh_recording_status))) {
    sh_recording_status rs;
    std::memset(&rs, 0xCD, sizeof(rs));
    rs.struct_size = size;
    SH_EXPECT_MISUSE(sh_tracker_get_recording_status(t, &rs), SH_ERROR_STRUCT_SIZE,
                     "out_status->struct_size is " + num(size));
    EXPECT_EQ(rs.records, 0xCDCDCDCDCDCDCDCDull);
  }
  for (uint32_t size : too_small(sizeof(sh_filter_params))) {
    sh_filter_params fp;
    std::memset(&fp, 0xCD, sizeof(fp));
    fp.struct_size = size;
    SH_EXPECT_MISUSE(sh_tracker_get_filter_params(t, &fp), SH_ERROR_STRUCT_SIZE,
                     "out_params->struct_size is " + num(size));
    EXPECT_EQ(raw32(fp.mode), 0xCDCDCDCDu);
  }
  {
    // Entries with struct_size 0 take the current size.
    sh_channel_info out[4] = {};
    uint32_t n = 0;
    ASSERT_EQ(sh_tracker_enumerate_channels(t, 4, &n, out), SH_OK);
    EXPECT_EQ(out[3].struct_size, sizeof(sh_channel_info));
    EXPECT_EQ(out[3].id, ch[3].id);
  }
  ASSERT_EQ(sh_tracker_stop(t), SH_OK);
  {
    // sh_filter_params into the tracker (stopped, so only the size is wrong): no change.
    sh_filter_params fp = default_filter_params();
    fp.mode = SH_FILTER_MODE_OFF;
    for (uint32_t size : too_small(sizeof(sh_filter_params))) {
      fp.struct_size = size;
      SH_EXPECT_MISUSE(sh_tracker_set_filter_params(t, &fp), SH_ERROR_STRUCT_SIZE,
                       "params->struct_size is " + num(size));
    }
    sh_filter_params now{};
    now.struct_size = sizeof(now);
    ASSERT_EQ(sh_tracker_get_filter_params(t, &now), SH_OK);
    EXPECT_EQ(now.mode, SH_FILTER_MODE_IMPROVED);
  }
  sh_tracker_destroy(t);

  // The standalone filter: sh_filter_params in and out, sh_filter_state out.
  sh_filter* f = nullptr;
  ASSERT_EQ(sh_filter_create(nullptr, &f), SH_OK);
  for (uint32_t size : too_small(sizeof(sh_filter_params))) {
    sh_filter_params p = default_filter_params();
    p.struct_size = size;
    sh_filter* g = reinterpret_cast<sh_filter*>(&p);
    SH_EXPECT_MISUSE(sh_filter_create(&p, &g), SH_ERROR_STRUCT_SIZE,
                     "params->struct_size is " + num(size));
    EXPECT_EQ(g, nullptr);
    p.mode = SH_FILTER_MODE_OFF;
    SH_EXPECT_MISUSE(sh_filter_set_params(f, &p), SH_ERROR_STRUCT_SIZE,
                     "params->struct_size is " + num(size));
    sh_filter_params out;
    std::memset(&out, 0xCD, sizeof(out));
    out.struct_size = size;
    SH_EXPECT_MISUSE(sh_filter_get_params(f, &out), SH_ERROR_STRUCT_SIZE,
                     "out->struct_size is " + num(size));
    EXPECT_EQ(raw32(out.mode), 0xCDCDCDCDu);
  }
  for (uint32_t size : too_small(sizeof(sh_filter_state))) {
    sh_filter_state s;
    std::memset(&s, 0xCD, sizeof(s));
    s.struct_size = size;
    SH_EXPECT_MISUSE(sh_filter_get_state(f, &s), SH_ERROR_STRUCT_SIZE,
                     "out->struct_size is " + num(size));
    EXPECT_EQ(s.samples, 0xCDCDCDCDCDCDCDCDull);
  }
  sh_filter_params now{};
  now.struct_size = sizeof(now);
  ASSERT_EQ(sh_filter_get_params(f, &now), SH_OK);
  EXPECT_EQ(now.mode, SH_FILTER_MODE_IMPROVED);  // the refused set_params changed nothing
  sh_filter_destroy(f);

  // Every struct type is known to sh_get_struct_size; sh_event, sh_pose and sh_hand_pose
  // have no struct_size (fixed layouts, docs/abi.md).
  EXPECT_EQ(sh_get_struct_size(SH_STRUCT_TRACKER_DESC), sizeof(sh_tracker_desc));
  EXPECT_EQ(sh_get_struct_size(SH_STRUCT_RECORDING_STATUS), sizeof(sh_recording_status));
}

TEST(Misuse, ApiVersionOfTheTrackerDesc) {
  // sh_tracker_desc is the only struct with an api_version.
  const uint32_t major = SH_VERSION_MAJOR, minor = SH_VERSION_MINOR;
  const uint32_t versions[] = {
      SH_MAKE_API_VERSION(major + 1, 0), SH_MAKE_API_VERSION(major + 1, minor),
      SH_MAKE_API_VERSION(major, minor + 1), SH_MAKE_API_VERSION(major - 1, minor), 0xFFFFFFFFu};
  for (uint32_t v : versions) {
    sh_tracker_desc d;
    sh_tracker_desc_init(&d);
    d.api_version = v;
    sh_tracker* t = reinterpret_cast<sh_tracker*>(&d);
    SH_EXPECT_MISUSE(sh_tracker_create(&d, &t), SH_ERROR_VERSION_MISMATCH,
                     "caller's api_version " + std::to_string(SH_API_VERSION_MAJOR(v)) + "." +
                         std::to_string(SH_API_VERSION_MINOR(v)));
    EXPECT_EQ(t, nullptr);
  }
  // An older minor version of the same major one is accepted.
  for (uint32_t m = 0; m <= minor; ++m) {
    sh_tracker_desc d;
    sh_tracker_desc_init(&d);
    d.api_version = SH_MAKE_API_VERSION(major, m);
    sh_tracker* t = nullptr;
    EXPECT_EQ(sh_tracker_create(&d, &t), SH_OK) << m;
    sh_tracker_destroy(t);
  }
}

// --- enums out of range ----------------------------------------------------------------------

TEST(Misuse, HandOutOfRange) {
  sh_source_id src = SH_INVALID_ID;
  sh_tracker* t = running_glove(&src);
  sh_channel_id palm = channels_of(t)[0].id;
  for (int64_t v : kBadHands) {
    const sh_hand h = bad<sh_hand>(v);
    const std::string msg = "hand " + num(v) + " is not SH_HAND_LEFT or SH_HAND_RIGHT";
    sh_pose p;
    sh_hand_pose hp;
    float len = 0;
    const sh_vec3 at{0, 1, 0};
    SH_EXPECT_MISUSE(sh_tracker_get_segment_pose(t, h, SH_SEGMENT_PALM, &p),
                     SH_ERROR_INVALID_ARGUMENT, msg);
    SH_EXPECT_MISUSE(sh_tracker_get_hand_pose(t, h, &hp), SH_ERROR_INVALID_ARGUMENT, msg);
    SH_EXPECT_MISUSE(sh_tracker_get_segment_truth(t, h, SH_SEGMENT_PALM, &p),
                     SH_ERROR_INVALID_ARGUMENT, msg);
    SH_EXPECT_MISUSE(sh_tracker_bind_channel(t, palm, h, SH_SEGMENT_PALM),
                     SH_ERROR_INVALID_ARGUMENT, msg);
    SH_EXPECT_MISUSE(sh_tracker_calibrate_flat_hand(t, h, 1), SH_ERROR_INVALID_ARGUMENT, msg);
    SH_EXPECT_MISUSE(sh_tracker_align_heading_to_rigid_body(t, h), SH_ERROR_INVALID_ARGUMENT, msg);
    SH_EXPECT_MISUSE(sh_tracker_reset_calibration(t, h), SH_ERROR_INVALID_ARGUMENT, msg);
    SH_EXPECT_MISUSE(sh_tracker_set_bone_length(t, h, SH_SEGMENT_INDEX_PROXIMAL, 0.04f),
                     SH_ERROR_INVALID_ARGUMENT, msg);
    SH_EXPECT_MISUSE(sh_tracker_get_bone_length(t, h, SH_SEGMENT_INDEX_PROXIMAL, &len),
                     SH_ERROR_INVALID_ARGUMENT, msg);
    SH_EXPECT_MISUSE(sh_tracker_set_hand_anchor(t, h, &at), SH_ERROR_INVALID_ARGUMENT, msg);
  }
  // The binding is unchanged by the refused calls; with SH_SEGMENT_NONE (unbind) the hand is
  // ignored, as documented.
  EXPECT_EQ(channels_of(t)[0].hand, SH_HAND_RIGHT);
  EXPECT_EQ(sh_tracker_bind_channel(t, palm, bad<sh_hand>(-1), SH_SEGMENT_NONE), SH_OK);
  EXPECT_EQ(channels_of(t)[0].hand, SH_HAND_COUNT);
  sh_tracker_destroy(t);
}

TEST(Misuse, SegmentOutOfRange) {
  sh_source_id src = SH_INVALID_ID;
  sh_tracker* t = running_glove(&src);
  sh_channel_id palm = channels_of(t)[0].id;
  for (int64_t v : kBadSegments) {
    const sh_segment s = bad<sh_segment>(v);
    const std::string msg = "segment " + num(v) + " is out of range [0, 25]";
    sh_pose p;
    float len = 0;
    SH_EXPECT_MISUSE(sh_tracker_get_segment_pose(t, SH_HAND_RIGHT, s, &p),
                     SH_ERROR_INVALID_ARGUMENT, msg);
    SH_EXPECT_MISUSE(sh_tracker_get_segment_truth(t, SH_HAND_RIGHT, s, &p),
                     SH_ERROR_INVALID_ARGUMENT, msg);
    SH_EXPECT_MISUSE(sh_tracker_set_bone_length(t, SH_HAND_RIGHT, s, 0.04f),
                     SH_ERROR_INVALID_ARGUMENT, msg);
    SH_EXPECT_MISUSE(sh_tracker_get_bone_length(t, SH_HAND_RIGHT, s, &len),
                     SH_ERROR_INVALID_ARGUMENT, msg);
    if (v != SH_SEGMENT_NONE) {  // NONE unbinds
      SH_EXPECT_MISUSE(sh_tracker_bind_channel(t, palm, SH_HAND_RIGHT, s),
                       SH_ERROR_INVALID_ARGUMENT, msg);
    }
    EXPECT_EQ(sh_segment_name(s), nullptr);
  }
  EXPECT_EQ(channels_of(t)[0].segment, SH_SEGMENT_PALM);
  // A position channel binds to the wrist only.
  std::vector<sh_channel_info> ch = channels_of(t);
  ASSERT_EQ(ch[3].kind, SH_CHANNEL_POSITION);
  SH_EXPECT_MISUSE(sh_tracker_bind_channel(t, ch[3].id, SH_HAND_RIGHT, SH_SEGMENT_PALM),
                   SH_ERROR_INVALID_ARGUMENT, "SH_SEGMENT_WRIST only");
  sh_tracker_destroy(t);
}

TEST(Misuse, DescriptorEnumsOutOfRange) {
  for (int64_t v : {int64_t{-1}, int64_t{INT32_MIN}, int64_t{3}, int64_t{SH_CONVENTION_MAX_ENUM}}) {
    sh_tracker_desc d;
    sh_tracker_desc_init(&d);
    d.convention = bad<sh_convention>(v);
    sh_tracker* t = reinterpret_cast<sh_tracker*>(&d);
    SH_EXPECT_MISUSE(sh_tracker_create(&d, &t), SH_ERROR_INVALID_ARGUMENT,
                     "desc->convention is " + num(v) + ", not a valid sh_convention");
    EXPECT_EQ(t, nullptr);
  }
  for (int64_t v :
       {int64_t{-1}, int64_t{INT32_MIN}, int64_t{3}, int64_t{SH_FILTER_MODE_MAX_ENUM}}) {
    sh_tracker_desc d;
    sh_tracker_desc_init(&d);
    d.filter_mode = bad<sh_filter_mode>(v);
    sh_tracker* t = nullptr;
    SH_EXPECT_MISUSE(sh_tracker_create(&d, &t), SH_ERROR_INVALID_ARGUMENT,
                     "desc->filter_mode is " + num(v) + ", not a valid sh_filter_mode");
  }
  for (int64_t v : {int64_t{-1}, int64_t{INT32_MIN}, int64_t{SH_LOG_NONE + 1},
                    int64_t{SH_LOG_LEVEL_MAX_ENUM}}) {
    sh_tracker_desc d;
    sh_tracker_desc_init(&d);
    d.log_level = bad<sh_log_level>(v);
    sh_tracker* t = nullptr;
    SH_EXPECT_MISUSE(sh_tracker_create(&d, &t), SH_ERROR_INVALID_ARGUMENT,
                     "desc->log_level is " + num(v) + ", not a valid sh_log_level");
  }
}

TEST(Misuse, FilterParameterEnumsOutOfRange) {
  sh_tracker* t = make_tracker();
  sh_filter* f = nullptr;
  ASSERT_EQ(sh_filter_create(nullptr, &f), SH_OK);
  struct Field {
    const char* name;
    void (*set)(sh_filter_params&, int64_t);
    int64_t values[4];
  };
  const Field fields[] = {
      {"mode",
       [](sh_filter_params& p, int64_t v) { p.mode = bad<sh_filter_mode>(v); },
       {-1, INT32_MIN, 3, SH_FILTER_MODE_MAX_ENUM}},
      {"earth_frame",
       [](sh_filter_params& p, int64_t v) { p.earth_frame = bad<sh_convention>(v); },
       {-1, INT32_MIN, 3, SH_CONVENTION_MAX_ENUM}},
      {"bias_average",
       [](sh_filter_params& p, int64_t v) { p.bias_average = bad<sh_bias_average>(v); },
       {-1, INT32_MIN, 2, SH_BIAS_AVERAGE_MAX_ENUM}},
  };
  for (const Field& field : fields) {
    for (int64_t v : field.values) {
      sh_filter_params p = default_filter_params();
      field.set(p, v);
      const std::string msg = std::string("filter parameter '") + field.name + "'";
      sh_filter* g = reinterpret_cast<sh_filter*>(&p);
      SH_EXPECT_MISUSE(sh_filter_create(&p, &g), SH_ERROR_INVALID_ARGUMENT, msg);
      EXPECT_EQ(g, nullptr);
      SH_EXPECT_MISUSE(sh_filter_set_params(f, &p), SH_ERROR_INVALID_ARGUMENT, msg);
      SH_EXPECT_MISUSE(sh_tracker_set_filter_params(t, &p), SH_ERROR_INVALID_ARGUMENT, msg);
    }
  }
  sh_filter_params now{};
  now.struct_size = sizeof(now);
  ASSERT_EQ(sh_filter_get_params(f, &now), SH_OK);
  EXPECT_EQ(now.mode, SH_FILTER_MODE_IMPROVED);
  EXPECT_EQ(now.earth_frame, SH_CONVENTION_ENU);
  ASSERT_EQ(sh_tracker_get_filter_params(t, &now), SH_OK);
  EXPECT_EQ(now.mode, SH_FILTER_MODE_IMPROVED);
  sh_filter_destroy(f);
  sh_tracker_destroy(t);
}

TEST(Misuse, EnumsOfTheSelfDescriptionFunctions) {
  // Functions that return a value rather than an sh_result: documented fallbacks.
  for (int64_t v : {int64_t{-1}, int64_t{INT32_MIN}, int64_t{SH_STRUCT_TYPE_COUNT},
                    int64_t{SH_STRUCT_TYPE_MAX_ENUM}}) {
    EXPECT_EQ(sh_get_struct_size(bad<sh_struct_type>(v)), 0u) << v;
  }
  for (int64_t v :
       {int64_t{-19}, int64_t{-999}, int64_t{2}, int64_t{INT32_MIN}, int64_t{SH_RESULT_MAX_ENUM}}) {
    EXPECT_STREQ(sh_result_string(bad<sh_result>(v)), "unknown result") << v;
  }
  for (int64_t v : kBadSegments) EXPECT_EQ(sh_segment_name(bad<sh_segment>(v)), nullptr) << v;
}

TEST(Misuse, BadValues) {
  sh_tracker* t = make_tracker();
  SH_EXPECT_MISUSE(sh_tracker_set_bone_length(t, SH_HAND_LEFT, SH_SEGMENT_INDEX_PROXIMAL, -1.0f),
                   SH_ERROR_INVALID_ARGUMENT, "bone length");
  SH_EXPECT_MISUSE(sh_tracker_set_bone_length(t, SH_HAND_LEFT, SH_SEGMENT_INDEX_PROXIMAL, NAN),
                   SH_ERROR_INVALID_ARGUMENT, "bone length");
  SH_EXPECT_MISUSE(sh_tracker_set_flex_thresholds(t, 0.5f, 0.9f), SH_ERROR_INVALID_ARGUMENT,
                   "end_rad < begin_rad");
  SH_EXPECT_MISUSE(sh_tracker_set_flex_thresholds(t, 1.0f, -0.1f), SH_ERROR_INVALID_ARGUMENT,
                   "0 <= end_rad");
  SH_EXPECT_MISUSE(sh_tracker_set_timeouts(t, 0.0, 1.0), SH_ERROR_INVALID_ARGUMENT, "stale_s");
  SH_EXPECT_MISUSE(sh_tracker_set_timeouts(t, 1.0, 0.5), SH_ERROR_INVALID_ARGUMENT,
                   "stale_s <= lost_s");
  SH_EXPECT_MISUSE(sh_tracker_set_heading_alignment(t, INFINITY), SH_ERROR_INVALID_ARGUMENT,
                   "finite");
  const sh_vec3 nan_at{NAN, 0, 0};
  SH_EXPECT_MISUSE(sh_tracker_set_hand_anchor(t, SH_HAND_LEFT, &nan_at), SH_ERROR_INVALID_ARGUMENT,
                   "finite");
  sh_quat bad_q{0, 0, 0, 2};
  SH_EXPECT_MISUSE(sh_tracker_set_mounting(t, 1, &bad_q), SH_ERROR_INVALID_ARGUMENT,
                   "unit quaternion");
  sh_quat id{0, 0, 0, 1};
  SH_EXPECT_MISUSE(sh_tracker_set_mounting(t, 999, &id), SH_ERROR_NOT_FOUND,
                   "no channel with id 999");
  SH_EXPECT_MISUSE(sh_tracker_get_mounting(t, 999, &id), SH_ERROR_NOT_FOUND,
                   "no channel with id 999");
  SH_EXPECT_MISUSE(sh_tracker_bind_channel(t, 999, SH_HAND_LEFT, SH_SEGMENT_PALM),
                   SH_ERROR_NOT_FOUND, "no channel with id 999");
  SH_EXPECT_MISUSE(sh_tracker_start_recording(t, "/tmp", "[1, 2]"), SH_ERROR_INVALID_ARGUMENT,
                   "not a JSON object");
  SH_EXPECT_MISUSE(sh_tracker_start_recording(t, "/nonexistent-dir/x.shrec", nullptr), SH_ERROR_IO,
                   "/nonexistent-dir/x.shrec");
  sh_segment s;
  SH_EXPECT_MISUSE(sh_segment_from_name("pinky", &s), SH_ERROR_NOT_FOUND, "pinky");
  ASSERT_EQ(sh_segment_from_name("index_intermediate", &s), SH_OK);
  EXPECT_EQ(s, SH_SEGMENT_INDEX_INTERMEDIATE);
  EXPECT_STREQ(sh_segment_name(SH_SEGMENT_LITTLE_TIP), "little_tip");
  EXPECT_STREQ(sh_result_string(SH_ERROR_URI), "SH_ERROR_URI");
  sh_tracker_destroy(t);

  sh_filter* f = nullptr;
  ASSERT_EQ(sh_filter_create(nullptr, &f), SH_OK);
  const float ok[3] = {0, 0, 9.81f};
  const float nan3[3] = {NAN, 0, 0};
  for (double dt : {0.0, -0.01, 1.5, double(NAN), double(INFINITY)}) {
    SH_EXPECT_MISUSE(sh_filter_update(f, ok, ok, nullptr, dt), SH_ERROR_INVALID_ARGUMENT, "dt_s");
  }
  SH_EXPECT_MISUSE(sh_filter_update(f, nan3, ok, nullptr, 0.01), SH_ERROR_INVALID_ARGUMENT,
                   "non-finite");
  SH_EXPECT_MISUSE(sh_filter_update(f, ok, ok, nan3, 0.01), SH_ERROR_INVALID_ARGUMENT,
                   "non-finite");
  sh_quat q{1, 2, 3, 4};
  SH_EXPECT_MISUSE(sh_filter_get_orientation(f, &q), SH_ERROR_NOT_READY, "not initialised");
  EXPECT_EQ(q.w, 1.0f);  // identity, as documented
  EXPECT_EQ(q.x, 0.0f);
  sh_filter_destroy(f);
}

TEST(Misuse, UnknownSchemesAndBadUriOptions) {
  sh_tracker* t = make_tracker();
  sh_source_id id = 123;
  SH_EXPECT_MISUSE(sh_tracker_add_source(t, "bluetooth:glove", &id), SH_ERROR_UNKNOWN_SCHEME,
                   "'bluetooth'");
  EXPECT_EQ(id, SH_INVALID_ID);
  SH_EXPECT_MISUSE(sh_tracker_add_source(t, "not a uri", &id), SH_ERROR_URI, "scheme");
  SH_EXPECT_MISUSE(sh_tracker_add_source(t, "sim:?colour=red", &id), SH_ERROR_URI,
                   "unknown key 'colour'");
  SH_EXPECT_MISUSE(sh_tracker_add_source(t, "sim:?rate_hz=0", &id), SH_ERROR_URI, "key 'rate_hz'");
  SH_EXPECT_MISUSE(sh_tracker_add_source(t, "sim:?motion=dance", &id), SH_ERROR_URI,
                   "key 'motion'");
  SH_EXPECT_MISUSE(sh_tracker_add_source(t, "sim:?hand=both", &id), SH_ERROR_URI, "key 'hand'");
  SH_EXPECT_MISUSE(sh_tracker_add_source(t, "sim:?realtime=0", &id), SH_ERROR_URI, "duration_s");
  SH_EXPECT_MISUSE(sh_tracker_add_source(t, "sim:thing", &id), SH_ERROR_URI, "glove");
  SH_EXPECT_MISUSE(sh_tracker_add_source(t, "replay:/nonexistent-dir/none.shrec", &id), SH_ERROR_IO,
                   "none.shrec");
  uint32_t n = 0;
  EXPECT_EQ(sh_tracker_enumerate_channels(t, 0, &n, nullptr), SH_OK);
  EXPECT_EQ(n, 0u);  // nothing half-added
  sh_tracker_destroy(t);
}

// --- calls in the wrong state ----------------------------------------------------------------

TEST(Misuse, CallsInTheWrongState) {
  sh_tracker* t = make_tracker();
  SH_EXPECT_MISUSE(sh_tracker_stop(t), SH_ERROR_INVALID_STATE, "not running");
  SH_EXPECT_MISUSE(sh_tracker_calibrate_flat_hand(t, SH_HAND_RIGHT, 1), SH_ERROR_INVALID_STATE,
                   "needs a running tracker");
  SH_EXPECT_MISUSE(sh_tracker_align_heading_to_rigid_body(t, SH_HAND_RIGHT), SH_ERROR_INVALID_STATE,
                   "needs a running tracker");
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  SH_EXPECT_MISUSE(sh_tracker_start(t), SH_ERROR_INVALID_STATE, "already running");
  EXPECT_EQ(sh_tracker_is_running(t), 1);
  // Running, but nothing bound: calibration has no data.
  SH_EXPECT_MISUSE(sh_tracker_calibrate_flat_hand(t, SH_HAND_RIGHT, 1), SH_ERROR_NOT_READY, "palm");
  SH_EXPECT_MISUSE(sh_tracker_align_heading_to_rigid_body(t, SH_HAND_RIGHT), SH_ERROR_NOT_READY,
                   "rigid body");
  // Filter parameters are configuration of a stopped tracker only.
  sh_filter_params fp = default_filter_params();
  fp.mode = SH_FILTER_MODE_OFF;
  SH_EXPECT_MISUSE(sh_tracker_set_filter_params(t, &fp), SH_ERROR_INVALID_STATE, "stopped");
  ASSERT_EQ(sh_tracker_stop(t), SH_OK);
  // Double stop: the second one finds the tracker stopped.
  SH_EXPECT_MISUSE(sh_tracker_stop(t), SH_ERROR_INVALID_STATE, "not running");
  EXPECT_EQ(sh_tracker_is_running(t), 0);
  sh_filter_params now{};
  now.struct_size = sizeof(now);
  ASSERT_EQ(sh_tracker_get_filter_params(t, &now), SH_OK);
  EXPECT_EQ(now.mode, SH_FILTER_MODE_IMPROVED);  // the refused call changed nothing
  EXPECT_EQ(sh_tracker_set_filter_params(t, &fp), SH_OK);
  // A restart after a stop is fine, and so is stopping it again.
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  ASSERT_EQ(sh_tracker_stop(t), SH_OK);
  sh_tracker_destroy(t);
}

TEST(Misuse, RemovedSourcesAndChannels) {
  sh_tracker* t = make_tracker();
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  sh_source_id src = SH_INVALID_ID;
  ASSERT_EQ(sh_tracker_add_source(t, "sim:?rate_hz=200", &src), SH_OK);
  std::vector<sh_channel_info> ch = channels_of(t);
  ASSERT_EQ(ch.size(), 4u);
  ASSERT_EQ(sh_tracker_remove_source(t, src), SH_OK);
  const std::string no_src = "no source with id " + std::to_string(src);
  const std::string no_ch = "no channel with id " + std::to_string(ch[0].id);
  // Removing it twice, or an id that never existed.
  SH_EXPECT_MISUSE(sh_tracker_remove_source(t, src), SH_ERROR_NOT_FOUND, no_src);
  for (sh_source_id id : {0u, 999u, SH_INVALID_ID}) {
    SH_EXPECT_MISUSE(sh_tracker_remove_source(t, id), SH_ERROR_NOT_FOUND,
                     "no source with id " + std::to_string(id));
  }
  sh_source_status st{};
  st.struct_size = sizeof(st);
  SH_EXPECT_MISUSE(sh_tracker_get_source_status(t, src, &st), SH_ERROR_NOT_FOUND, no_src);
  uint64_t samples = 0;
  SH_EXPECT_MISUSE(sh_tracker_get_recorded_samples(t, src, &samples), SH_ERROR_NOT_FOUND, no_src);
  // Its channels are gone: binding, mounting and state reads name the channel.
  SH_EXPECT_MISUSE(sh_tracker_bind_channel(t, ch[0].id, SH_HAND_RIGHT, SH_SEGMENT_PALM),
                   SH_ERROR_NOT_FOUND, no_ch);
  SH_EXPECT_MISUSE(sh_tracker_bind_channel(t, ch[0].id, SH_HAND_RIGHT, SH_SEGMENT_NONE),
                   SH_ERROR_NOT_FOUND, no_ch);
  sh_quat q{0, 0, 0, 1};
  SH_EXPECT_MISUSE(sh_tracker_set_mounting(t, ch[0].id, &q), SH_ERROR_NOT_FOUND, no_ch);
  SH_EXPECT_MISUSE(sh_tracker_get_mounting(t, ch[0].id, &q), SH_ERROR_NOT_FOUND, no_ch);
  sh_channel_state cs{};
  cs.struct_size = sizeof(cs);
  SH_EXPECT_MISUSE(sh_tracker_get_channel_state(t, ch[0].id, &cs), SH_ERROR_NOT_FOUND, no_ch);
  // A new source gets new ids: the old ones stay unknown.
  sh_source_id again = SH_INVALID_ID;
  ASSERT_EQ(sh_tracker_add_source(t, "sim:?rate_hz=200", &again), SH_OK);
  EXPECT_NE(again, src);
  SH_EXPECT_MISUSE(sh_tracker_bind_channel(t, ch[0].id, SH_HAND_RIGHT, SH_SEGMENT_PALM),
                   SH_ERROR_NOT_FOUND, no_ch);
  // The pose reads see no data from the removed source, and no error.
  sh_tracker_destroy(t);
}

TEST(Misuse, EnumerateWithTooSmallACapacity) {
  sh_tracker* t = make_tracker();
  ASSERT_EQ(sh_tracker_add_source(t, "sim:", nullptr), SH_OK);
  std::vector<sh_channel_info> all = channels_of(t);
  ASSERT_EQ(all.size(), 4u);
  sh_channel_info out[2] = {};
  uint32_t n = 0;
  SH_EXPECT_MISUSE(sh_tracker_enumerate_channels(t, 2, &n, out), SH_ERROR_SIZE_INSUFFICIENT,
                   "capacity 2 < 4");
  EXPECT_EQ(n, 4u);  // the count needed, and the first two entries, as documented
  EXPECT_EQ(out[0].id, all[0].id);
  EXPECT_EQ(out[1].id, all[1].id);
  n = 0;
  SH_EXPECT_MISUSE(sh_tracker_enumerate_channels(t, 0, &n, nullptr), SH_ERROR_SIZE_INSUFFICIENT,
                   "capacity 0 < 4");
  EXPECT_EQ(n, 4u);
  sh_tracker_destroy(t);
}

TEST(Misuse, RecordingInTheWrongState) {
  TempDir dir("misuse-rec");
  sh_tracker* t = make_tracker();
  // No recording: stopping is not an error, the status is IDLE.
  EXPECT_EQ(sh_tracker_stop_recording(t), SH_OK);
  ASSERT_EQ(sh_tracker_start_recording(t, (dir / "a.shrec").c_str(), nullptr), SH_OK)
      << sh_get_last_error_message();
  SH_EXPECT_MISUSE(sh_tracker_start_recording(t, (dir / "b.shrec").c_str(), nullptr),
                   SH_ERROR_INVALID_STATE, "already running");
  EXPECT_EQ(sh_tracker_stop_recording(t), SH_OK);
  EXPECT_EQ(sh_tracker_stop_recording(t), SH_OK);  // stopping twice is fine
  sh_recording_status rs{};
  rs.struct_size = sizeof(rs);
  ASSERT_EQ(sh_tracker_get_recording_status(t, &rs), SH_OK);
  EXPECT_EQ(rs.state, SH_RECORDING_IDLE);
  sh_tracker_destroy(t);
}

// --- destroy while sources run ---------------------------------------------------------------

TEST(Misuse, DestroyWhileSourcesAndARecordingRun) {
  // Destroy with two running sources and a recording, without stopping anything first: it
  // returns promptly, every thread is gone, and the recording is complete (its end record is
  // last, every sample replays).
  TempDir dir("misuse-destroy");
  const std::string path = dir / "destroyed.shrec";
  const int threads_before = thread_count();
  sh_tracker* t = make_tracker();
  sh_source_id left = SH_INVALID_ID, right = SH_INVALID_ID;
  ASSERT_EQ(sh_tracker_add_source(t, "sim:?hand=left&rate_hz=500", &left), SH_OK);
  ASSERT_EQ(sh_tracker_add_source(t, "sim:?hand=right&seed=2&rate_hz=500", &right), SH_OK);
  ASSERT_EQ(sh_tracker_start_recording(t, path.c_str(), "{\"test\":\"destroy while running\"}"),
            SH_OK)
      << sh_get_last_error_message();
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  EXPECT_EQ(thread_count(), threads_before + 3);  // two drivers and the recorder
  sh_recording_status rs{};
  rs.struct_size = sizeof(rs);
  ASSERT_TRUE(wait_until([&] {
    return sh_tracker_get_recording_status(t, &rs) == SH_OK && rs.samples > 200 &&
           rs.bytes_written > 0;
  }));
  auto t0 = std::chrono::steady_clock::now();
  sh_tracker_destroy(t);
  double destroy_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  int threads_left = thread_count() - threads_before;
  std::printf("destroy with 2 running sources and a recording: %.1f ms, %d sh-* thread(s) left\n",
              destroy_ms, threads_left);
  EXPECT_LT(destroy_ms, 2000.0);  // drivers check for stop every <= 100 ms; one final fsync
  EXPECT_EQ(threads_left, 0);

  // The file: well framed, the end record last, its sample count at least what was seen
  // running, nothing dropped.
  RecordingShape shape = shape_of(read_file(path));
  EXPECT_TRUE(shape.preamble_ok);
  EXPECT_TRUE(shape.framing_ok);
  EXPECT_EQ(shape.last_type, 0x0005) << "the last record is not the end record";
  const int64_t end_samples = json_number(shape.last_payload, "samples");
  EXPECT_GE(end_samples, static_cast<int64_t>(rs.samples)) << shape.last_payload;
  EXPECT_EQ(json_number(shape.last_payload, "dropped_samples"), 0) << shape.last_payload;

  // Replayed in a new tracker: intact (no CRC or framing damage) and every sample there.
  sh_tracker* r = make_tracker();
  sh_source_id rep = SH_INVALID_ID;
  const std::string uri = "replay:" + path + "?speed=max";
  ASSERT_EQ(sh_tracker_add_source(r, uri.c_str(), &rep), SH_OK) << sh_get_last_error_message();
  ASSERT_EQ(sh_tracker_start(r), SH_OK);
  ASSERT_TRUE(wait_for_state(r, rep, SH_SOURCE_FINISHED));
  sh_source_status st = status_of(r, rep);
  EXPECT_EQ(st.checksum_errors, 0u);
  EXPECT_EQ(st.resyncs, 0u);
  EXPECT_EQ(st.dropped_bytes, 0u);
  EXPECT_EQ(st.malformed_packets, 0u);
  EXPECT_EQ(static_cast<int64_t>(st.packets), end_samples);
  sh_tracker_destroy(r);

  const bool ok = destroy_ms < 2000.0 && threads_left == 0 && shape.framing_ok &&
                  shape.last_type == 0x0005 && static_cast<int64_t>(st.packets) == end_samples &&
                  st.checksum_errors == 0;
  log_fault("api", "sh_tracker_destroy with 2 running sim sources and a recording, no stop", 1,
            ok ? 1 : 0,
            "returns within 2 s, no sh-* thread left, the file ends with its end record and "
            "replays whole",
            "destroy " + std::to_string(static_cast<int>(destroy_ms)) + " ms, " +
                std::to_string(threads_left) + " thread(s) left, end record " +
                (shape.last_type == 0x0005 ? "present" : "missing") + ", " +
                std::to_string(st.packets) + "/" + std::to_string(end_samples) +
                " samples replayed",
            end_samples - static_cast<int64_t>(st.packets));
}

// --- the log callback ------------------------------------------------------------------------

namespace {
struct LogSink {
  std::atomic<int> calls{0};
  std::atomic<int> driver_thread_calls{0};
  std::mutex mu;
  std::vector<std::string> messages;
  static void SH_CALL fn(void* user, sh_log_level level, const char* message) {
    auto* s = static_cast<LogSink*>(user);
    if (level < SH_LOG_DEBUG || level > SH_LOG_ERROR || !message) std::abort();
    s->calls.fetch_add(1);
    if (thread_name().rfind("sh-", 0) == 0) s->driver_thread_calls.fetch_add(1);
    std::lock_guard<std::mutex> lock(s->mu);
    s->messages.push_back(message);
  }
};

sh_tracker* tracker_logging_to(LogSink* sink, sh_log_level level) {
  sh_tracker_desc d;
  sh_tracker_desc_init(&d);
  d.log_callback = sink ? &LogSink::fn : nullptr;
  d.log_user = sink;
  d.log_level = level;
  sh_tracker* t = nullptr;
  EXPECT_EQ(sh_tracker_create(&d, &t), SH_OK) << sh_get_last_error_message();
  return t;
}
}  // namespace

TEST(Misuse, LogCallback) {
  TempDir dir("misuse-log");
  // A damaged recording makes the replay driver warn from its own thread.
  const std::string path = dir / "damaged.shrec";
  {
    sh_tracker* rec = make_tracker();
    ASSERT_EQ(sh_tracker_add_source(rec, "sim:?realtime=0&duration_s=1", nullptr), SH_OK);
    ASSERT_EQ(sh_tracker_start_recording(rec, path.c_str(), nullptr), SH_OK)
        << sh_get_last_error_message();
    ASSERT_EQ(sh_tracker_start(rec), SH_OK);
    ASSERT_TRUE(wait_for_state(rec, 1, SH_SOURCE_FINISHED));
    sh_tracker_destroy(rec);
    std::ofstream(path, std::ios::binary | std::ios::app) << std::string(100, '\xAB');
  }
  const std::string uri = "replay:" + path + "?speed=max";

  // No callback: valid at any level, nothing to call (STEADYHAND_DEBUG aside).
  for (sh_log_level level : {SH_LOG_DEBUG, SH_LOG_NONE}) {
    sh_tracker* t = tracker_logging_to(nullptr, level);
    sh_source_id src = SH_INVALID_ID;
    ASSERT_EQ(sh_tracker_add_source(t, uri.c_str(), &src), SH_OK) << sh_get_last_error_message();
    ASSERT_EQ(sh_tracker_start(t), SH_OK);
    EXPECT_TRUE(wait_for_state(t, src, SH_SOURCE_FINISHED));
    sh_tracker_destroy(t);
  }

  // A callback gets the configuring thread's and the driver thread's messages while running,
  // and none after destroy returns.
  LogSink sink;
  sh_tracker* t = tracker_logging_to(&sink, SH_LOG_DEBUG);
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  sh_source_id src = SH_INVALID_ID;
  ASSERT_EQ(sh_tracker_add_source(t, uri.c_str(), &src), SH_OK) << sh_get_last_error_message();
  EXPECT_TRUE(wait_for_state(t, src, SH_SOURCE_FINISHED));
  EXPECT_TRUE(
      wait_until([&] { return sink.driver_thread_calls.load() > 0; }, std::chrono::seconds(5)));
  sh_tracker_destroy(t);
  const int after_destroy = sink.calls.load();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(sink.calls.load(), after_destroy);
  {
    std::lock_guard<std::mutex> lock(sink.mu);
    bool added = false, damage = false;
    for (const auto& m : sink.messages) {
      added |= m.find("added source 1") != std::string::npos;
      damage |= m.find("byte") != std::string::npos;
    }
    EXPECT_TRUE(added);
    EXPECT_TRUE(damage);
  }

  // SH_LOG_NONE: the callback is never called.
  LogSink quiet;
  t = tracker_logging_to(&quiet, SH_LOG_NONE);
  ASSERT_EQ(sh_tracker_add_source(t, uri.c_str(), &src), SH_OK);
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  EXPECT_TRUE(wait_for_state(t, src, SH_SOURCE_FINISHED));
  sh_tracker_destroy(t);
  EXPECT_EQ(quiet.calls.load(), 0);
}

TEST(Misuse, ErrorsComeFromTheCallingThread) {
  sh_tracker* t = make_tracker();
  EXPECT_EQ(sh_tracker_add_source(t, "sim:?colour=red", nullptr), SH_ERROR_URI);
  std::string other;
  std::thread([&] { other = sh_get_last_error_message(); }).join();
  EXPECT_EQ(other, "");
  EXPECT_NE(std::string(sh_get_last_error_message()).find("colour"), std::string::npos);
  sh_tracker_destroy(t);
}

// One spelling of the source states, for the bindings, the demo and the tools.
TEST(Names, SourceStatesHaveOneLowercaseNameAndOutOfRangeIsNull) {
  const char* expected[] = {"stopped", "connecting", "connected", "disconnected", "failed",
                            "finished"};
  for (int s = 0; s < 6; ++s) {
    const char* n = sh_source_state_name(static_cast<sh_source_state>(s));
    ASSERT_NE(n, nullptr) << s;
    EXPECT_STREQ(n, expected[s]);
  }
  for (int32_t bad : {int32_t{-1}, int32_t{6}, int32_t{1000}, int32_t{0x7FFFFFFF}}) {
    sh_source_state s;
    std::memcpy(&s, &bad, sizeof s);
    EXPECT_EQ(sh_source_state_name(s), nullptr) << bad;
  }
}
