// What the demo's hand looks like: measured and inferred segments in different colours on the
// same shapes, the drawing inside the box hand_bounds() gives, and the camera framing a box.
// Poses come from the public C API on the deterministic simulated session the demo shows.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include <gtest/gtest.h>

#include "demo/demo_view.hpp"
#include "hand_shapes.hpp"
#include "steadyhand/steadyhand.h"

using namespace steadyhand::testing;

namespace {

const char* kStaticUri = "sim:?motion=static&realtime=0&duration_s=4";

/// Looking down at the flat hand (fingers toward -Z) from above and slightly behind.
DemoCamera top_camera() {
  DemoCamera c;
  c.yaw_deg = 0, c.pitch_deg = 70, c.dist_m = 0.4;
  c.target[0] = 0, c.target[1] = 1, c.target[2] = -0.4;
  return c;
}

/// The right hand at the end of the simulated static session.
bool final_hand(sh_hand_pose* hp) {
  sh_tracker_desc desc;
  sh_tracker_desc_init(&desc);
  sh_tracker* t = nullptr;
  if (sh_tracker_create(&desc, &t) != SH_OK) return false;
  sh_source_id src;
  bool ok = sh_tracker_add_source(t, kStaticUri, &src) == SH_OK && sh_tracker_start(t) == SH_OK;
  sh_source_status st{};
  st.struct_size = sizeof st;
  for (int i = 0; ok && i < 3000 && st.state != SH_SOURCE_FINISHED; ++i) {
    ok = sh_tracker_get_source_status(t, src, &st) == SH_OK;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ok = ok && st.state == SH_SOURCE_FINISHED &&
       sh_tracker_get_hand_pose(t, SH_HAND_RIGHT, hp) == SH_OK;
  sh_tracker_destroy(t);
  return ok;
}

void rotate(const sh_quat& q, const double v[3], double out[3]) {
  // v' = v + 2 w (u x v) + 2 u x (u x v), u = (x, y, z)
  double u[3] = {q.x, q.y, q.z}, w = q.w;
  double c1[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  double c2[3] = {u[1] * c1[2] - u[2] * c1[1], u[2] * c1[0] - u[0] * c1[2],
                  u[0] * c1[1] - u[1] * c1[0]};
  for (int i = 0; i < 3; ++i) out[i] = v[i] + 2 * w * c1[i] + 2 * c2[i];
}

void joint(const sh_hand_pose& hp, int s, double p[3]) {
  const sh_vec3& v = hp.segments[s].position_m;
  p[0] = v.x, p[1] = v.y, p[2] = v.z;
}

/// Skin, shaded: clearly red over blue.
bool is_skin(const unsigned char* p) {
  return p[0] > 100 && p[0] > p[1] + 25 && p[1] > p[2] && p[0] > p[2] + 50;
}
/// The paler skin of inferred segments: warm (r >= g >= b) but far less saturated, and bright.
bool is_pale_skin(const unsigned char* p) {
  int r = p[0], g = p[1], b = p[2];
  return r > 120 && r >= g && g >= b && r - b >= 8 && r - b <= 50;
}
/// Anything but the demo's clear colour (0.11, 0.12, 0.15).
bool is_drawn(const unsigned char* p) {
  return std::abs(p[0] - 28) + std::abs(p[1] - 31) + std::abs(p[2] - 38) > 12;
}

/// The demo's frame of the static session's end, the hand alone (no panels, ghost or grid) in
/// the tracker's own mode through `cam`, written into `dir`; whether it ran.
bool render_static_hand(const DemoCamera& cam, const TempDir& dir) {
  ProcessResult r = run_demo_headless(
      "--no-panels --no-ghost --no-grid --view on --until finished --frames 2000 " + cam.arg() +
      " --out " + shell_quote(dir.path()) + " '" + kStaticUri + "'");
  return r.exit_code == 0;
}

}  // namespace

TEST(DemoHandLook, MeasuredSegmentsInSkinInferredOnesPaler) {
  sh_hand_pose hp{};
  ASSERT_TRUE(final_hand(&hp));
  const uint32_t tracked = SH_POSE_ORIENTATION_TRACKED;
  // The premise: the glove measures the palm and the index intermediate, not the middle finger.
  ASSERT_TRUE(hp.segments[SH_SEGMENT_PALM].flags & tracked);
  ASSERT_FALSE(hp.segments[SH_SEGMENT_PALM].flags & SH_POSE_INFERRED);
  ASSERT_TRUE(hp.segments[SH_SEGMENT_INDEX_INTERMEDIATE].flags & tracked);
  ASSERT_FALSE(hp.segments[SH_SEGMENT_INDEX_INTERMEDIATE].flags & SH_POSE_INFERRED);
  ASSERT_TRUE(hp.segments[SH_SEGMENT_MIDDLE_INTERMEDIATE].flags & SH_POSE_INFERRED);

  DemoCamera cam = top_camera();
  TempDir dir("demo-look");
  ASSERT_TRUE(render_static_hand(cam, dir));
  RgbImage img(dir / "demo.png");
  ASSERT_TRUE(img.px);

  // The back of the palm plate (the palm joint, half the plate's thickness along +Y).
  double palm[3], up[3], y[3] = {0, demo::kPalmHalfThickness_m, 0};
  joint(hp, SH_SEGMENT_PALM, palm);
  rotate(hp.segments[SH_SEGMENT_PALM].orientation, y, up);
  for (int i = 0; i < 3; ++i) palm[i] += up[i];
  // Midpoints of the intermediate bones of the index (measured) and the middle (inferred).
  auto middle_of = [&](int s, double m[3]) {
    double a[3], b[3];
    joint(hp, s, a);
    joint(hp, s + 1, b);
    for (int i = 0; i < 3; ++i) m[i] = (a[i] + b[i]) / 2;
  };
  double index[3], middle[3];
  middle_of(SH_SEGMENT_INDEX_INTERMEDIATE, index);
  middle_of(SH_SEGMENT_MIDDLE_INTERMEDIATE, middle);
  struct Probe {
    const char* name;
    double* p;
    bool measured;
  } probes[] = {{"palm", palm, true},
                {"index intermediate", index, true},
                {"middle intermediate", middle, false}};
  for (const Probe& pr : probes) {
    double px = 0, py = 0;
    ASSERT_TRUE(cam.pixel(pr.p, &px, &py)) << pr.name;
    double skin = fraction(img, px, py, 1, is_skin), pale = fraction(img, px, py, 1, is_pale_skin);
    const unsigned char* c = img.at(static_cast<int>(px), static_cast<int>(py));
    std::printf("%s at pixel (%.1f, %.1f): RGB %d %d %d, %.0f%% skin, %.0f%% pale\n", pr.name, px,
                py, c[0], c[1], c[2], 100 * skin, 100 * pale);
    if (pr.measured) {
      EXPECT_GE(skin, 0.8) << pr.name;
      EXPECT_EQ(pale, 0.0) << pr.name;
    } else {
      EXPECT_GE(pale, 0.8) << pr.name;
      EXPECT_EQ(skin, 0.0) << pr.name;
    }
  }
}

TEST(DemoHandLook, TheDrawingLiesInsideHandBoundsAndFillsIt) {
  sh_hand_pose hp{};
  ASSERT_TRUE(final_hand(&hp));
  demo::V3 lo, hi;
  ASSERT_TRUE(demo::hand_bounds(hp, &lo, &hi));
  DemoCamera cam = top_camera();
  // The projected box's pixel rectangle.
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  for (int i = 0; i < 8; ++i) {
    double c[3] = {(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z}, px, py;
    ASSERT_TRUE(cam.pixel(c, &px, &py));
    x0 = std::min(x0, px), x1 = std::max(x1, px), y0 = std::min(y0, py), y1 = std::max(y1, py);
  }
  TempDir dir("demo-bounds");
  ASSERT_TRUE(render_static_hand(cam, dir));
  RgbImage img(dir / "demo.png");
  ASSERT_TRUE(img.px);
  int drawn = 0, outside = 0, dx0 = img.w, dy0 = img.h, dx1 = -1, dy1 = -1;
  for (int y = 0; y < img.h; ++y) {
    for (int x = 0; x < img.w; ++x) {
      if (!is_drawn(img.at(x, y))) continue;
      ++drawn;
      dx0 = std::min(dx0, x), dx1 = std::max(dx1, x), dy0 = std::min(dy0, y),
      dy1 = std::max(dy1, y);
      // 2 px of slack for rasterisation and the poses' few-micrometre differences.
      if (x < x0 - 2 || x > x1 + 2 || y < y0 - 2 || y > y1 + 2) ++outside;
    }
  }
  std::printf(
      "box (%.0f, %.0f)-(%.0f, %.0f) px, drawing (%d, %d)-(%d, %d) px, %d drawn, %d outside\n", x0,
      y0, x1, y1, dx0, dy0, dx1, dy1, drawn, outside);
  EXPECT_GT(drawn, 2000) << "the hand covers a good part of the view";
  EXPECT_EQ(outside, 0);
  // Tight: the drawing reaches close to the box on every side (a box this camera sees nearly
  // from above projects only a little larger than the hand).
  EXPECT_LT(dx0 - x0, 0.15 * (x1 - x0));
  EXPECT_LT(x1 - dx1, 0.15 * (x1 - x0));
  EXPECT_LT(dy0 - y0, 0.15 * (y1 - y0));
  EXPECT_LT(y1 - dy1, 0.15 * (y1 - y0));
}

TEST(DemoCameraFrame, TheBoxFillsTheAskedFractionOfTheTighterSide) {
  const demo::V3 lo{-0.05f, 0.95f, -0.50f}, hi{0.06f, 1.02f, -0.30f};
  struct Case {
    float yaw_deg, pitch_deg, aspect, fraction;
  } cases[] = {{25, 18, 16.0f / 9, 0.5f},
               {0, 70, 1.0f, 0.6f},
               {90, 10, 426.0f / 720, 0.5f},
               {-140, 35, 2.5f, 0.3f}};
  for (const Case& k : cases) {
    demo::OrbitCamera cam;
    cam.yaw_deg = k.yaw_deg, cam.pitch_deg = k.pitch_deg;
    cam.frame(lo, hi, k.aspect, k.fraction);
    EXPECT_NEAR(cam.target.x, 0.005f, 1e-6);
    EXPECT_NEAR(cam.target.y, 0.985f, 1e-6);
    EXPECT_NEAR(cam.target.z, -0.40f, 1e-6);
    // The tests' own projection of the corners with the camera frame() chose.
    DemoCamera dc;
    dc.yaw_deg = k.yaw_deg, dc.pitch_deg = k.pitch_deg, dc.dist_m = cam.distance_m;
    dc.target[0] = cam.target.x, dc.target[1] = cam.target.y, dc.target[2] = cam.target.z;
    dc.w = static_cast<int>(std::lround(1000 * k.aspect)), dc.h = 1000;
    double reach = 0;
    for (int i = 0; i < 8; ++i) {
      double c[3] = {(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z}, nx, ny;
      ASSERT_TRUE(dc.ndc(c, &nx, &ny));
      reach = std::max({reach, std::fabs(nx), std::fabs(ny)});
    }
    std::printf("yaw %.0f pitch %.0f aspect %.2f: distance %.3f m, box reaches %.4f (asked %.2f)\n",
                k.yaw_deg, k.pitch_deg, k.aspect, cam.distance_m, reach, k.fraction);
    EXPECT_NEAR(reach, k.fraction, 0.003);
  }
}
