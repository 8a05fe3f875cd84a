// The demo, run headless as CI runs it. The demo's camera is documented (demo/README.md); these
// tests project points with their own maths, from poses read through the public C API.
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <stb_image.h>

#include "common/run_process.hpp"
#include "demo_view.hpp"
#include "steadyhand/steadyhand.h"

using namespace steadyhand::testing;

namespace {

constexpr int kW = 320, kH = 240;
// Camera: yaw 0 (on the +Z side looking toward -Z), pitch 10 deg, 0.6 m from the target.
constexpr double kYaw = 0, kPitch = 10, kDist = 0.6, kTarget[3] = {0.0, 1.0, -0.40};
const char* kCamera = "--camera 0,10,0.6,0,1,-0.40";

/// Pixel position of a world point for the documented camera (rows top-down).
bool project(const double p[3], double* px, double* py) {
  const DemoCamera cam{kYaw, kPitch, kDist, {kTarget[0], kTarget[1], kTarget[2]}, kW, kH};
  return cam.pixel(p, px, py);
}

using Image = RgbImage;

bool is_skin(const unsigned char* p) {
  return p[0] > 100 && p[0] > p[1] + 25 && p[1] > p[2] && p[0] > p[2] + 50;
}
bool is_green(const unsigned char* p) { return p[1] > 80 && p[1] > p[0] + 40 && p[1] > p[2] + 40; }

std::vector<std::string> lines_of(const std::string& out) {
  std::vector<std::string> v;
  std::istringstream ss(out);
  std::string l;
  while (std::getline(ss, l)) v.push_back(l);
  return v;
}

/// "palm X Y Z flags 0x.." of the demo's summary.
bool printed_palm(const std::string& out, double p[3]) {
  for (const auto& l : lines_of(out)) {
    if (std::sscanf(l.c_str(), "palm %lf %lf %lf flags", &p[0], &p[1], &p[2]) == 3) return true;
  }
  return false;
}

/// The integer right before `suffix` (e.g. " acquisitions") or right after `prefix`.
int printed_int_before(const std::string& out, const std::string& suffix) {
  size_t at = out.find(suffix);
  if (at == std::string::npos) return -1;
  size_t b = at;
  while (b > 0 && std::isdigit(static_cast<unsigned char>(out[b - 1]))) --b;
  return b == at ? -1 : std::stoi(out.substr(b, at - b));
}
int printed_int_after(const std::string& out, const std::string& prefix) {
  size_t at = out.find(prefix);
  if (at == std::string::npos) return -1;
  return std::atoi(out.c_str() + at + prefix.size());
}

const char* kStaticUri = "'sim:?motion=static&realtime=0&duration_s=4'";

}  // namespace

TEST(DemoHeadless, HandPixelsAtTheProjectedPalmAndNoneWithoutTheHand) {
  // The palm pose from the C API, on the same deterministic simulated session the demo shows.
  sh_tracker_desc desc;
  sh_tracker_desc_init(&desc);
  sh_tracker* t = nullptr;
  ASSERT_EQ(sh_tracker_create(&desc, &t), SH_OK);
  sh_source_id src;
  ASSERT_EQ(sh_tracker_add_source(t, "sim:?motion=static&realtime=0&duration_s=4", &src), SH_OK);
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  sh_source_status st{};
  st.struct_size = sizeof st;
  for (int i = 0; i < 3000 && st.state != SH_SOURCE_FINISHED; ++i) {
    ASSERT_EQ(sh_tracker_get_source_status(t, src, &st), SH_OK);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  sh_pose palm{};
  ASSERT_EQ(sh_tracker_get_segment_pose(t, SH_HAND_RIGHT, SH_SEGMENT_PALM, &palm), SH_OK);
  sh_tracker_destroy(t);
  ASSERT_TRUE(palm.flags & SH_POSE_POSITION_VALID);
  double p[3] = {palm.position_m.x, palm.position_m.y, palm.position_m.z}, px = 0, py = 0;
  ASSERT_TRUE(project(p, &px, &py));
  std::printf("palm (%.4f, %.4f, %.4f) m projects to pixel (%.1f, %.1f)\n", p[0], p[1], p[2], px,
              py);
  ASSERT_GT(px, 10);
  ASSERT_LT(px, kW - 10);
  ASSERT_GT(py, 10);
  ASSERT_LT(py, kH - 10);

  TempDir with("demo-hand"), without("demo-nohand");
  std::string common =
      std::string(
          "--no-panels --view improved --no-ghost --size 320x240 --until finished --frames 2000 ") +
      kCamera + " " + kStaticUri;
  ProcessResult a = run_demo_headless("--out " + shell_quote(with.path()) + " " + common);
  ASSERT_EQ(a.exit_code, 0);
  double shown[3];
  ASSERT_TRUE(printed_palm(a.out, shown));
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(shown[i], p[i], 0.002) << "the demo shows the pose the C API returns";
  ProcessResult b =
      run_demo_headless("--no-hand --out " + shell_quote(without.path()) + " " + common);
  ASSERT_EQ(b.exit_code, 0);
  Image ia(with / "demo.png"), ib(without / "demo.png");
  ASSERT_TRUE(ia.px && ib.px);
  ASSERT_EQ(ia.w, kW);
  ASSERT_EQ(ia.h, kH);
  double fa = fraction(ia, px, py, 3, is_skin), fb = fraction(ib, px, py, 3, is_skin);
  std::printf("hand-coloured pixels around the palm: %.0f%% with the hand, %.0f%% without\n",
              100 * fa, 100 * fb);
  EXPECT_GT(fa, 0.8);
  EXPECT_EQ(fb, 0.0);
  // Far from the hand (a corner), no hand colour in either.
  EXPECT_EQ(fraction(ia, 5, 5, 3, is_skin), 0.0);
}

TEST(DemoHeadless, TheHandTurnsGreenWhileTheIndexIsFlexed) {
  TempDir dir("demo-flex");
  ProcessResult r = run_demo_headless(
      "--no-panels --view improved --no-ghost --size 320x240 --until flexed --frames 3000 " +
      std::string(kCamera) + " --out " + shell_quote(dir.path()) +
      " 'sim:?motion=flex&realtime=0&duration_s=20&speed=4'");
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_EQ(printed_int_after(r.out, "\nflexed "), 1) << "the run ended without a flexed frame";
  double p[3], px = 0, py = 0;
  ASSERT_TRUE(printed_palm(r.out, p));
  ASSERT_TRUE(project(p, &px, &py));
  Image img(dir / "demo.png");
  ASSERT_TRUE(img.px);
  double g = fraction(img, px, py, 3, is_green), s = fraction(img, px, py, 3, is_skin);
  std::printf("around the palm while flexed: %.0f%% green, %.0f%% skin\n", 100 * g, 100 * s);
  EXPECT_GT(g, 0.8);
  EXPECT_EQ(s, 0.0);
}

TEST(DemoHeadless, SimulatedParticipantCompletesTheCubeTask) {
  TempDir dir("demo-cube");
  ProcessResult r = run_demo_headless(
      "--cube-task --trials 2 --subject simP --until task-done --frames 20000 --size 320x240 "
      "--no-panels "
      "--out " +
      shell_quote(dir.path()) + " 'sim:?motion=cube_task&realtime=0&duration_s=60&speed=4&seed=3'");
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_EQ(printed_int_before(r.out, " acquisitions"), 12) << "2 trials x (blue + 5 red)";
  std::string csv = read_text(dir / "cube_results.csv");
  std::printf("%s", csv.c_str());
  int trials = 0;
  for (const auto& l : lines_of(csv)) {
    int trial = 0;
    double v[6];
    if (std::sscanf(l.c_str(), "simP,%d,%lf,%lf,%lf,%lf,%lf,%lf", &trial, &v[0], &v[1], &v[2],
                    &v[3], &v[4], &v[5]) != 7)
      continue;
    ++trials;
    EXPECT_EQ(trial, trials);
    double sum = 0;
    for (int c = 0; c < 5; ++c) {
      EXPECT_GT(v[c], 1.0) << "faster than a person could reach 0.25 m";
      EXPECT_LT(v[c], 8.0) << "slower than the simulated participant ever is";
      sum += v[c];
    }
    EXPECT_NEAR(v[5], sum, 0.01);
  }
  EXPECT_EQ(trials, 2);
  std::string table = read_text(dir / "cube_table1.csv");
  EXPECT_EQ(
      table.rfind("statistic,front_s,left_s,right_s,up_s,down_s,total_s\nn,2,2,2,2,2,2\nmean,", 0),
      0u)
      << table;
}

TEST(DemoHeadless, AParticipantWhoNeverFlexesAcquiresNothing) {
  TempDir dir("demo-noflex");
  ProcessResult r = run_demo_headless(
      "--cube-task --trials 1 --until finished --frames 20000 --size 320x240 --out " +
      shell_quote(dir.path()) + " 'sim:?motion=cube_task&flex=0&realtime=0&duration_s=24&speed=6'");
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_EQ(printed_int_before(r.out, " acquisitions"), 0);
  EXPECT_EQ(printed_int_before(r.out, " flexes"), 0);
  EXPECT_EQ(printed_int_before(r.out, " of 1 trials"), 0);
}

TEST(DemoHeadless, LiveStaticTestDriftsWithCorrectionOffAndNotWithItOn) {
  TempDir dir("demo-static");
  ProcessResult r = run_demo_headless(
      "--static-test --static-minutes 0.5 --static-speed 10 --until static-done --frames 20000 "
      "--size 320x240 --out " +
      shell_quote(dir.path()) + " " + kStaticUri);
  ASSERT_EQ(r.exit_code, 0);
  int off = 0, on = 0;
  for (const auto& l : lines_of(r.out)) {
    char seg[64], mode[16];
    double d = 0;
    if (std::sscanf(l.c_str(), "%63s %15s drift %lf deg", seg, mode, &d) != 3) continue;
    std::string m = mode;
    if (m == "OFF") {
      ++off;
      EXPECT_GT(d, 8.0) << seg;  // >= 0.5 deg/s for ~25 s
    } else if (m == "PAPER" || m == "IMPROVED") {
      ++on;
      EXPECT_LT(d, 1.0) << seg << " " << m;
    }
  }
  EXPECT_EQ(off, 3);
  EXPECT_EQ(on, 6);
  EXPECT_FALSE(read_text(dir / "static_test.csv").empty());
  Image png(dir / "static_test.png");
  EXPECT_TRUE(png.px != nullptr);
}

TEST(DemoHeadless, HiddenGlfwWindowUnderXvfb) {
  if (run_process("command -v xvfb-run >/dev/null 2>&1").exit_code != 0)
    GTEST_SKIP() << "xvfb-run not installed";
  TempDir dir("demo-xvfb");
  std::string cmd = demo_sanitizer_env() + " xvfb-run -a -s '-screen 0 640x480x24' " +
                    shell_quote(SH_DEMO_EXE) + " --headless --frames 5 --size 320x240 --out " +
                    shell_quote(dir.path()) + " " + kStaticUri + " 2>&1";
  ProcessResult r = run_process(cmd);
  std::printf("%s", r.out.c_str());
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("hidden GLFW window"), std::string::npos);
  Image img(dir / "demo.png");
  ASSERT_TRUE(img.px);
  EXPECT_EQ(img.w, 320);
}
