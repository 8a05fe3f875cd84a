// API misuse: enums out of range, bad values and bad URIs.
// The helpers, and what every case must show: misuse_helpers.hpp.
#include "misuse_helpers.hpp"

using namespace steadyhand::testing;
using namespace steadyhand::testing::misuse;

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
    SH_EXPECT_MISUSE(sh_tracker_get_hand_pose_in_mode(t, h, SH_FILTER_MODE_OFF, &hp),
                     SH_ERROR_INVALID_ARGUMENT, msg);
    SH_EXPECT_MISUSE(sh_tracker_get_segment_truth(t, h, SH_SEGMENT_PALM, &p),
                     SH_ERROR_INVALID_ARGUMENT, msg);
    SH_EXPECT_MISUSE(sh_tracker_get_hand_truth(t, h, &hp), SH_ERROR_INVALID_ARGUMENT, msg);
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

TEST(Misuse, CompareModesMisused) {
  // A descriptor flag this library does not know is refused, not ignored.
  for (uint32_t bits : {0x2u, 0x80000000u}) {
    sh_tracker_desc d;
    sh_tracker_desc_init(&d);
    d.flags = bits | SH_TRACKER_COMPARE_MODES;
    sh_tracker* t = reinterpret_cast<sh_tracker*>(&d);
    SH_EXPECT_MISUSE(sh_tracker_create(&d, &t), SH_ERROR_INVALID_ARGUMENT,
                     "desc->flags has unknown bits (" + std::to_string(bits) + ";");
    EXPECT_EQ(t, nullptr);
  }
  sh_source_id src = SH_INVALID_ID;
  sh_tracker* t = running_glove(&src);  // the library's default mode, no compare
  sh_hand_pose hp;
  for (int64_t v : {int64_t{-1}, int64_t{3}, int64_t{SH_FILTER_MODE_MAX_ENUM}}) {
    SH_EXPECT_MISUSE(
        sh_tracker_get_hand_pose_in_mode(t, SH_HAND_RIGHT, bad<sh_filter_mode>(v), &hp),
        SH_ERROR_INVALID_ARGUMENT, "mode is " + num(v) + ", not a valid sh_filter_mode");
  }
  // The corrected mode the tracker does not run, without SH_TRACKER_COMPARE_MODES.
  sh_tracker_desc d;
  sh_tracker_desc_init(&d);
  const sh_filter_mode other =
      d.filter_mode == SH_FILTER_MODE_PAPER ? SH_FILTER_MODE_IMPROVED : SH_FILTER_MODE_PAPER;
  SH_EXPECT_MISUSE(sh_tracker_get_hand_pose_in_mode(t, SH_HAND_RIGHT, other, &hp),
                   SH_ERROR_INVALID_STATE, "create it with SH_TRACKER_COMPARE_MODES");
  SH_EXPECT_MISUSE(sh_tracker_get_hand_pose_in_mode(t, SH_HAND_RIGHT, SH_FILTER_MODE_OFF, nullptr),
                   SH_ERROR_INVALID_ARGUMENT, "out_hand is NULL");
  sh_tracker_destroy(t);
  // The serial port list's pointers.
  uint32_t n = 0;
  SH_EXPECT_MISUSE(sh_enumerate_serial_ports(0, nullptr, nullptr), SH_ERROR_INVALID_ARGUMENT,
                   "out_count is NULL");
  SH_EXPECT_MISUSE(sh_enumerate_serial_ports(4, &n, nullptr), SH_ERROR_INVALID_ARGUMENT,
                   "out_ports is NULL");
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
