// API misuse: NULL pointers.
// The helpers, and what every case must show: misuse_helpers.hpp.
#include "misuse_helpers.hpp"

using namespace steadyhand::testing;
using namespace steadyhand::testing::misuse;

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
  SH_EXPECT_MISUSE(sh_tracker_get_hand_truth(t, SH_HAND_LEFT, nullptr), SH_ERROR_INVALID_ARGUMENT,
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
