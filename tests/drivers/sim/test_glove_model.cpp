// The simulated glove is physically consistent: integrating its gyro reproduces its truth,
// its accelerometer reads gravity at rest, its field has the configured dip.
#include <gtest/gtest.h>

#include "drivers/sim/glove_model.hpp"
#include "filter/conventions.hpp"
#include "filter/orientation_filter.hpp"

using namespace steadyhand;
using namespace steadyhand::sim;

TEST(GloveModel, IntegratedTrueRateFollowsTheTrueOrientation) {
  for (Motion m : {Motion::SlowRotation, Motion::FastRotation, Motion::Reach, Motion::Flex}) {
    GloveConfig c;
    c.motion = m;
    GloveModel model(c);
    const double dt = 0.001;
    GloveTruth t0 = model.truth_at(0.0);
    std::array<Eigen::Quaterniond, kImuCount> q = t0.sensor_to_enu;
    for (int k = 1; k <= 10000; ++k) {  // 10 s
      GloveTruth t = model.truth_at((k - 0.5) * dt);
      for (int i = 0; i < kImuCount; ++i)
        q[i] = OrientationFilter::integrate(q[i], t.rate_body_rad_s[i], dt);
    }
    GloveTruth end = model.truth_at(10.0);
    for (int i = 0; i < kImuCount; ++i) {
      double err = rotation_angle(q[i] * end.sensor_to_enu[i].conjugate()) * 180 / M_PI;
      EXPECT_LT(err, 0.05) << kMotionNames[static_cast<int>(m)] << " imu" << i;
    }
  }
}

TEST(GloveModel, AtRestTheAccelerometerReadsGravityUpAndTheFieldHasItsDip) {
  GloveConfig c;
  c.motion = Motion::Static;
  GloveModel model(c);
  GloveTruth t = model.truth_at(5.0);
  for (int i = 0; i < kImuCount; ++i) {
    Eigen::Vector3d f_enu = t.sensor_to_enu[i] * t.specific_force_body_m_s2[i];
    EXPECT_LT((f_enu - Eigen::Vector3d(0, 0, c.gravity_m_s2)).norm(), 1e-6);
    Eigen::Vector3d b_enu = t.sensor_to_enu[i] * t.field_body_uT[i];
    double dip = std::atan2(-b_enu.z(), b_enu.head<2>().norm()) * 180 / M_PI;
    EXPECT_NEAR(dip, c.dip_deg, 1e-6);
    EXPECT_NEAR(b_enu.norm(), c.field_uT, 1e-6);
    EXPECT_LT(t.rate_body_rad_s[i].norm(), 1e-9);
  }
}

TEST(GloveModel, MeasurementsAddBiasAndNoiseReproducibly) {
  GloveConfig c;
  c.motion = Motion::Static;
  GloveModel a(c), b(c);
  GloveReading ra = a.measure(1, 3.0), rb = b.measure(1, 3.0);
  EXPECT_EQ(ra.gyro_rad_s, rb.gyro_rad_s);  // same seed, same noise
  // Over many samples the mean gyro is the bias.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int k = 0; k < 2000; ++k) mean += a.measure(2, 3.0).gyro_rad_s;
  mean /= 2000;
  EXPECT_LT((mean - c.gyro_bias_rad_s[2]).norm(), 1e-4);
}

TEST(GloveModel, FastMotionHasLinearAcceleration) {
  GloveConfig c;
  c.motion = Motion::FastMotion;
  GloveModel model(c);
  double max_dev = 0;
  for (double t = 3; t < 10; t += 0.05) {
    GloveTruth s = model.truth_at(t);
    max_dev = std::max(max_dev, std::abs(s.specific_force_body_m_s2[0].norm() - c.gravity_m_s2));
  }
  EXPECT_GT(max_dev, 3.0);
}
