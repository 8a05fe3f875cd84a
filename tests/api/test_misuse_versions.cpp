// API misuse: struct_size and api_version.
// The helpers, and what every case must show: misuse_helpers.hpp.
#include "misuse_helpers.hpp"

using namespace steadyhand::testing;
using namespace steadyhand::testing::misuse;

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
