// The paper's equations one by one (DESIGN.md §1, Eqs. 2-16), on random inputs.
#include <random>

#include <gtest/gtest.h>

#include "base/error.hpp"
#include "filter/conventions.hpp"
#include "filter/filter_params_map.hpp"
#include "filter/orientation_filter.hpp"

using namespace steadyhand;
using Eigen::Quaterniond;
using Eigen::Vector3d;

namespace {

std::mt19937 rng(1234);

Quaterniond random_q() {
  std::normal_distribution<double> n;
  Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized();
}

Vector3d random_v(double scale) {
  std::normal_distribution<double> n;
  return Vector3d(n(rng), n(rng), n(rng)) * scale;
}

double angle_between(const Quaterniond& a, const Quaterniond& b) {
  return rotation_angle(a * b.conjugate());
}

}  // namespace

TEST(Eq4Integration, ConstantRateMatchesTheClosedForm) {
  for (int trial = 0; trial < 100; ++trial) {
    Quaterniond q0 = random_q();
    Vector3d w = random_v(2.0);  // rad/s, body frame
    const double dt = 0.005;
    const int steps = 400;
    Quaterniond q = q0;
    for (int i = 0; i < steps; ++i) q = OrientationFilter::integrate(q, w, dt);
    // Closed form: q(t) = q0 (x) exp(1/2 w t) for a constant body rate.
    double T = dt * steps;
    Quaterniond expected = q0 * Quaterniond(Eigen::AngleAxisd(w.norm() * T, w.normalized()));
    EXPECT_LT(angle_between(q, expected), 1e-9) << "trial " << trial;
  }
}

TEST(Eq3Integration, ZeroRateKeepsTheOrientation) {
  Quaterniond q0 = random_q();
  Quaterniond q = OrientationFilter::integrate(q0, Vector3d::Zero(), 0.01);
  EXPECT_LT(angle_between(q, q0), 1e-12);
}

TEST(Eq5Prediction, RotatesTheEarthReferenceIntoTheSensorFrame) {
  for (int trial = 0; trial < 100; ++trial) {
    Quaterniond q = random_q();
    Vector3d ref = random_v(10.0);
    Vector3d p = OrientationFilter::predict(q, ref);
    // v_earth = q v_body q*, so the body-frame view of ref is q* ref q = R^T ref.
    EXPECT_LT((p - q.toRotationMatrix().transpose() * ref).norm(), 1e-9);
  }
}

TEST(Eq6to9GravityCorrection, CorrectedOrientationPredictsTheMeasuredGravity) {
  // On random inputs the gravity predicted by q_GA equals a0/|a0| within 1e-6.
  const Vector3d a_int(0, 0, 9.81);
  for (int trial = 0; trial < 1000; ++trial) {
    Quaterniond q_g = random_q();
    Vector3d a0 = random_v(9.81);
    Quaterniond dq = OrientationFilter::correction(a0, OrientationFilter::predict(q_g, a_int));
    EXPECT_NEAR(dq.norm(), 1.0, 1e-12);
    Quaterniond q_ga = q_g * dq;  // Eq. 9
    Vector3d predicted = OrientationFilter::predict(q_ga, a_int);
    EXPECT_LT((predicted.normalized() - a0.normalized()).norm(), 1e-6) << "trial " << trial;
  }
}

TEST(Eq7and8Correction, IsTheShortestRotationAndIdentityWhenAligned) {
  Vector3d v(0.3, -1.2, 9.7);
  Quaterniond same = OrientationFilter::correction(v, 2.0 * v);
  EXPECT_LT(rotation_angle(same), 1e-9);
  // Perpendicular vectors: a 90 degree correction about their common normal.
  Quaterniond perp = OrientationFilter::correction(Vector3d::UnitX(), Vector3d::UnitY());
  EXPECT_NEAR(rotation_angle(perp), M_PI / 2, 1e-9);
  EXPECT_LT((perp.vec().normalized() - Vector3d::UnitZ()).norm(), 1e-9);
  // Degenerate input (a zero vector): identity, not NaN.
  Quaterniond zero = OrientationFilter::correction(Vector3d::Zero(), v);
  EXPECT_TRUE(zero.coeffs().allFinite());
  EXPECT_LT(rotation_angle(zero), 1e-12);
}

TEST(Eq10to14MagneticCorrection, CorrectedOrientationPredictsTheMeasuredField) {
  const Vector3d m_int(0, 24.0, -41.6);
  for (int trial = 0; trial < 1000; ++trial) {
    Quaterniond q_g = random_q();
    Vector3d m0 = random_v(45.0);
    Quaterniond q_gm =
        q_g * OrientationFilter::correction(m0, OrientationFilter::predict(q_g, m_int));
    Vector3d predicted = OrientationFilter::predict(q_gm, m_int);
    EXPECT_LT((predicted.normalized() - m0.normalized()).norm(), 1e-6);
  }
}

TEST(Eq15and16Slerp, EndpointsAndMidpoint) {
  for (int trial = 0; trial < 100; ++trial) {
    Quaterniond gm = random_q();
    Quaterniond ga = random_q();
    EXPECT_LT(angle_between(OrientationFilter::slerp(gm, ga, 1.0), ga), 1e-9);  // alpha = 1: q_GA
    EXPECT_LT(angle_between(OrientationFilter::slerp(gm, ga, 0.0), gm), 1e-9);  // alpha = 0: q_GM
    Quaterniond mid = OrientationFilter::slerp(gm, ga, 0.5);
    EXPECT_NEAR(angle_between(mid, gm), angle_between(mid, ga), 1e-9);
    EXPECT_NEAR(angle_between(mid, gm) * 2, angle_between(gm, ga), 1e-9);
  }
}

TEST(Eq15and16Slerp, TakesTheShorterArcForNegatedQuaternions) {
  Quaterniond a = random_q();
  Quaterniond b = a;
  b.coeffs() = -b.coeffs();  // the same rotation
  EXPECT_LT(rotation_angle(OrientationFilter::slerp(a, b, 0.5) * a.conjugate()), 1e-9);
}

TEST(Initialisation, TriadGivesEnuWithHeadingFromMagneticNorth) {
  for (int trial = 0; trial < 100; ++trial) {
    Quaterniond truth = random_q();  // sensor -> ENU
    Vector3d g_enu(0, 0, 9.81);
    Vector3d b_enu(0, 20.0, -40.0);  // north and down
    Vector3d a = truth.conjugate() * g_enu;
    Vector3d m = truth.conjugate() * b_enu;
    Quaterniond q = OrientationFilter::orientation_from_vectors(a, &m);
    EXPECT_LT(angle_between(q, truth), 1e-9);
  }
}

TEST(Eq2Bias, ConstantBiasIsRecoveredWithin5PercentUnderDefaultNoise) {
  // A still sensor with a constant bias and the simulator's default gyro noise.
  std::normal_distribution<double> n;
  for (double bias_dps : {0.5, 1.0, 2.0}) {
    sh_filter_params p = default_abi_filter_params();
    p.mode = SH_FILTER_MODE_PAPER;  // the paper's Eq. 2 estimator
    OrientationFilter f(filter_params_from_abi(p));
    Vector3d bias = Vector3d(1, -2, 0.5).normalized() * bias_dps * M_PI / 180.0;
    Vector3d a(0.5, 0.2, 9.79);
    a = a.normalized() * 9.81;
    Vector3d m(10, 20, -40);
    for (int i = 0; i < 1000; ++i) {  // 10 s at 100 Hz
      Vector3d g = bias + Vector3d(n(rng), n(rng), n(rng)) * 0.0012;
      f.update(g, a + Vector3d(n(rng), n(rng), n(rng)) * 0.01, &m, 0.01);
    }
    ASSERT_TRUE(f.bias_valid());
    double rel = (f.bias() - bias).norm() / bias.norm();
    std::printf("bias %.1f deg/s recovered with relative error %.3f%%\n", bias_dps, 100 * rel);
    EXPECT_LT(rel, 0.05);
  }
}

TEST(Eq2Bias, PaperWindowMeanUsesOnlyTheLastWindow) {
  sh_filter_params p = default_abi_filter_params();
  p.mode = SH_FILTER_MODE_PAPER;
  p.bias_average = SH_BIAS_AVERAGE_WINDOW;
  OrientationFilter f(filter_params_from_abi(p));
  Vector3d a(0, 0, 9.81), m(0, 20, -40);
  // 1 s with bias b1, then 0.5 s with bias b2 (both "still"): the window mean is b2 only.
  Vector3d b1(0.02, 0, 0), b2(0, 0.03, 0);
  for (int i = 0; i < 100; ++i) f.update(b1, a, &m, 0.01);
  for (int i = 0; i < 50; ++i) f.update(b2, a, &m, 0.01);
  EXPECT_LT((f.bias() - b2).norm(), 1e-9);
}

TEST(Eq2Bias, MotionEndsTheStillRunAndKeepsTheLastEstimate) {
  sh_filter_params p = default_abi_filter_params();
  p.mode = SH_FILTER_MODE_PAPER;
  OrientationFilter f(filter_params_from_abi(p));
  Vector3d a(0, 0, 9.81), m(0, 20, -40);
  Vector3d b(0.01, 0.0, 0.0);
  for (int i = 0; i < 100; ++i) f.update(b, a, &m, 0.01);
  ASSERT_TRUE(f.bias_valid());
  f.update(Vector3d(2.0, 0, 0), a, &m, 0.01);  // fast rotation: not still
  EXPECT_FALSE(f.still());
  EXPECT_LT((f.bias() - b).norm(), 1e-12);
}

TEST(ModeOff, IntegratesOnlyAndNeverEstimatesBias) {
  sh_filter_params p = default_abi_filter_params();
  p.mode = SH_FILTER_MODE_OFF;
  OrientationFilter f(filter_params_from_abi(p));
  Vector3d a(0, 0, 9.81), m(0, 20, -40);
  Vector3d b(0.0, 0.0, 0.01);
  for (int i = 0; i < 1100; ++i) f.update(b, a, &m, 0.01);  // 11 s
  EXPECT_FALSE(f.bias_valid());
  // Initialised after 0.25 s, then ~10.75 s of integration at 0.01 rad/s about z.
  double drift = rotation_angle(f.orientation_enu());
  EXPECT_NEAR(drift, 0.01 * (11.0 - 0.25), 0.002);
}

TEST(Params, InvalidParameterIsNamed) {
  sh_filter_params p = default_abi_filter_params();
  p.alpha_still = 1.5f;
  try {
    OrientationFilter f(filter_params_from_abi(p));
    FAIL() << "accepted alpha_still = 1.5";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), SH_ERROR_INVALID_ARGUMENT);
    EXPECT_NE(std::string(e.what()).find("alpha_still"), std::string::npos);
  }
}

// The window is a running estimate, not a fixed sample buffer: 10 s at 500 Hz (5000 samples,
// more than the 4096 the old buffer held) is averaged over the last 10 s.
TEST(Eq2Bias, WindowOfTenSecondsAt500HzAveragesTheWholeWindow) {
  BiasEstimatorParams p;
  p.window_average = true;
  p.window_s = 10.0;
  BiasEstimator b(p);
  const double dt = 1.0 / 500.0;
  // 30 s still, the bias ramping: the last 10 s average is the ramp's value at t = 25 s.
  auto bias_at = [](double t) { return Vector3d(0.001 * t, -0.0005 * t, 0.0002 * t); };
  Vector3d g(0, 0, 9.81);
  for (int k = 1; k <= 15000; ++k) b.update(bias_at(k * dt), g, nullptr, dt, true);
  ASSERT_TRUE(b.valid());
  Vector3d expected = bias_at(25.0);
  // Within one block (10 s / 32) of the window's length: 0.16 s of the ramp.
  EXPECT_LT((b.bias() - expected).norm(), 0.16 * Vector3d(0.001, -0.0005, 0.0002).norm() + 1e-9)
      << b.bias().transpose() << " vs " << expected.transpose();
  // The run mean would be the value at 15 s: clearly different.
  EXPECT_GT((b.bias() - bias_at(15.0)).norm(), 0.005);
}

// IMPROVED's drift model: a bias measured at two still runs 20 s apart is followed at its rate
// of change during the motion after them, for no longer than those 20 s; PAPER keeps the last
// estimate (Eq. 2 alone).
namespace {
struct DriftRun {
  Vector3d bias_run_end;       ///< the estimate at the end of the second still run
  Vector3d bias_after_motion;  ///< the estimate 10 s into the motion after the second run
  Vector3d bias_long_after;    ///< ... 40 s into it (past the 20 s the rate was measured over)
};
DriftRun run_drift(bool refine, const Vector3d& b1, const Vector3d& b2) {
  BiasEstimatorParams p;
  p.refine = refine;
  p.refine_tau_s = 1.0;
  BiasEstimator est(p);
  const double dt = 0.01;
  Vector3d g(0, 0, 9.81);
  Vector3d moving(0.5, 0, 0);  // a rotation: never still
  auto run = [&](const Vector3d& rate, double s) {
    for (int k = 0; k < static_cast<int>(s / dt + 0.5); ++k) est.update(rate, g, nullptr, dt, true);
  };
  run(b1, 4.0);  // still, run middle at 2 s
  run(moving, 18.0);
  run(b2, 4.0);  // still, run middle at 24 s: 22 s after the first
  DriftRun r;
  r.bias_run_end = est.bias();
  run(moving, 10.0);
  r.bias_after_motion = est.bias();
  run(moving, 30.0);
  r.bias_long_after = est.bias();
  return r;
}
}  // namespace

TEST(BiasDrift, ImprovedFollowsTheRateMeasuredBetweenStillRuns) {
  const double deg = M_PI / 180.0;
  Vector3d b1(0.5 * deg, 0, 0), b2(0.5 * deg + 0.44 * deg, -0.22 * deg, 0);  // 0.02, -0.01 deg/s^2
  DriftRun r = run_drift(true, b1, b2);
  // 10 s into the motion the estimate has moved by 10 s of the rate measured between the two
  // runs' means (22 s apart); then by the 22 s the rate was measured over, and no further.
  Vector3d rate = (b2 - b1) / 22.0;
  Vector3d expected = r.bias_run_end + rate * 10.0;
  EXPECT_LT((r.bias_after_motion - expected).norm(), 1e-3 * deg)
      << r.bias_after_motion.transpose() / deg << " vs " << expected.transpose() / deg;
  Vector3d held = r.bias_run_end + rate * 22.0;
  EXPECT_LT((r.bias_long_after - held).norm(), 1e-3 * deg)
      << r.bias_long_after.transpose() / deg << " vs " << held.transpose() / deg;
}

TEST(BiasDrift, ApparentDriftFasterThanAGyroCanIsLimited) {
  // Two runs 1 deg/s apart within 22 s (0.045 deg/s^2) are a warm-up; 5 deg/s apart (0.23
  // deg/s^2) is motion taken for stillness, and moves the estimate at most 0.1 deg/s per s.
  const double deg = M_PI / 180.0;
  Vector3d b1(0, 0, 0), b2(0, 0, 5.0 * deg);
  DriftRun r = run_drift(true, b1, b2);
  double moved = (r.bias_long_after - r.bias_run_end).norm();
  double span_s = 22.0 + 0.5;  // the second run is still from 1 s in (the steady-run escape)
  EXPECT_LE(moved, kMaxBiasDrift_rad_s2 * span_s + 1e-9);
  EXPECT_GT(moved, 0.9 * kMaxBiasDrift_rad_s2 * 22.0);
}

TEST(BiasDrift, PaperKeepsTheLastEstimate) {
  const double deg = M_PI / 180.0;
  Vector3d b1(0.5 * deg, 0, 0), b2(0.9 * deg, 0, 0);
  DriftRun r = run_drift(false, b1, b2);
  EXPECT_LT((r.bias_run_end - b2).norm(), 1e-9);
  EXPECT_LT((r.bias_after_motion - b2).norm(), 1e-9);
  EXPECT_LT((r.bias_long_after - b2).norm(), 1e-9);
}

TEST(Params, TenSecondWindowIsAccepted) {
  sh_filter_params p = default_abi_filter_params();
  p.bias_window_s = 10.0f;
  p.bias_average = SH_BIAS_AVERAGE_WINDOW;
  EXPECT_NO_THROW(validate_filter_params(p));
}

// The filter's own parameter struct and the ABI's defaults are one set of numbers: a filter
// made with FilterParams{} is the filter sh_filter_create makes with the defaults.
TEST(Params, TheFiltersOwnDefaultsAreTheAbisDefaults) {
  FilterParams a = filter_params_from_abi(default_abi_filter_params());
  FilterParams b;
  EXPECT_EQ(a.mode, b.mode);
  EXPECT_EQ(a.earth_frame, b.earth_frame);
  EXPECT_EQ(a.bias.window_average, b.bias.window_average);
  EXPECT_EQ(a.bias.refine, b.bias.refine);
  const double pairs[][2] = {{a.gravity_m_s2, b.gravity_m_s2},
                             {a.init_timeout_s, b.init_timeout_s},
                             {a.bias.window_s, b.bias.window_s},
                             {a.bias.still_gyro_rad_s, b.bias.still_gyro_rad_s},
                             {a.bias.still_accel_m_s2, b.bias.still_accel_m_s2},
                             {a.bias.gravity_m_s2, b.bias.gravity_m_s2},
                             {a.bias.refine_tau_s, b.bias.refine_tau_s},
                             {a.alpha_still, b.alpha_still},
                             {a.alpha_moving, b.alpha_moving},
                             {a.stillness_gyro_scale_rad_s, b.stillness_gyro_scale_rad_s},
                             {a.stillness_accel_scale_m_s2, b.stillness_accel_scale_m_s2},
                             {a.tilt_tau_s, b.tilt_tau_s},
                             {a.heading_tau_s, b.heading_tau_s},
                             {a.acc_lowpass_tau_s, b.acc_lowpass_tau_s},
                             {a.motion_bias_tau_s, b.motion_bias_tau_s},
                             {a.shock_m_s2, b.shock_m_s2},
                             {a.shock_hold_max_s, b.shock_hold_max_s},
                             {a.mag_norm_tolerance, b.mag_norm_tolerance},
                             {a.mag_dip_tolerance_rad, b.mag_dip_tolerance_rad},
                             {a.mag_adopt_after_s, b.mag_adopt_after_s},
                             {a.still_gain_boost, b.still_gain_boost}};
  for (size_t i = 0; i < sizeof pairs / sizeof pairs[0]; ++i) {
    // The ABI holds floats: equal to the float of the filter's default.
    EXPECT_EQ(pairs[i][0], static_cast<double>(static_cast<float>(pairs[i][1]))) << "field " << i;
  }
}
