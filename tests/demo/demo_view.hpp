// The demo's documented camera (demo/README.md), with the tests' own maths, and its headless
// runs and screenshots, for the tests of what the demo draws.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <stb_image.h>

#include "common/run_process.hpp"

namespace steadyhand::testing {

/// --camera YAW,PITCH,DIST,TX,TY,TZ (degrees, metres) for a view of w x h pixels.
struct DemoCamera {
  double yaw_deg = 0, pitch_deg = 0, dist_m = 1, target[3] = {0, 0, 0};
  int w = 320, h = 240;
  std::string arg() const {
    char b[160];
    std::snprintf(b, sizeof b, "--camera %g,%g,%g,%g,%g,%g --size %dx%d", yaw_deg, pitch_deg,
                  dist_m, target[0], target[1], target[2], w, h);
    return b;
  }
  /// Normalised device coordinates (x right, y up, -1..1) of a world point; false behind.
  bool ndc(const double p[3], double* nx, double* ny) const {
    const double d2r = M_PI / 180.0;
    double b[3] = {std::cos(pitch_deg * d2r) * std::sin(yaw_deg * d2r), std::sin(pitch_deg * d2r),
                   std::cos(pitch_deg * d2r) * std::cos(yaw_deg * d2r)};
    double eye[3] = {target[0] + dist_m * b[0], target[1] + dist_m * b[1],
                     target[2] + dist_m * b[2]};
    double f[3] = {-b[0], -b[1], -b[2]};
    double s[3] = {-f[2], 0.0, f[0]};  // f x (0, 1, 0), normalised
    double sl = std::sqrt(s[0] * s[0] + s[2] * s[2]);
    s[0] /= sl, s[2] /= sl;
    double u[3] = {s[1] * f[2] - s[2] * f[1], s[2] * f[0] - s[0] * f[2], s[0] * f[1] - s[1] * f[0]};
    double r[3] = {p[0] - eye[0], p[1] - eye[1], p[2] - eye[2]};
    double xc = s[0] * r[0] + s[1] * r[1] + s[2] * r[2];
    double yc = u[0] * r[0] + u[1] * r[1] + u[2] * r[2];
    double zc = f[0] * r[0] + f[1] * r[1] + f[2] * r[2];
    if (zc <= 0.01) return false;
    double t = std::tan(45.0 * d2r / 2);
    *nx = xc / zc / t / (static_cast<double>(w) / h);
    *ny = yc / zc / t;
    return true;
  }
  /// Pixel position (rows top-down) of a world point.
  bool pixel(const double p[3], double* px, double* py) const {
    double nx = 0, ny = 0;
    if (!ndc(p, &nx, &ny)) return false;
    *px = (nx + 1) / 2 * w;
    *py = (1 - ny) / 2 * h;
    return true;
  }
};

/// The sanitizer settings a demo process runs with: leak checks off for the GL driver's noise
/// (ASan), and Mesa's uninstrumented driver threads suppressed (TSan, mesa.tsan.supp). Both
/// append to what the test run already set. A shell prefix of `NAME=value` words.
inline std::string demo_sanitizer_env() {
  const char* asan = std::getenv("ASAN_OPTIONS");
  const char* tsan = std::getenv("TSAN_OPTIONS");
  return "ASAN_OPTIONS=" +
         shell_quote(std::string(asan ? asan : "") + (asan && *asan ? ":" : "") +
                     "detect_leaks=0") +
         " TSAN_OPTIONS=" +
         shell_quote(std::string(tsan ? tsan : "") + (tsan && *tsan ? ":" : "") +
                     "suppressions=" + SH_DEMO_TSAN_SUPP);
}

/// The demo run headless with EGL (DISPLAY unset).
inline ProcessResult run_demo_headless(const std::string& args) {
  std::string cmd = "env -u DISPLAY " + demo_sanitizer_env() + " " + shell_quote(SH_DEMO_EXE) +
                    " --headless " + args + " 2>&1";
  ProcessResult r = run_process(cmd);
  std::printf("$ steadyhand_demo --headless %s\n%s", args.c_str(), r.out.c_str());
  return r;
}

struct RgbImage {
  int w = 0, h = 0;
  unsigned char* px = nullptr;
  explicit RgbImage(const std::string& path) {
    int n = 0;
    px = stbi_load(path.c_str(), &w, &h, &n, 3);
  }
  ~RgbImage() { stbi_image_free(px); }
  RgbImage(const RgbImage&) = delete;
  RgbImage& operator=(const RgbImage&) = delete;
  const unsigned char* at(int x, int y) const { return px + 3 * (y * w + x); }
};

/// Fraction of the pixels in the (2r+1)^2 window around (cx, cy), inside the image, that pass
/// `test`; 0 when none lies inside.
inline double fraction(const RgbImage& img, double cx, double cy, int r,
                       bool (*test)(const unsigned char*)) {
  int n = 0, hit = 0;
  for (int y = static_cast<int>(cy) - r; y <= static_cast<int>(cy) + r; ++y) {
    for (int x = static_cast<int>(cx) - r; x <= static_cast<int>(cx) + r; ++x) {
      if (x < 0 || y < 0 || x >= img.w || y >= img.h) continue;
      ++n;
      hit += test(img.at(x, y)) ? 1 : 0;
    }
  }
  return n ? static_cast<double>(hit) / n : 0.0;
}

}  // namespace steadyhand::testing
