// The sim: source with more IMUs and both hands: its options and their errors, its channels,
// and through the C API in simulated time (realtime=0, so nothing here depends on the host's
// speed) every phalanx with a channel tracked and on its truth, the others inferred.
#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "base/error.hpp"
#include "base/names.hpp"
#include "base/uri.hpp"
#include "common/api_helpers.hpp"
#include "drivers/sim/sim_driver.hpp"

using namespace steadyhand;
using namespace steadyhand::testing;

namespace {

sim::SimOptions parse(const std::string& uri) { return sim::parse_sim_options(Uri::parse(uri)); }

/// The message of the URI error `uri` raises ("" if it parses).
std::string uri_error(const std::string& uri) {
  try {
    parse(uri);
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), SH_ERROR_URI) << uri;
    return e.what();
  }
  return "";
}

/// A tracker running `uri` to its end (simulated time); the source's id in *src. The wait
/// is a bound on a hang only, generous for a sanitizer build on a loaded machine.
sh_tracker* run_to_end(const std::string& uri, sh_source_id* src) {
  sh_tracker* t = make_tracker();
  EXPECT_EQ(sh_tracker_add_source(t, uri.c_str(), src), SH_OK) << sh_get_last_error_message();
  EXPECT_EQ(sh_tracker_start(t), SH_OK);
  EXPECT_TRUE(wait_for_state(t, *src, SH_SOURCE_FINISHED, std::chrono::minutes(5)));
  return t;
}

bool tracked(const sh_pose& p) {
  return (p.flags & SH_POSE_ORIENTATION_TRACKED) && !(p.flags & SH_POSE_INFERRED);
}
bool inferred(const sh_pose& p) {
  return (p.flags & SH_POSE_INFERRED) && !(p.flags & SH_POSE_ORIENTATION_TRACKED);
}

constexpr sh_segment kFingerMetacarpals[] = {
    SH_SEGMENT_INDEX_METACARPAL, SH_SEGMENT_MIDDLE_METACARPAL, SH_SEGMENT_RING_METACARPAL,
    SH_SEGMENT_LITTLE_METACARPAL};

}  // namespace

TEST(SimSource, ImusAndHandsAreOptionsWithClearErrors) {
  sim::SimOptions one = parse("sim:");
  EXPECT_EQ(one.glove.imu_count, sim::kImuCount);
  EXPECT_FALSE(one.both_hands);
  EXPECT_EQ(one.glove.wrist_rest_m.x(), 0.0);
  sim::SimOptions both = parse("sim:?imus=16&hands=both&hand=left");
  EXPECT_EQ(both.glove.imu_count, 16);
  EXPECT_TRUE(both.both_hands);
  EXPECT_EQ(both.glove.hand, SH_HAND_LEFT);
  EXPECT_LT(both.glove.wrist_rest_m.x(), 0.0);  // the left hand on the left, the right mirrored
  // bias_dps: one value for all, or one per IMU.
  sim::SimOptions b = parse("sim:?imus=5&bias_dps=1,1,1,1,2");
  EXPECT_NEAR(b.glove.gyro_bias_rad_s[4].norm() * 180 / M_PI, 2.0, 1e-12);
  EXPECT_NEAR(parse("sim:?imus=16&bias_dps=1.5").glove.gyro_bias_rad_s[15].norm() * 180 / M_PI, 1.5,
              1e-12);

  EXPECT_NE(uri_error("sim:?imus=0").find("key 'imus'"), std::string::npos);
  EXPECT_NE(uri_error("sim:?imus=17").find("out of range"), std::string::npos);
  EXPECT_NE(uri_error("sim:?imus=two").find("not an integer"), std::string::npos);
  EXPECT_NE(uri_error("sim:?hands=three").find("one|both"), std::string::npos);
  EXPECT_NE(uri_error("sim:?imus=4&bias_dps=1,2,3").find("key 'bias_dps'"), std::string::npos);
  EXPECT_NE(uri_error("sim:?bias_dps=1,-2,3").find("out of range"), std::string::npos);
}

TEST(SimSource, BothHandsDeclareEachHandsChannelsWithUniqueSerials) {
  sh_source_id src;
  sh_tracker* t = run_to_end("sim:?hands=both&realtime=0&duration_s=0.5", &src);
  std::vector<sh_channel_info> ch = channels_of(t);
  ASSERT_EQ(ch.size(), 8u);  // per hand: three IMUs and a wrist marker
  std::set<std::string> serials;
  for (size_t i = 0; i < ch.size(); ++i) {
    sh_hand hand = i < 4 ? SH_HAND_RIGHT : SH_HAND_LEFT;
    EXPECT_EQ(ch[i].hand, hand) << ch[i].name;
    if (i % 4 == 3) {
      EXPECT_EQ(ch[i].kind, SH_CHANNEL_POSITION);
      EXPECT_EQ(ch[i].segment, SH_SEGMENT_WRIST);
      continue;
    }
    EXPECT_EQ(ch[i].kind, SH_CHANNEL_IMU);
    EXPECT_EQ(ch[i].segment, sim::kImuSegments[i % 4]);
    std::string expected = "sim imu" + std::to_string(i % 4) + " (" +
                           (hand == SH_HAND_LEFT ? "left " : "right ") +
                           segment_name(sim::kImuSegments[i % 4]) + ")";
    EXPECT_EQ(std::string(ch[i].name), expected);
    EXPECT_TRUE(serials.insert(ch[i].serial).second) << "repeated serial " << ch[i].serial;
  }
  EXPECT_EQ(std::string(ch[0].serial), "SIM1-0");  // the configured hand's, as with one hand
  EXPECT_EQ(std::string(ch[4].serial), "SIM1-L0");
  // The hands side by side: the right one on the right, the left mirrored.
  sh_pose right = segment_pose_of(t, SH_HAND_RIGHT, SH_SEGMENT_WRIST);
  sh_pose left = segment_pose_of(t, SH_HAND_LEFT, SH_SEGMENT_WRIST);
  EXPECT_NEAR(right.position_m.x, 0.15, 1e-4);
  EXPECT_NEAR(left.position_m.x, -0.15, 1e-4);
  EXPECT_NEAR(left.position_m.y, right.position_m.y, 1e-4);
  sh_tracker_destroy(t);
}

TEST(SimSource, ThirtyTwoImusTrackEveryPhalanxOfBothHandsOnItsTruth) {
  // Both hands, 16 IMUs each, at 1 kHz for 3 s of simulated time: the lead-in, then the
  // fingers flexing.
  const double rate_hz = 1000, duration_s = 3;
  sh_source_id src;
  sh_tracker* t = run_to_end(
      "sim:?imus=16&hands=both&rate_hz=1000&realtime=0&duration_s=3&motion=flex&marker=0", &src);
  std::vector<sh_channel_info> ch = channels_of(t);
  ASSERT_EQ(ch.size(), 32u);
  // One sample at 0 s and one every 1 ms up to 3 s inclusive: none lost.
  const uint64_t expected_samples = static_cast<uint64_t>(rate_hz * duration_s) + 1;
  double worst_deg = 0;
  for (size_t i = 0; i < ch.size(); ++i) {
    const sh_hand hand = i < 16 ? SH_HAND_RIGHT : SH_HAND_LEFT;
    const sh_segment segment = sim::kImuSegments[i % 16];
    ASSERT_EQ(ch[i].kind, SH_CHANNEL_IMU);
    ASSERT_EQ(ch[i].hand, hand) << ch[i].name;
    ASSERT_EQ(ch[i].segment, segment) << ch[i].name;
    sh_channel_state st = channel_state_of(t, ch[i].id);
    EXPECT_EQ(st.samples, expected_samples) << ch[i].name;
    ASSERT_TRUE(st.flags & SH_CHANNEL_HAS_TRUTH) << ch[i].name;
    sh_pose p = segment_pose_of(t, hand, segment);
    EXPECT_TRUE(tracked(p)) << ch[i].name << " flags " << p.flags;
    double err = quat_angle_deg(p.orientation, st.orientation_truth);
    EXPECT_LT(err, 2.0) << ch[i].name;
    worst_deg = std::max(worst_deg, err);
  }
  std::printf("32 channels, %llu samples each; worst phalanx %.2f deg from its truth\n",
              static_cast<unsigned long long>(expected_samples), worst_deg);
  for (sh_hand hand : {SH_HAND_RIGHT, SH_HAND_LEFT}) {
    sh_pose palm = segment_pose_of(t, hand, SH_SEGMENT_PALM);
    for (sh_segment mc : kFingerMetacarpals) {  // no channel: they follow the palm
      sh_pose p = segment_pose_of(t, hand, mc);
      EXPECT_TRUE(p.flags & SH_POSE_ORIENTATION_TRACKED) << sh_segment_name(mc);
      EXPECT_LT(quat_angle_deg(p.orientation, palm.orientation), 1e-3) << sh_segment_name(mc);
    }
  }
  sh_tracker_destroy(t);
}

TEST(SimSource, ThreeImusLeaveTheIndexDistalInferred) {
  sh_source_id src;
  sh_tracker* t =
      run_to_end("sim:?rate_hz=1000&realtime=0&duration_s=3&motion=flex&marker=0", &src);
  ASSERT_EQ(channels_of(t).size(), 3u);
  EXPECT_TRUE(tracked(segment_pose_of(t, SH_HAND_RIGHT, SH_SEGMENT_INDEX_PROXIMAL)));
  EXPECT_TRUE(tracked(segment_pose_of(t, SH_HAND_RIGHT, SH_SEGMENT_INDEX_INTERMEDIATE)));
  EXPECT_TRUE(inferred(segment_pose_of(t, SH_HAND_RIGHT, SH_SEGMENT_INDEX_DISTAL)));
  for (sh_segment s : {SH_SEGMENT_MIDDLE_PROXIMAL, SH_SEGMENT_MIDDLE_DISTAL,
                       SH_SEGMENT_THUMB_METACARPAL, SH_SEGMENT_THUMB_DISTAL}) {
    EXPECT_TRUE(inferred(segment_pose_of(t, SH_HAND_RIGHT, s))) << sh_segment_name(s);
  }
  sh_tracker_destroy(t);
}
