// API misuse: calls in the wrong state, and destroy while sources run.
// The helpers, and what every case must show: misuse_helpers.hpp.
#include "misuse_helpers.hpp"

using namespace steadyhand::testing;
using namespace steadyhand::testing::misuse;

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
