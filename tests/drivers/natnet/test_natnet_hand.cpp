// Position in the hand: an emulated Motive streams the simulated glove's wrist; the simulated
// IMUs give the orientations; the tracker places every segment from the optical wrist plus
// the bone lengths, matches optical and IMU samples by time, holds the position when the
// marker is occluded (stale, then not tracked; never at the origin), and aligns heading to
// the rigid body.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "common/api_helpers.hpp"
#include "natnet/natnet_emulator.hpp"
#include "natnet/natnet_glove_scene.hpp"

using namespace steadyhand;
using namespace steadyhand::testing;
using natnet_emu::Emulator;
using natnet_emu::EmulatorConfig;
using natnet_emu::Ver;

namespace {

Emulator make_emulator(Ver v, sim::Motion motion) {
  EmulatorConfig c;
  c.command_port = 0;
  c.data_port = 0;
  c.natnet_version = v;
  sim::GloveConfig g;
  g.motion = motion;
  c.pose = natnet_emu::make_glove_pose(g);
  return Emulator(c);
}

double dist(const sh_vec3& a, const std::array<double, 3>& b) {
  return std::sqrt(std::pow(a.x - b[0], 2) + std::pow(a.y - b[1], 2) + std::pow(a.z - b[2], 2));
}
double dist(const sh_vec3& a, const sh_vec3& b) {
  return std::sqrt(std::pow(a.x - b.x, 2) + std::pow(a.y - b.y, 2) + std::pow(a.z - b.z, 2));
}

/// Adds the optical wrist (bound to the right wrist) and the simulated IMUs (no sim marker).
sh_source_id add_glove(sh_tracker* t, const Emulator& emu, const char* imu_motion,
                       sh_source_id* imu) {
  std::string uri = "natnet://127.0.0.1:" + std::to_string(emu.command_port()) +
                    "?rigid_body=Hand&hand=right&timeout_s=1";
  sh_source_id src = SH_INVALID_ID;
  EXPECT_EQ(sh_tracker_add_source(t, uri.c_str(), &src), SH_OK) << sh_get_last_error_message();
  std::string sim = std::string("sim:?marker=0&rate_hz=200&motion=") + imu_motion;
  EXPECT_EQ(sh_tracker_add_source(t, sim.c_str(), imu), SH_OK) << sh_get_last_error_message();
  return src;
}

void wrist_and_fingers_follow_the_marker(Ver v) {
  Emulator emu = make_emulator(v, sim::Motion::Demo);
  emu.start();
  sh_tracker* t = make_tracker();
  sh_source_id imu;
  sh_source_id src = add_glove(t, emu, "flex", &imu);
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  ASSERT_TRUE(wait_until([&] {
    sh_pose w;
    sh_tracker_get_segment_pose(t, SH_HAND_RIGHT, SH_SEGMENT_WRIST, &w);
    return (w.flags & SH_POSE_POSITION_TRACKED) && (w.flags & SH_POSE_ORIENTATION_VALID);
  }));
  // Measure while the scripted hand moves (the script is still for its first 2 s).
  while (static_cast<double>(sh_get_time_ns() - emu.start_ns()) * 1e-9 < 2.5) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  double max_err = 0, max_geom = 0;
  std::vector<double> errors;
  int n = 0;
  auto end = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  uint64_t last_seq = 0;
  while (std::chrono::steady_clock::now() < end) {
    sh_hand_pose hp;
    ASSERT_EQ(sh_tracker_get_hand_pose(t, SH_HAND_RIGHT, &hp), SH_OK);
    const sh_pose& wrist = hp.segments[SH_SEGMENT_WRIST];
    const sh_pose& palm = hp.segments[SH_SEGMENT_PALM];
    if (wrist.sequence == last_seq) continue;
    last_seq = wrist.sequence;
    ASSERT_TRUE(wrist.flags & SH_POSE_POSITION_TRACKED);
    // The wrist is the optical position at the palm sample's time (time matching).
    double scene_t = static_cast<double>(palm.timestamp_ns - emu.start_ns()) * 1e-9;
    double e = dist(wrist.position_m, emu.truth_at(scene_t).position_m);
    errors.push_back(e);
    max_err = std::max(max_err, e);
    // The index chain is laid out from the wrist by the bone lengths.
    for (auto [a, b] : {std::pair{SH_SEGMENT_INDEX_PROXIMAL, SH_SEGMENT_INDEX_INTERMEDIATE},
                        std::pair{SH_SEGMENT_INDEX_INTERMEDIATE, SH_SEGMENT_INDEX_DISTAL},
                        std::pair{SH_SEGMENT_INDEX_DISTAL, SH_SEGMENT_INDEX_TIP}}) {
      float len;
      ASSERT_EQ(sh_tracker_get_bone_length(t, SH_HAND_RIGHT, a, &len), SH_OK);
      max_geom = std::max(
          max_geom, std::abs(dist(hp.segments[a].position_m, hp.segments[b].position_m) - len));
    }
    ++n;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::sort(errors.begin(), errors.end());
  double p99 = errors.empty() ? 1.0 : errors[errors.size() * 99 / 100];
  std::printf(
      "NatNet %d.%d + sim IMUs: %d hand reads, wrist vs emulator truth p50 %.3f mm, p99 %.3f mm, "
      "max %.3f mm; bone-length residual max %.4f mm\n",
      v[0], v[1], n, errors.empty() ? 0 : errors[errors.size() / 2] * 1e3, p99 * 1e3, max_err * 1e3,
      max_geom * 1e3);
  EXPECT_GT(n, 50);
  // Within 1 mm. A frame the emulator sends late on a loaded machine (the position is then
  // held, not extrapolated far) can exceed it once; the maximum is printed above.
  EXPECT_LT(p99, 0.001);
  EXPECT_LT(max_err, 0.005);
  EXPECT_LT(max_geom, 1e-5);
  EXPECT_EQ(status_of(t, src).state, SH_SOURCE_CONNECTED);
  sh_tracker_destroy(t);
}

}  // namespace

TEST(NatNetHand, WristAndFingersFollowTheMarker41) {
  wrist_and_fingers_follow_the_marker(Ver{4, 1, 0, 0});
}
TEST(NatNetHand, WristAndFingersFollowTheMarker31) {
  wrist_and_fingers_follow_the_marker(Ver{3, 1, 0, 0});
}

TEST(NatNetHand, OcclusionHoldsThenLosesThenResumes) {
  Emulator emu = make_emulator(Ver{4, 1, 0, 0}, sim::Motion::Demo);
  emu.start();
  sh_tracker* t = make_tracker();
  ASSERT_EQ(sh_tracker_set_timeouts(t, 0.1, 0.5), SH_OK);
  sh_source_id imu;
  add_glove(t, emu, "static", &imu);
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  auto wrist = [&] {
    sh_pose w;
    EXPECT_EQ(sh_tracker_get_segment_pose(t, SH_HAND_RIGHT, SH_SEGMENT_WRIST, &w), SH_OK);
    return w;
  };
  ASSERT_TRUE(wait_until([&] { return (wrist().flags & SH_POSE_POSITION_TRACKED) != 0; }));
  emu.set_occluded(true);
  auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(
      wait_until([&] { return (wrist().flags & SH_POSE_STALE) != 0; }, std::chrono::seconds(3)));
  sh_pose stale = wrist();
  double stale_after = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(stale.flags & SH_POSE_POSITION_TRACKED);  // held and flagged, still counted tracked
  ASSERT_TRUE(wait_until([&] { return (wrist().flags & SH_POSE_POSITION_TRACKED) == 0; },
                         std::chrono::seconds(3)));
  sh_pose lost = wrist();
  double lost_after = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "occluded: stale after %.2f s, not tracked after %.2f s; held at (%.3f, %.3f, %.3f)\n",
      stale_after, lost_after, lost.position_m.x, lost.position_m.y, lost.position_m.z);
  EXPECT_TRUE(lost.flags & SH_POSE_POSITION_VALID);
  EXPECT_LT(dist(lost.position_m, stale.position_m),
            0.02);  // held where last seen (IMU still moves it a little)
  EXPECT_GT(std::abs(lost.position_m.y), 0.5f);         // never at the origin
  EXPECT_TRUE(lost.flags & SH_POSE_ORIENTATION_VALID);  // the IMUs still give orientation
  emu.set_occluded(false);
  ASSERT_TRUE(wait_until(
      [&] {
        sh_pose w = wrist();
        return (w.flags & SH_POSE_POSITION_TRACKED) && !(w.flags & SH_POSE_STALE);
      },
      std::chrono::seconds(3)));
  sh_tracker_destroy(t);
}

TEST(NatNetHand, HeadingAlignsToTheRigidBody) {
  // The IMUs' magnetic north is 30 degrees from the optical frame's forward (-Z): the optical
  // scene has the hand pointing along -Z, the simulated IMUs see it at heading 30 degrees.
  Emulator emu = make_emulator(Ver{4, 1, 0, 0}, sim::Motion::Static);
  emu.start();
  sh_tracker* t = make_tracker();
  sh_source_id imu;
  add_glove(t, emu, "static&heading_deg=30", &imu);
  EXPECT_EQ(sh_tracker_align_heading_to_rigid_body(t, SH_HAND_RIGHT), SH_ERROR_INVALID_STATE);
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  ASSERT_TRUE(wait_until([&] {
    sh_pose w;
    sh_tracker_get_segment_pose(t, SH_HAND_RIGHT, SH_SEGMENT_WRIST, &w);
    return (w.flags & SH_POSE_POSITION_TRACKED) && (w.flags & SH_POSE_ORIENTATION_VALID);
  }));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  sh_pose before;
  ASSERT_EQ(sh_tracker_get_segment_pose(t, SH_HAND_RIGHT, SH_SEGMENT_PALM, &before), SH_OK);
  ASSERT_EQ(sh_tracker_align_heading_to_rigid_body(t, SH_HAND_RIGHT), SH_OK)
      << sh_get_last_error_message();
  float yaw;
  ASSERT_EQ(sh_tracker_get_heading_alignment(t, &yaw), SH_OK);
  sh_pose after;
  ASSERT_EQ(sh_tracker_get_segment_pose(t, SH_HAND_RIGHT, SH_SEGMENT_PALM, &after), SH_OK);
  double err_before = quat_angle_deg(before.orientation, sh_quat{0, 0, 0, 1});
  double err_after = quat_angle_deg(after.orientation, sh_quat{0, 0, 0, 1});
  std::printf("heading alignment %.2f deg; palm vs rigid body %.2f deg before, %.2f deg after\n",
              yaw * 180 / M_PI, err_before, err_after);
  EXPECT_NEAR(yaw * 180 / M_PI, -30.0, 1.0);
  EXPECT_GT(err_before, 25.0);
  EXPECT_LT(err_after, 1.0);
  sh_tracker_destroy(t);
}
