// Output conventions on known poses (DESIGN.md §4).
#include <gtest/gtest.h>

#include "filter/conventions.hpp"

using namespace steadyhand;
using Eigen::Quaterniond;
using Eigen::Vector3d;

TEST(Conventions, EnuToYupMapsTheAxes) {
  const Quaterniond& c = yup_from_enu();
  EXPECT_LT((c * Vector3d(1, 0, 0) - Vector3d(1, 0, 0)).norm(), 1e-12);   // east stays +x
  EXPECT_LT((c * Vector3d(0, 1, 0) - Vector3d(0, 0, -1)).norm(), 1e-12);  // north -> -z
  EXPECT_LT((c * Vector3d(0, 0, 1) - Vector3d(0, 1, 0)).norm(), 1e-12);   // up -> +y
}

TEST(Conventions, UnityMirrorsZ) {
  Vector3d p(0.1, 1.2, -0.3);
  Vector3d u = position_from_yup(p, SH_CONVENTION_UNITY);
  EXPECT_DOUBLE_EQ(u.z(), 0.3);
  EXPECT_DOUBLE_EQ(u.x(), 0.1);
  // A yaw of +30 degrees (CCW seen from above, right-handed) is -30 degrees in Unity's
  // left-handed frame: the quaternion becomes (-x, -y, z, w).
  Quaterniond yaw(Eigen::AngleAxisd(M_PI / 6, Vector3d::UnitY()));
  Quaterniond qu = orientation_from_yup(yaw, SH_CONVENTION_UNITY);
  EXPECT_NEAR(qu.y(), -yaw.y(), 1e-12);
  EXPECT_NEAR(qu.w(), yaw.w(), 1e-12);
  // Rotating a point and then mirroring equals mirroring and then rotating with the mirrored
  // quaternion: the conversion is consistent.
  Quaterniond q(Eigen::AngleAxisd(0.7, Vector3d(0.3, -0.5, 0.8).normalized()));
  Vector3d v(0.2, -0.4, 0.9);
  Vector3d a = position_from_yup(q * v, SH_CONVENTION_UNITY);
  Vector3d b =
      orientation_from_yup(q, SH_CONVENTION_UNITY) * position_from_yup(v, SH_CONVENTION_UNITY);
  EXPECT_LT((a - b).norm(), 1e-12);
}

TEST(Conventions, RoundTrips) {
  Quaterniond q(Eigen::AngleAxisd(1.1, Vector3d(1, 2, 3).normalized()));
  Vector3d p(0.4, 0.5, 0.6);
  for (sh_convention c :
       {SH_CONVENTION_RIGHT_HANDED_Y_UP, SH_CONVENTION_UNITY, SH_CONVENTION_ENU}) {
    EXPECT_LT(rotation_angle(orientation_to_yup(orientation_from_yup(q, c), c) * q.conjugate()),
              1e-12);
    EXPECT_LT((position_to_yup(position_from_yup(p, c), c) - p).norm(), 1e-12);
  }
}

TEST(Conventions, EnuOrientationOfAFlatHandPointingNorthIsIdentityInYup) {
  // Sensor frame = OpenXR joint frame: x right, y out of the back of the hand, z toward the
  // wrist. Flat, pointing north: x -> east, y -> up, z -> south.
  Eigen::Matrix3d r;
  r.col(0) = Vector3d(1, 0, 0);
  r.col(1) = Vector3d(0, 0, 1);
  r.col(2) = Vector3d(0, -1, 0);
  Quaterniond q = orientation_from_enu(Quaterniond(r), SH_CONVENTION_RIGHT_HANDED_Y_UP);
  EXPECT_LT(rotation_angle(q), 1e-12);
}
