// The simulated glove is physically consistent: integrating its gyro reproduces its truth,
// its accelerometer reads gravity at rest, its field has the configured dip. Up to 16 IMUs a
// hand: every finger flexes, the first three IMUs do not change with the count, the index
// distal is not the skeleton's 2/3 coupling, the thumb rests as the skeleton's does.
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "base/names.hpp"
#include "drivers/sim/glove_model.hpp"
#include "filter/conventions.hpp"
#include "filter/orientation_filter.hpp"
#include "skeleton/hand_model.hpp"

using namespace steadyhand;
using namespace steadyhand::sim;

namespace {

/// The angle between each IMU's orientation integrated from its true rate over `seconds` at
/// 1 kHz and its true orientation at the end (deg).
std::vector<double> integration_errors_deg(const GloveConfig& c, int seconds = 10) {
  GloveModel model(c);
  const double dt = 0.001;
  ImuQuaternions q = model.truth_at(0.0).sensor_to_enu;
  for (int k = 1; k <= 1000 * seconds; ++k) {
    GloveTruth t = model.truth_at((k - 0.5) * dt);
    for (int i = 0; i < c.imu_count; ++i)
      q[i] = OrientationFilter::integrate(q[i], t.rate_body_rad_s[i], dt);
  }
  GloveTruth end = model.truth_at(seconds);
  std::vector<double> err;
  for (int i = 0; i < c.imu_count; ++i)
    err.push_back(rotation_angle(q[i] * end.sensor_to_enu[i].conjugate()) * 180 / M_PI);
  return err;
}

/// The flexion of `child` relative to `parent` (rad, about the segment's -x).
double flexion(const Eigen::Quaterniond& parent, const Eigen::Quaterniond& child) {
  return skeleton::flexion_angle(parent, child);
}

}  // namespace

TEST(GloveModel, IntegratedTrueRateFollowsTheTrueOrientation) {
  for (Motion m : {Motion::SlowRotation, Motion::FastRotation, Motion::Reach, Motion::Flex}) {
    GloveConfig c;
    c.motion = m;
    std::vector<double> err = integration_errors_deg(c);
    for (int i = 0; i < kImuCount; ++i) {
      EXPECT_LT(err[static_cast<size_t>(i)], 0.05)
          << kMotionNames[static_cast<int>(m)] << " imu" << i;
    }
  }
}

TEST(GloveModel, SixteenImusEachIntegrateToTheirTruth) {
  // 6 s: the lead-in and the first flex of each motion (the hand turning too in demo).
  for (Motion m : {Motion::Flex, Motion::Demo, Motion::CubeTask}) {
    for (sh_hand hand : {SH_HAND_RIGHT, SH_HAND_LEFT}) {
      if (hand == SH_HAND_LEFT && m != Motion::Demo) continue;
      GloveConfig c;
      c.motion = m;
      c.hand = hand;
      c.imu_count = kMaxImus;
      c.mount_error_deg = 5.0;
      std::vector<double> err = integration_errors_deg(c, 6);
      for (int i = 0; i < kMaxImus; ++i) {
        EXPECT_LT(err[static_cast<size_t>(i)], 0.05)
            << kMotionNames[static_cast<int>(m)] << " hand " << hand << " imu" << i;
      }
    }
  }
}

TEST(GloveModel, EveryFingerFlexesInTheMotionsThatFlex) {
  for (Motion m : {Motion::Flex, Motion::Reach, Motion::Demo, Motion::CubeTask}) {
    GloveConfig c;
    c.motion = m;
    c.imu_count = kMaxImus;
    GloveModel model(c);
    // Each phalanx's largest turn from its rest relative to the palm, over 8 s.
    const GloveTruth rest = model.truth_at(0.0);
    std::vector<double> most(kMaxImus, 0.0);
    for (double t = 0; t < 8.0; t += 0.02) {
      GloveTruth s = model.truth_at(t);
      for (int i = 1; i < kMaxImus; ++i) {
        Eigen::Quaterniond was = rest.segment_to_enu[0].conjugate() * rest.segment_to_enu[i];
        Eigen::Quaterniond is = s.segment_to_enu[0].conjugate() * s.segment_to_enu[i];
        most[static_cast<size_t>(i)] =
            std::max(most[static_cast<size_t>(i)], rotation_angle(was.conjugate() * is));
      }
    }
    for (int i = 1; i < kMaxImus; ++i) {
      EXPECT_GT(most[static_cast<size_t>(i)] * 180 / M_PI, 15.0)
          << kMotionNames[static_cast<int>(m)] << " " << segment_name(kImuSegments[i]);
    }
  }
}

TEST(GloveModel, FlexZeroKeepsEveryFingerStraight) {
  GloveConfig c;
  c.motion = Motion::Demo;  // the hand waves, the fingers would flex
  c.imu_count = kMaxImus;
  c.index_flexes = false;
  GloveModel model(c);
  GloveTruth rest = model.truth_at(0.0);
  for (double t = 0; t < 12.0; t += 0.05) {
    GloveTruth s = model.truth_at(t);
    for (int i = 1; i < kMaxImus; ++i) {
      Eigen::Quaterniond was = rest.segment_to_enu[0].conjugate() * rest.segment_to_enu[i];
      Eigen::Quaterniond is = s.segment_to_enu[0].conjugate() * s.segment_to_enu[i];
      ASSERT_LT(rotation_angle(was.conjugate() * is), 1e-9) << "imu" << i << " at " << t;
    }
    ASSERT_EQ(s.index_flexion_rad, 0.0);
  }
}

TEST(GloveModel, TheFirstThreeImusDoNotDependOnHowManyThereAre) {
  for (Motion m : {Motion::Demo, Motion::CubeTask, Motion::Shake}) {
    GloveConfig c;
    c.motion = m;
    c.seed = 42;
    c.mount_error_deg = 4.0;
    c.gyro_bias_drift_rad_s = 0.01;
    GloveConfig c16 = c;
    c16.imu_count = kMaxImus;
    GloveModel three(c), sixteen(c16);
    for (int k = 0; k < 2000; ++k) {
      double t = k * 0.005;
      GloveTruth a = three.truth_at(t), b = sixteen.truth_at(t);
      GloveReadings ra = three.measure_all(a), rb = sixteen.measure_all(b);
      for (int i = 0; i < kImuCount; ++i) {
        ASSERT_EQ(a.sensor_to_enu[i].coeffs(), b.sensor_to_enu[i].coeffs()) << i << " " << t;
        ASSERT_EQ(a.segment_to_enu[i].coeffs(), b.segment_to_enu[i].coeffs()) << i << " " << t;
        ASSERT_EQ(a.rate_body_rad_s[i], b.rate_body_rad_s[i]) << i << " " << t;
        ASSERT_EQ(a.specific_force_body_m_s2[i], b.specific_force_body_m_s2[i]) << i << " " << t;
        ASSERT_EQ(a.field_body_uT[i], b.field_body_uT[i]) << i << " " << t;
        ASSERT_EQ(ra[i].gyro_rad_s, rb[i].gyro_rad_s) << i << " " << t;  // the same noise
        ASSERT_EQ(ra[i].accel_m_s2, rb[i].accel_m_s2) << i << " " << t;
        ASSERT_EQ(ra[i].mag_uT, rb[i].mag_uT) << i << " " << t;
      }
      ASSERT_EQ(a.wrist_tracking_m, b.wrist_tracking_m);
      ASSERT_EQ(a.index_flexion_rad, b.index_flexion_rad);
      // The IMUs beyond imu_count are not there.
      ASSERT_EQ(ra[kImuCount].gyro_rad_s, Eigen::Vector3d::Zero());
      ASSERT_NE(rb[kImuCount].gyro_rad_s, Eigen::Vector3d::Zero());
    }
  }
}

TEST(GloveModel, TheIndexDistalIsNotTheTwoThirdsCoupling) {
  GloveConfig c;
  c.motion = Motion::Flex;
  c.imu_count = 4;  // ... and the index distal
  GloveModel model(c);
  double largest_gap = 0;
  for (double t = 2.5; t < 10.0; t += 0.1) {
    GloveTruth s = model.truth_at(t);
    double mcp = flexion(s.segment_to_enu[0], s.segment_to_enu[1]);
    double pip = flexion(s.segment_to_enu[1], s.segment_to_enu[2]);
    double dip = flexion(s.segment_to_enu[2], s.segment_to_enu[3]);
    EXPECT_NEAR(s.index_flexion_rad, mcp + pip, 1e-9) << t;
    if (pip < 0.3) continue;
    EXPECT_GT(dip / pip, 0.45) << t;
    EXPECT_LT(dip / pip, 0.65) << t;  // 2/3 would be the coupling
    largest_gap = std::max(largest_gap, std::abs(dip - skeleton::kDistalCoupling * pip));
  }
  EXPECT_GT(largest_gap * 180 / M_PI, 5.0);
}

TEST(GloveModel, TheThumbRestsAsTheSkeletonsDoes) {
  for (sh_hand hand : {SH_HAND_RIGHT, SH_HAND_LEFT}) {
    GloveConfig c;
    c.motion = Motion::Static;
    c.hand = hand;
    c.imu_count = kMaxImus;
    GloveModel model(c);
    GloveTruth s = model.truth_at(1.0);
    const Eigen::Quaterniond& palm = s.segment_to_enu[0];
    for (int i = 1; i < kMaxImus; ++i) {
      int seg = kImuSegments[i];
      Eigen::Quaterniond rel = palm.conjugate() * s.segment_to_enu[i];
      Eigen::Quaterniond expected = skeleton::rest_relative_to_palm(hand, seg);
      EXPECT_LT(rotation_angle(expected.conjugate() * rel), 1e-9)
          << "hand " << hand << " " << segment_name(seg);
    }
    EXPECT_LT(rotation_angle(thumb_rest_relative_to_palm(hand).conjugate() *
                             skeleton::rest_relative_to_palm(hand, SH_SEGMENT_THUMB_METACARPAL)),
              1e-12);
  }
}

TEST(GloveModel, ImuCountIsOneToSixteen) {
  GloveConfig c;
  for (int n : {0, -1, kMaxImus + 1}) {
    c.imu_count = n;
    EXPECT_THROW(GloveModel m(c), std::invalid_argument) << n;
  }
  c.imu_count = 1;
  GloveModel a(c), b(c);
  EXPECT_EQ(a.measure(5, 3.0).gyro_rad_s, b.measure(0, 3.0).gyro_rad_s);  // only the palm
}

TEST(GloveModel, AnotherNoiseStreamIsOtherNoiseOnTheSameTruth) {
  GloveConfig c;
  c.motion = Motion::Demo;
  GloveConfig other = c;
  other.noise_stream = 1;
  GloveModel a(c), b(other);
  GloveTruth ta = a.truth_at(4.0), tb = b.truth_at(4.0);
  EXPECT_EQ(ta.sensor_to_enu[1].coeffs(), tb.sensor_to_enu[1].coeffs());
  EXPECT_NE(a.measure_all(ta)[1].gyro_rad_s, b.measure_all(tb)[1].gyro_rad_s);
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
