// API misuse: dangling, forged and mistyped handles.
// The helpers, and what every case must show: misuse_helpers.hpp.
#include "misuse_helpers.hpp"

using namespace steadyhand::testing;
using namespace steadyhand::testing::misuse;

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
  SH_EXPECT_MISUSE(sh_tracker_get_hand_truth(t, SH_HAND_RIGHT, &hp), SH_ERROR_INVALID_HANDLE, gone);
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
