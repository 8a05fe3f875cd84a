// The paper's static test (§4.1, Figs. 11 and 12) in simulated time: the glove lies still for
// five minutes, each IMU with a different gyro bias. Mode OFF drifts by the integral of the
// bias; mode PAPER keeps every segment level and on heading and estimates each bias.
#include <chrono>
#include <cstdio>
#include <thread>

#include <gtest/gtest.h>

#include "common/sim_harness.hpp"
#include "steadyhand/steadyhand.h"

using namespace steadyhand;
using namespace steadyhand::testing;

namespace {

constexpr double kDuration_s = 300.0;
constexpr double kRate_hz = 100.0;
constexpr double kDeg = M_PI / 180.0;

sim::GloveConfig static_glove() {
  sim::GloveConfig g;  // default noise (docs/simulator.md)
  g.motion = sim::Motion::Static;
  g.seed = 7;
  // The paper's three IMUs (the model holds biases for up to 16): 0.5, 1.0, 1.97 deg/s.
  g.gyro_bias_rad_s[0] = Eigen::Vector3d(0.5, 0.0, 0.0) * kDeg;
  g.gyro_bias_rad_s[1] = Eigen::Vector3d(0.0, 0.6, 0.8) * kDeg;
  g.gyro_bias_rad_s[2] = Eigen::Vector3d(-1.2, 1.2, 1.0) * kDeg;
  return g;
}

}  // namespace

TEST(StaticTest, ModeOffDriftsByTheIntegralOfTheBias) {
  sim::GloveConfig g = static_glove();
  ScenarioResult r = run_scenario(g, params_for(SH_FILTER_MODE_OFF), kDuration_s, kRate_hz, 0.0);
  for (int i = 0; i < sim::kImuCount; ++i) {
    double expected = g.gyro_bias_rad_s[i].norm() / kDeg * (kDuration_s - r.init_time_s);
    std::printf("mode OFF  imu%d: drift %.1f deg, integral of bias %.1f deg (%.1f%%)\n", i,
                r.drift_deg[i], expected, 100.0 * (r.drift_deg[i] - expected) / expected);
    EXPECT_NEAR(r.drift_deg[i], expected, 0.10 * expected) << "imu" << i;
  }
}

TEST(StaticTest, ModePaperStaysWithinHalfADegreeAndEstimatesTheBias) {
  sim::GloveConfig g = static_glove();
  // Bounds stated before the run (issue 2): inclination 0.5 deg, heading 1 deg, bias 5%.
  ScenarioResult r = run_scenario(g, params_for(SH_FILTER_MODE_PAPER), kDuration_s, kRate_hz, 0.0);
  for (int i = 0; i < sim::kImuCount; ++i) {
    const ErrorStats& e = r.error[i];
    double bias_err =
        (r.bias_estimate[i] - g.gyro_bias_rad_s[i]).norm() / g.gyro_bias_rad_s[i].norm();
    std::printf(
        "mode PAPER imu%d: inclination max %.3f deg (rms %.3f), heading max %.3f deg (rms %.3f), "
        "bias %.4f deg/s vs %.4f deg/s (error %.2f%%)\n",
        i, e.max_incl, e.rms_incl(), e.max_heading, e.rms_heading(),
        r.bias_estimate[i].norm() / kDeg, g.gyro_bias_rad_s[i].norm() / kDeg, 100.0 * bias_err);
    EXPECT_GT(e.n, 29000);
    EXPECT_LT(e.max_incl, 0.5) << "imu" << i;
    EXPECT_LT(e.max_heading, 1.0) << "imu" << i;
    EXPECT_LT(bias_err, 0.05) << "imu" << i;
  }
}

// The same test end to end: the sim: source on its own thread, faster than real time, read
// through the public API at the end of the five minutes.
TEST(StaticTest, EndToEndThroughTheTracker) {
  sh_tracker_desc desc;
  ASSERT_EQ(sh_tracker_desc_init(&desc), SH_OK);
  desc.convention = SH_CONVENTION_ENU;
  sh_tracker* t = nullptr;
  ASSERT_EQ(sh_tracker_create(&desc, &t), SH_OK);
  sh_source_id src;
  ASSERT_EQ(
      sh_tracker_add_source(
          t, "sim:?motion=static&realtime=0&duration_s=300&seed=7&bias_dps=0.5,1.0,2.0", &src),
      SH_OK)
      << sh_get_last_error_message();
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  sh_source_status st{};
  st.struct_size = sizeof(st);
  for (int i = 0; i < 6000; ++i) {
    ASSERT_EQ(sh_tracker_get_source_status(t, src, &st), SH_OK);
    if (st.state == SH_SOURCE_FINISHED) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(st.state, SH_SOURCE_FINISHED);
  uint32_t n = 0;
  sh_channel_info ch[8] = {};
  ASSERT_EQ(sh_tracker_enumerate_channels(t, 8, &n, ch), SH_OK);
  int imus = 0;
  for (uint32_t i = 0; i < n; ++i) {
    if (ch[i].kind != SH_CHANNEL_IMU) continue;
    ++imus;
    sh_channel_state s{};
    s.struct_size = sizeof(s);
    ASSERT_EQ(sh_tracker_get_channel_state(t, ch[i].id, &s), SH_OK);
    auto q = [](const sh_quat& v) { return Eigen::Quaterniond(v.w, v.x, v.y, v.z); };
    AngleError on = orientation_error(q(s.orientation), q(s.orientation_truth));
    AngleError off = orientation_error(q(s.orientation_uncorrected), q(s.orientation_truth));
    Eigen::Vector3d b(s.gyro_bias_rad_s.x, s.gyro_bias_rad_s.y, s.gyro_bias_rad_s.z);
    Eigen::Vector3d bt(s.gyro_bias_truth_rad_s.x, s.gyro_bias_truth_rad_s.y,
                       s.gyro_bias_truth_rad_s.z);
    std::printf(
        "tracker %s: after 5 min PAPER error %.3f deg, OFF error %.1f deg, bias error %.2f%%\n",
        ch[i].name, on.total_deg, off.total_deg, 100.0 * (b - bt).norm() / bt.norm());
    EXPECT_EQ(s.samples, 30001u);
    EXPECT_LT(on.inclination_deg, 0.5);
    EXPECT_LT(on.heading_deg, 1.0);
    EXPECT_GT(off.total_deg, 10.0);
    EXPECT_LT((b - bt).norm() / bt.norm(), 0.05);
  }
  EXPECT_EQ(imus, 3);
  sh_tracker_destroy(t);
}
