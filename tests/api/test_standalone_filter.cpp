// The standalone filter through its C entry points, as ctypes and other foreign callers use it.
#include <cmath>

#include <gtest/gtest.h>

#include "common/api_helpers.hpp"

using namespace steadyhand::testing;

TEST(StandaloneFilter, DefaultsCreateUpdateRead) {
  sh_filter_params p;
  ASSERT_EQ(sh_filter_params_init(&p), SH_OK);
  EXPECT_EQ(p.struct_size, sizeof(sh_filter_params));
  EXPECT_EQ(p.mode, SH_FILTER_MODE_IMPROVED);  // the default: it measures best (bench/RESULTS.md)
  EXPECT_EQ(p.earth_frame, SH_CONVENTION_ENU);
  EXPECT_FLOAT_EQ(p.bias_window_s, 0.25f);
  sh_filter* f = nullptr;
  ASSERT_EQ(sh_filter_create(nullptr, &f), SH_OK);
  sh_quat q;
  EXPECT_EQ(sh_filter_get_orientation(f, &q), SH_ERROR_NOT_READY);
  EXPECT_FLOAT_EQ(q.w, 1.0f);
  // Still, flat, x east / y north: identity in ENU, bias found.
  const float gyro[3] = {0.01f, -0.02f, 0.005f};
  const float accel[3] = {0.0f, 0.0f, 9.81f};
  const float mag[3] = {0.0f, 24.0f, -41.6f};
  for (int i = 0; i < 100; ++i) ASSERT_EQ(sh_filter_update(f, gyro, accel, mag, 0.01), SH_OK);
  ASSERT_EQ(sh_filter_get_orientation(f, &q), SH_OK);
  EXPECT_LT(quat_angle_deg(q, sh_quat{0, 0, 0, 1}), 0.01);
  sh_filter_state s;
  s.struct_size = sizeof(s);
  ASSERT_EQ(sh_filter_get_state(f, &s), SH_OK);
  EXPECT_TRUE(s.flags & SH_FILTER_INITIALISED);
  EXPECT_TRUE(s.flags & SH_FILTER_BIAS_VALID);
  EXPECT_TRUE(s.flags & SH_FILTER_STILL);
  EXPECT_EQ(s.samples, 100u);
  EXPECT_NEAR(s.gyro_bias_rad_s.x, 0.01, 1e-6);
  EXPECT_NEAR(s.gyro_bias_rad_s.y, -0.02, 1e-6);
  EXPECT_NEAR(s.mag_ref_uT.y, 24.0, 1e-3);
  EXPECT_GT(s.stillness_alpha, 0.9f);
  sh_filter_destroy(f);
  sh_filter_destroy(nullptr);
}

TEST(StandaloneFilter, EarthFrameParameterChangesTheReportedFrame) {
  sh_filter_params p;
  sh_filter_params_init(&p);
  p.earth_frame = SH_CONVENTION_RIGHT_HANDED_Y_UP;
  sh_filter* f = nullptr;
  ASSERT_EQ(sh_filter_create(&p, &f), SH_OK);
  const float gyro[3] = {0, 0, 0}, accel[3] = {0, 0, 9.81f}, mag[3] = {0, 24.0f, -41.6f};
  for (int i = 0; i < 50; ++i) ASSERT_EQ(sh_filter_update(f, gyro, accel, mag, 0.01), SH_OK);
  sh_quat q;
  ASSERT_EQ(sh_filter_get_orientation(f, &q), SH_OK);
  // The ENU identity seen from the Y-up frame is -90 degrees about x.
  EXPECT_LT(quat_angle_deg(q, sh_quat{-0.70710678f, 0, 0, 0.70710678f}), 0.01);
  // Switching mode and frame mid-stream keeps the state.
  sh_filter_params now;
  now.struct_size = sizeof(now);
  ASSERT_EQ(sh_filter_get_params(f, &now), SH_OK);
  now.mode = SH_FILTER_MODE_OFF;
  now.earth_frame = SH_CONVENTION_ENU;
  ASSERT_EQ(sh_filter_set_params(f, &now), SH_OK);
  ASSERT_EQ(sh_filter_get_orientation(f, &q), SH_OK);
  EXPECT_LT(quat_angle_deg(q, sh_quat{0, 0, 0, 1}), 0.01);
  ASSERT_EQ(sh_filter_reset(f), SH_OK);
  EXPECT_EQ(sh_filter_get_orientation(f, &q), SH_ERROR_NOT_READY);
  sh_filter_destroy(f);
}

TEST(StandaloneFilter, BadInputIsRejectedAndIgnored) {
  sh_filter* f = nullptr;
  ASSERT_EQ(sh_filter_create(nullptr, &f), SH_OK);
  const float ok[3] = {0, 0, 9.81f};
  const float nan3[3] = {NAN, 0, 0};
  EXPECT_EQ(sh_filter_update(f, nullptr, ok, nullptr, 0.01), SH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(sh_filter_update(f, ok, nullptr, nullptr, 0.01), SH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(sh_filter_update(f, ok, ok, nullptr, 0.0), SH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(sh_filter_update(f, ok, ok, nullptr, 2.0), SH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(sh_filter_update(f, nan3, ok, nullptr, 0.01), SH_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(sh_get_last_error_message()).find("non-finite"), std::string::npos);
  sh_filter_state s;
  s.struct_size = sizeof(s);
  ASSERT_EQ(sh_filter_get_state(f, &s), SH_OK);
  EXPECT_EQ(s.samples, 0u);  // nothing was taken in
  // A magnetometer is optional.
  const float zero[3] = {0, 0, 0};
  for (int i = 0; i < 50; ++i) EXPECT_EQ(sh_filter_update(f, zero, ok, nullptr, 0.01), SH_OK);
  sh_quat q;
  EXPECT_EQ(sh_filter_get_orientation(f, &q), SH_OK);
  sh_filter_params p;
  sh_filter_params_init(&p);
  p.bias_window_s = -1;
  sh_filter* g = nullptr;
  EXPECT_EQ(sh_filter_create(&p, &g), SH_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(sh_get_last_error_message()).find("bias_window_s"), std::string::npos);
  EXPECT_EQ(g, nullptr);
  p.struct_size = 3;
  EXPECT_EQ(sh_filter_create(&p, &g), SH_ERROR_STRUCT_SIZE);
  sh_filter_destroy(f);
}
