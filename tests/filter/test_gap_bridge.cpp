// The rotation across a sample gap (filter/gap_bridge.hpp): the slope read at either end of
// the samples, and the Hermite re-integration against the trapezoid it replaces.
#include <cmath>

#include <gtest/gtest.h>

#include "filter/gap_bridge.hpp"
#include "filter/paper_equations.hpp"

using namespace steadyhand;
using Eigen::Quaterniond;
using Eigen::Vector3d;

namespace {

double angle_deg(const Quaterniond& a, const Quaterniond& b) {
  double c = std::min(1.0, std::abs(a.dot(b)));
  return 2.0 * std::acos(c) * 180.0 / M_PI;
}

/// A rate that changes along a smooth curve (a hand starting to turn): axis turning too.
Vector3d rate_at(double t) {
  return Vector3d(3.0 * std::sin(2 * M_PI * 1.3 * t), 2.0 * std::cos(2 * M_PI * 0.9 * t),
                  1.5 * t * t);
}

/// The rotation from t0 to t1 along rate_at, integrated finely.
Quaterniond true_rotation(double t0, double t1) {
  const int n = 20000;
  double h = (t1 - t0) / n;
  Quaterniond q = Quaterniond::Identity();
  for (int i = 0; i < n; ++i) q = q * paper::exp_pure(0.5 * h * rate_at(t0 + (i + 0.5) * h));
  return q.normalized();
}

}  // namespace

TEST(RateSlope, IsExactForARateQuadraticInTime) {
  for (double rate_hz : {50.0, 100.0, 800.0}) {
    auto w = [](double t) { return Vector3d(1 + 2 * t + 3 * t * t, -t * t, 0.5); };
    auto dw = [](double t) { return Vector3d(2 + 6 * t, -2 * t, 0.0); };
    RateSlope s;
    double dt = 1.0 / rate_hz, t = 0;
    s.restart(w(t));
    EXPECT_FALSE(s.valid());
    int n = 0;
    while (!s.valid()) {
      t += dt;
      s.add(w(t), dt);
      ++n;
    }
    // Three points at least kSpan_s apart: never before twice the span.
    EXPECT_GE(t + 1e-12, 2 * RateSlope::kSpan_s) << rate_hz;
    EXPECT_LT((s.slope_oldest() - dw(0)).norm(), 1e-9) << rate_hz;
    EXPECT_LT((s.slope_latest() - dw(t)).norm(), 1e-9) << rate_hz;
    for (int i = 0; i < 7; ++i) {
      t += dt;
      s.add(w(t), dt);
    }
    EXPECT_LT((s.slope_latest() - dw(t)).norm(), 1e-9) << rate_hz;
  }
}

TEST(HermiteGap, RecoversTheRotationTheTrapezoidMisses) {
  // Gaps of 50-200 ms along a changing rate; the slopes as the samples around it give them.
  for (double gap_s : {0.05, 0.1, 0.2}) {
    double t0 = 0.31, t1 = t0 + gap_s, dt = 0.01;
    RateSlope before;
    for (double t = t0 - 0.06; t <= t0 + 1e-9; t += dt) before.add(rate_at(t), dt);
    RateSlope after;
    after.restart(rate_at(t1));
    for (double t = t1 + dt; !after.valid(); t += dt) after.add(rate_at(t), dt);
    ASSERT_TRUE(before.valid());
    Quaterniond truth = true_rotation(t0, t1);
    Quaterniond hermite = hermite_gap_rotation(rate_at(t0), before.slope_latest(), rate_at(t1),
                                               after.slope_oldest(), gap_s);
    Quaterniond trapezoid = paper::exp_pure(0.25 * gap_s * (rate_at(t0) + rate_at(t1)));
    double e_h = angle_deg(hermite, truth), e_t = angle_deg(trapezoid, truth);
    EXPECT_LT(e_h, 0.25 * e_t + 0.01)
        << "gap " << gap_s << ": hermite " << e_h << " deg, trapezoid " << e_t;
    if (gap_s >= 0.2) {
      EXPECT_GT(e_t, 1.0) << "the case must be one the trapezoid misses";
    }
  }
}

TEST(HermiteGap, ImplausibleSlopesCannotSwingTheRotation) {
  // At rest on both sides of the gap, slopes read through an impact: the rate inside swings
  // no further than the rates that bound it, so the rotation stays none.
  Quaterniond q = hermite_gap_rotation(Vector3d::Zero(), Vector3d(4e4, 0, 0), Vector3d::Zero(),
                                       Vector3d(0, -3e4, 1e4), 0.15);
  EXPECT_LT(angle_deg(q, Quaterniond::Identity()), 1e-9);
  // Moving: the departure from the trapezoid's straight rate is bounded by the end rates.
  Vector3d w(1.0, 0, 0);
  Quaterniond wild = hermite_gap_rotation(w, Vector3d(0, 5e4, 0), w, Vector3d(0, -5e4, 0), 0.2);
  Quaterniond straight = paper::exp_pure(0.5 * 0.2 * w);
  // |departure| <= |w| over the gap: at most 0.2 rad of extra rotation.
  EXPECT_LT(angle_deg(wild, straight), 0.2 * 180 / M_PI + 1e-6);
}
