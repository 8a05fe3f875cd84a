// Flat-hand tare, heading alignment, and calibration files keyed by sensor serial number.
#include <unistd.h>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "common/api_helpers.hpp"

using namespace steadyhand::testing;

namespace {

std::string temp_path(const char* name) {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir ? dir : "/tmp") + "/steadyhand_test_" + std::to_string(getpid()) + "_" +
         name;
}

/// Runs a faster-than-real-time static sim to its end (the glove lies flat, pointing at
/// heading_deg, each sensor rotated by mount_error_deg from its segment) and leaves the
/// tracker running so it can be calibrated.
sh_tracker* settled_glove(double heading_deg, double mount_error_deg, sh_source_id* src) {
  sh_tracker* t = make_tracker();
  std::string uri =
      "sim:?motion=static&realtime=0&duration_s=3&heading_deg=" + std::to_string(heading_deg) +
      "&mount_error_deg=" + std::to_string(mount_error_deg);
  EXPECT_EQ(sh_tracker_add_source(t, uri.c_str(), src), SH_OK) << sh_get_last_error_message();
  EXPECT_EQ(sh_tracker_start(t), SH_OK);
  EXPECT_TRUE(wait_for_state(t, *src, SH_SOURCE_FINISHED));
  return t;
}

double segment_error_deg(sh_tracker* t, sh_segment s) {
  sh_pose est, truth;
  EXPECT_EQ(sh_tracker_get_segment_pose(t, SH_HAND_RIGHT, s, &est), SH_OK);
  EXPECT_EQ(sh_tracker_get_segment_truth(t, SH_HAND_RIGHT, s, &truth), SH_OK);
  return quat_angle_deg(est.orientation, truth.orientation);
}

}  // namespace

TEST(Calibration, FlatHandTareAlignsHeading) {
  sh_source_id src;
  sh_tracker* t = settled_glove(30.0, 0.0, &src);
  ASSERT_EQ(sh_tracker_calibrate_flat_hand(t, SH_HAND_RIGHT, 1), SH_OK)
      << sh_get_last_error_message();
  // Pointing 30 degrees CCW from north: the alignment turns it back to forward (-Z).
  float yaw;
  ASSERT_EQ(sh_tracker_get_heading_alignment(t, &yaw), SH_OK);
  std::printf("heading alignment %.2f deg\n", yaw * 180.0 / M_PI);
  EXPECT_NEAR(yaw * 180.0 / M_PI, -30.0, 1.0);
  sh_pose p;
  ASSERT_EQ(sh_tracker_get_segment_pose(t, SH_HAND_RIGHT, SH_SEGMENT_INDEX_TIP, &p), SH_OK);
  EXPECT_LT(quat_angle_deg(p.orientation, sh_quat{0, 0, 0, 1}), 0.5);
  // Without set_heading the alignment stays; the mounting absorbs the heading instead.
  ASSERT_EQ(sh_tracker_set_heading_alignment(t, 0.0f), SH_OK);
  ASSERT_EQ(sh_tracker_calibrate_flat_hand(t, SH_HAND_RIGHT, 0), SH_OK);
  ASSERT_EQ(sh_tracker_get_heading_alignment(t, &yaw), SH_OK);
  EXPECT_FLOAT_EQ(yaw, 0.0f);
  ASSERT_EQ(sh_tracker_get_segment_pose(t, SH_HAND_RIGHT, SH_SEGMENT_PALM, &p), SH_OK);
  EXPECT_LT(quat_angle_deg(p.orientation, sh_quat{0, 0, 0, 1}), 0.5);
  ASSERT_EQ(sh_tracker_reset_calibration(t, SH_HAND_RIGHT), SH_OK);
  ASSERT_EQ(sh_tracker_get_segment_pose(t, SH_HAND_RIGHT, SH_SEGMENT_PALM, &p), SH_OK);
  EXPECT_NEAR(quat_angle_deg(p.orientation, sh_quat{0, 0, 0, 1}), 30.0, 1.0);
  sh_tracker_destroy(t);
}

TEST(Calibration, FlatHandTareRemovesMountingErrors) {
  sh_source_id src;
  sh_tracker* t = settled_glove(0.0, 12.0, &src);
  double before = segment_error_deg(t, SH_SEGMENT_INDEX_PROXIMAL);
  std::printf("before tare: index_proximal off by %.2f deg\n", before);
  EXPECT_GT(before, 10.0);
  while (true) {  // drain
    sh_event e;
    if (sh_tracker_poll_event(t, &e) != SH_OK) break;
  }
  ASSERT_EQ(sh_tracker_calibrate_flat_hand(t, SH_HAND_RIGHT, 1), SH_OK)
      << sh_get_last_error_message();
  sh_event e;
  bool done = false;
  while (sh_tracker_poll_event(t, &e) == SH_OK) done |= e.type == SH_EVENT_CALIBRATION_DONE;
  EXPECT_TRUE(done);
  // Every measured segment now reads the rest pose: identity in the Y-up frame.
  for (sh_segment s : {SH_SEGMENT_PALM, SH_SEGMENT_INDEX_PROXIMAL, SH_SEGMENT_INDEX_INTERMEDIATE}) {
    sh_pose p;
    ASSERT_EQ(sh_tracker_get_segment_pose(t, SH_HAND_RIGHT, s, &p), SH_OK);
    double err = quat_angle_deg(p.orientation, sh_quat{0, 0, 0, 1});
    std::printf("after tare: %s %.3f deg from rest\n", sh_segment_name(s), err);
    EXPECT_LT(err, 0.5);
    EXPECT_LT(segment_error_deg(t, s), 1.0);
  }
  ASSERT_EQ(sh_tracker_stop(t), SH_OK);
  sh_tracker_destroy(t);
}

TEST(Calibration, SavedFileRestoresMountingsBySerialNumber) {
  sh_source_id src;
  sh_tracker* t = settled_glove(0.0, 12.0, &src);
  ASSERT_EQ(sh_tracker_calibrate_flat_hand(t, SH_HAND_RIGHT, 1), SH_OK);
  uint32_t n = 0;
  sh_channel_info ch[4] = {};
  ASSERT_EQ(sh_tracker_enumerate_channels(t, 4, &n, ch), SH_OK);
  sh_quat mount1;
  ASSERT_EQ(sh_tracker_get_mounting(t, ch[1].id, &mount1), SH_OK);
  EXPECT_GT(quat_angle_deg(mount1, sh_quat{0, 0, 0, 1}), 10.0);
  std::string path = temp_path("calib.json");
  ASSERT_EQ(sh_tracker_save_calibration(t, path.c_str()), SH_OK) << sh_get_last_error_message();
  sh_tracker_destroy(t);

  // A new tracker with the same glove (same serials) picks the offsets up.
  sh_tracker* t2 = make_tracker();
  ASSERT_EQ(sh_tracker_load_calibration(t2, path.c_str()), SH_OK) << sh_get_last_error_message();
  ASSERT_EQ(sh_tracker_add_source(
                t2, "sim:?motion=static&realtime=0&duration_s=3&mount_error_deg=12", &src),
            SH_OK);
  ASSERT_EQ(sh_tracker_enumerate_channels(t2, 4, &n, ch), SH_OK);
  sh_quat mount2;
  ASSERT_EQ(sh_tracker_get_mounting(t2, ch[1].id, &mount2), SH_OK);
  EXPECT_LT(quat_angle_deg(mount1, mount2), 1e-3);
  ASSERT_EQ(sh_tracker_start(t2), SH_OK);
  ASSERT_TRUE(wait_for_state(t2, src, SH_SOURCE_FINISHED));
  double err = segment_error_deg(t2, SH_SEGMENT_INDEX_PROXIMAL);
  std::printf("with the loaded calibration: index_proximal off by %.2f deg\n", err);
  EXPECT_LT(err, 1.0);
  sh_tracker_destroy(t2);
  std::remove(path.c_str());
}

TEST(Calibration, BadFilesAreRejectedAndNothingIsApplied) {
  sh_tracker* t = make_tracker();
  ASSERT_EQ(sh_tracker_set_heading_alignment(t, 0.25f), SH_OK);
  EXPECT_EQ(sh_tracker_load_calibration(t, "/nonexistent/dir/calib.json"), SH_ERROR_IO);
  EXPECT_NE(std::string(sh_get_last_error_message()).find("cannot open"), std::string::npos);
  const char* bad[] = {
      "not json at all",
      "[1, 2, 3]",
      "{\"format\": \"something-else\", \"version\": 1}",
      "{\"format\": \"steadyhand-calibration\", \"version\": 99}",
      "{\"format\": \"steadyhand-calibration\", \"version\": 1, \"sensors\": {\"A1\": "
      "{\"mounting_xyzw\": [0, 0]}}}",
      "{\"format\": \"steadyhand-calibration\", \"version\": 1, \"heading_alignment_rad\": \"x\"}",
      "{\"format\": \"steadyhand-calibration\", \"version\": 1, \"sensors\": {\"A1\": "
      "{\"mounting_xyzw\": [0, 0, 0, 3]}}}",
  };
  std::string path = temp_path("bad.json");
  for (const char* text : bad) {
    std::ofstream(path) << text;
    EXPECT_EQ(sh_tracker_load_calibration(t, path.c_str()), SH_ERROR_FORMAT) << text;
    float yaw;
    sh_tracker_get_heading_alignment(t, &yaw);
    EXPECT_FLOAT_EQ(yaw, 0.25f) << "a rejected file changed the heading: " << text;
  }
  std::ofstream(path) << "{\"format\": \"steadyhand-calibration\", \"version\": 99}";
  sh_tracker_load_calibration(t, path.c_str());
  EXPECT_NE(std::string(sh_get_last_error_message()).find("newer"), std::string::npos);
  EXPECT_EQ(sh_tracker_save_calibration(t, "/nonexistent/dir/out.json"), SH_ERROR_IO);
  std::remove(path.c_str());
  sh_tracker_destroy(t);
}
