// API misuse: every bad call returns the documented error with a useful message, and
// nothing crashes.
#include <cstring>
#include <string>

#include <gtest/gtest.h>

#include "common/api_helpers.hpp"

using namespace steadyhand::testing;

namespace {
/// The call's result is `code` and the thread's message mentions `needle`.
#define EXPECT_ERROR(call, code, needle)                                              \
  do {                                                                                \
    sh_result r_ = (call);                                                            \
    EXPECT_EQ(r_, code) << #call << " -> " << sh_result_string(r_);                   \
    EXPECT_NE(std::string(sh_get_last_error_message()).find(needle), std::string::npos) \
        << #call << ": message was '" << sh_get_last_error_message() << "'";          \
  } while (0)
}  // namespace

TEST(Misuse, NullPointers) {
  EXPECT_ERROR(sh_tracker_desc_init(nullptr), SH_ERROR_INVALID_ARGUMENT, "desc");
  sh_tracker* t = nullptr;
  EXPECT_ERROR(sh_tracker_create(nullptr, &t), SH_ERROR_INVALID_ARGUMENT, "desc");
  EXPECT_EQ(t, nullptr);
  sh_tracker_desc d;
  sh_tracker_desc_init(&d);
  EXPECT_ERROR(sh_tracker_create(&d, nullptr), SH_ERROR_INVALID_ARGUMENT, "out_tracker");
  sh_pose p;
  EXPECT_ERROR(sh_tracker_get_segment_pose(nullptr, SH_HAND_LEFT, SH_SEGMENT_PALM, &p),
               SH_ERROR_INVALID_HANDLE, "NULL");
  EXPECT_ERROR(sh_tracker_start(nullptr), SH_ERROR_INVALID_HANDLE, "NULL");
  sh_tracker_destroy(nullptr);  // a no-op
  t = make_tracker();
  EXPECT_ERROR(sh_tracker_add_source(t, nullptr, nullptr), SH_ERROR_INVALID_ARGUMENT, "uri");
  EXPECT_ERROR(sh_tracker_get_segment_pose(t, SH_HAND_LEFT, SH_SEGMENT_PALM, nullptr),
               SH_ERROR_INVALID_ARGUMENT, "out_pose");
  EXPECT_ERROR(sh_tracker_get_hand_pose(t, SH_HAND_LEFT, nullptr), SH_ERROR_INVALID_ARGUMENT, "out_hand");
  EXPECT_ERROR(sh_tracker_poll_event(t, nullptr), SH_ERROR_INVALID_ARGUMENT, "out_event");
  EXPECT_ERROR(sh_tracker_save_calibration(t, nullptr), SH_ERROR_INVALID_ARGUMENT, "path");
  EXPECT_ERROR(sh_tracker_set_hand_anchor(t, SH_HAND_LEFT, nullptr), SH_ERROR_INVALID_ARGUMENT, "position_m");
  uint32_t n;
  EXPECT_ERROR(sh_tracker_enumerate_channels(t, 3, &n, nullptr), SH_ERROR_INVALID_ARGUMENT, "out_channels");
  EXPECT_ERROR(sh_segment_from_name(nullptr, nullptr), SH_ERROR_INVALID_ARGUMENT, "name");
  sh_tracker_destroy(t);
}

TEST(Misuse, BadEnumsAndValues) {
  sh_tracker* t = make_tracker();
  sh_pose p;
  EXPECT_ERROR(sh_tracker_get_segment_pose(t, static_cast<sh_hand>(2), SH_SEGMENT_PALM, &p),
               SH_ERROR_INVALID_ARGUMENT, "hand 2");
  EXPECT_ERROR(sh_tracker_get_segment_pose(t, SH_HAND_LEFT, static_cast<sh_segment>(26), &p),
               SH_ERROR_INVALID_ARGUMENT, "segment 26");
  EXPECT_ERROR(sh_tracker_get_segment_pose(t, SH_HAND_LEFT, SH_SEGMENT_NONE, &p),
               SH_ERROR_INVALID_ARGUMENT, "segment -1");
  EXPECT_ERROR(sh_tracker_set_bone_length(t, SH_HAND_LEFT, SH_SEGMENT_INDEX_PROXIMAL, -1.0f),
               SH_ERROR_INVALID_ARGUMENT, "bone length");
  EXPECT_ERROR(sh_tracker_set_flex_thresholds(t, 0.5f, 0.9f), SH_ERROR_INVALID_ARGUMENT, "end_rad < begin_rad");
  EXPECT_ERROR(sh_tracker_set_timeouts(t, 0.0, 1.0), SH_ERROR_INVALID_ARGUMENT, "stale_s");
  sh_quat bad{0, 0, 0, 2};
  EXPECT_ERROR(sh_tracker_set_mounting(t, 1, &bad), SH_ERROR_INVALID_ARGUMENT, "unit quaternion");
  sh_quat id{0, 0, 0, 1};
  EXPECT_ERROR(sh_tracker_set_mounting(t, 999, &id), SH_ERROR_NOT_FOUND, "999");
  EXPECT_ERROR(sh_tracker_bind_channel(t, 999, SH_HAND_LEFT, SH_SEGMENT_PALM), SH_ERROR_NOT_FOUND, "999");
  sh_segment s;
  EXPECT_ERROR(sh_segment_from_name("pinky", &s), SH_ERROR_NOT_FOUND, "pinky");
  ASSERT_EQ(sh_segment_from_name("index_intermediate", &s), SH_OK);
  EXPECT_EQ(s, SH_SEGMENT_INDEX_INTERMEDIATE);
  EXPECT_STREQ(sh_segment_name(SH_SEGMENT_LITTLE_TIP), "little_tip");
  EXPECT_EQ(sh_segment_name(static_cast<sh_segment>(40)), nullptr);
  EXPECT_STREQ(sh_result_string(SH_ERROR_URI), "SH_ERROR_URI");
  EXPECT_STREQ(sh_result_string(static_cast<sh_result>(-999)), "unknown result");
  sh_tracker_destroy(t);

  sh_tracker_desc d;
  sh_tracker_desc_init(&d);
  d.convention = static_cast<sh_convention>(7);
  sh_tracker* t2 = nullptr;
  EXPECT_ERROR(sh_tracker_create(&d, &t2), SH_ERROR_INVALID_ARGUMENT, "convention");
  sh_tracker_desc_init(&d);
  d.filter_mode = static_cast<sh_filter_mode>(9);
  EXPECT_ERROR(sh_tracker_create(&d, &t2), SH_ERROR_INVALID_ARGUMENT, "filter_mode");
}

TEST(Misuse, StructSizeAndApiVersion) {
  sh_tracker_desc d;
  sh_tracker_desc_init(&d);
  d.struct_size = 8;
  sh_tracker* t = nullptr;
  EXPECT_ERROR(sh_tracker_create(&d, &t), SH_ERROR_STRUCT_SIZE, "struct_size");
  sh_tracker_desc_init(&d);
  d.api_version = SH_MAKE_API_VERSION(SH_VERSION_MAJOR + 1, 0);
  EXPECT_ERROR(sh_tracker_create(&d, &t), SH_ERROR_VERSION_MISMATCH, "api_version");
  d.api_version = SH_MAKE_API_VERSION(SH_VERSION_MAJOR, SH_VERSION_MINOR + 1);
  EXPECT_ERROR(sh_tracker_create(&d, &t), SH_ERROR_VERSION_MISMATCH, "api_version");
  EXPECT_EQ(t, nullptr);
  t = make_tracker();
  sh_source_status st{};
  st.struct_size = 16;
  EXPECT_ERROR(sh_tracker_get_source_status(t, 1, &st), SH_ERROR_STRUCT_SIZE, "struct_size");
  sh_channel_state cs{};
  cs.struct_size = 4;
  EXPECT_ERROR(sh_tracker_get_channel_state(t, 1, &cs), SH_ERROR_STRUCT_SIZE, "struct_size");
  sh_tracker_destroy(t);
}

TEST(Misuse, UnknownSchemesAndBadUriOptions) {
  sh_tracker* t = make_tracker();
  sh_source_id id = 123;
  EXPECT_ERROR(sh_tracker_add_source(t, "bluetooth:glove", &id), SH_ERROR_UNKNOWN_SCHEME, "'bluetooth'");
  EXPECT_EQ(id, SH_INVALID_ID);
  EXPECT_ERROR(sh_tracker_add_source(t, "not a uri", &id), SH_ERROR_URI, "scheme");
  EXPECT_ERROR(sh_tracker_add_source(t, "sim:?colour=red", &id), SH_ERROR_URI, "unknown key 'colour'");
  EXPECT_ERROR(sh_tracker_add_source(t, "sim:?rate_hz=0", &id), SH_ERROR_URI, "key 'rate_hz'");
  EXPECT_ERROR(sh_tracker_add_source(t, "sim:?motion=dance", &id), SH_ERROR_URI, "key 'motion'");
  EXPECT_ERROR(sh_tracker_add_source(t, "sim:?hand=both", &id), SH_ERROR_URI, "key 'hand'");
  EXPECT_ERROR(sh_tracker_add_source(t, "sim:?realtime=0", &id), SH_ERROR_URI, "duration_s");
  EXPECT_ERROR(sh_tracker_add_source(t, "sim:thing", &id), SH_ERROR_URI, "glove");
  uint32_t n = 0;
  EXPECT_EQ(sh_tracker_enumerate_channels(t, 0, &n, nullptr), SH_OK);
  EXPECT_EQ(n, 0u);  // nothing half-added
  sh_tracker_destroy(t);
}

TEST(Misuse, CallsInTheWrongState) {
  sh_tracker* t = make_tracker();
  EXPECT_ERROR(sh_tracker_stop(t), SH_ERROR_INVALID_STATE, "not running");
  EXPECT_ERROR(sh_tracker_calibrate_flat_hand(t, SH_HAND_RIGHT, 1), SH_ERROR_INVALID_STATE, "running");
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  EXPECT_ERROR(sh_tracker_start(t), SH_ERROR_INVALID_STATE, "already running");
  // Running, but nothing bound: calibration has no data.
  EXPECT_ERROR(sh_tracker_calibrate_flat_hand(t, SH_HAND_RIGHT, 1), SH_ERROR_NOT_READY, "palm");
  ASSERT_EQ(sh_tracker_stop(t), SH_OK);
  sh_tracker_destroy(t);
}

TEST(Misuse, ForgedHandlesAreRejected) {
  // A pointer to memory that is not a tracker (wrong magic) is detected.
  alignas(16) unsigned char junk[4096];
  std::memset(junk, 0xAB, sizeof(junk));
  sh_tracker* fake = reinterpret_cast<sh_tracker*>(junk);
  sh_pose p;
  EXPECT_ERROR(sh_tracker_get_segment_pose(fake, SH_HAND_LEFT, SH_SEGMENT_PALM, &p), SH_ERROR_INVALID_HANDLE,
               "not a live tracker");
  EXPECT_ERROR(sh_tracker_start(fake), SH_ERROR_INVALID_HANDLE, "not a live tracker");
  EXPECT_EQ(sh_tracker_is_running(fake), 0);
  sh_tracker_destroy(fake);  // ignored
  sh_filter* ffake = reinterpret_cast<sh_filter*>(junk);
  sh_quat q;
  EXPECT_ERROR(sh_filter_get_orientation(ffake, &q), SH_ERROR_INVALID_HANDLE, "not a live filter");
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
