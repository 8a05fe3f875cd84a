// sh_filter_update_batch: N samples in one call give, bit for bit, what N calls of
// sh_filter_update (each read back with sh_filter_get_orientation) give; errors stop at the
// sample that has them, with everything before it applied.
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "steadyhand/steadyhand.h"

namespace {

/// A still start, then a slow turn about up with a tilt wobble, noisy, at a jittered rate.
struct Samples {
  std::vector<float> gyro, accel, mag;
  std::vector<double> dt;
  size_t count() const { return dt.size(); }
};

Samples make_samples(size_t n, unsigned seed) {
  Samples s;
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.0f, 0.01f);
  std::uniform_real_distribution<double> jitter(0.008, 0.012);
  for (size_t k = 0; k < n; ++k) {
    const double t = 0.01 * static_cast<double>(k);
    const bool moving = t > 1.0;
    const float wz = moving ? 0.6f : 0.0f;
    const float wx = moving ? 0.3f * static_cast<float>(std::sin(2.0 * t)) : 0.0f;
    const float yaw = moving ? 0.6f * static_cast<float>(t - 1.0) : 0.0f;
    for (float v : {wx + noise(rng), noise(rng), wz + noise(rng)}) s.gyro.push_back(v + 0.01f);
    for (float v : {noise(rng), noise(rng), 9.81f + noise(rng)}) s.accel.push_back(v);
    s.mag.push_back(24.0f * std::sin(yaw) + noise(rng));
    s.mag.push_back(24.0f * std::cos(yaw) + noise(rng));
    s.mag.push_back(-41.6f + noise(rng));
    s.dt.push_back(jitter(rng));
  }
  return s;
}

sh_filter* make_filter(sh_filter_mode mode) {
  sh_filter_params p;
  sh_filter_params_init(&p);
  p.mode = mode;
  sh_filter* f = nullptr;
  EXPECT_EQ(sh_filter_create(&p, &f), SH_OK);
  return f;
}

/// What one call per sample gives: the orientation after each, zeros before initialisation.
std::vector<sh_quat> one_by_one(sh_filter* f, const Samples& s, bool with_mag, bool with_dt,
                                double fixed_dt) {
  std::vector<sh_quat> out;
  for (size_t k = 0; k < s.count(); ++k) {
    EXPECT_EQ(sh_filter_update(f, &s.gyro[3 * k], &s.accel[3 * k],
                               with_mag ? &s.mag[3 * k] : nullptr, with_dt ? s.dt[k] : fixed_dt),
              SH_OK);
    sh_quat q;
    sh_result r = sh_filter_get_orientation(f, &q);
    out.push_back(r == SH_OK ? q : sh_quat{0, 0, 0, 0});
  }
  return out;
}

bool same_bits(const std::vector<sh_quat>& a, const std::vector<sh_quat>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(sh_quat)) == 0;
}

bool same_state(sh_filter* a, sh_filter* b) {
  sh_filter_state sa, sb;
  sa.struct_size = sb.struct_size = sizeof(sh_filter_state);
  EXPECT_EQ(sh_filter_get_state(a, &sa), SH_OK);
  EXPECT_EQ(sh_filter_get_state(b, &sb), SH_OK);
  return std::memcmp(&sa, &sb, sizeof(sa)) == 0;
}

}  // namespace

TEST(FilterBatch, EqualsSingleUpdatesBitForBit) {
  const Samples s = make_samples(1500, 7);
  for (sh_filter_mode mode : {SH_FILTER_MODE_OFF, SH_FILTER_MODE_PAPER, SH_FILTER_MODE_IMPROVED}) {
    for (bool with_mag : {true, false}) {
      for (bool with_dt : {true, false}) {
        SCOPED_TRACE("mode " + std::to_string(mode) + (with_mag ? " mag" : " no mag") +
                     (with_dt ? " per-sample dt" : " fixed dt"));
        sh_filter* single = make_filter(mode);
        sh_filter* batch = make_filter(mode);
        const std::vector<sh_quat> want = one_by_one(single, s, with_mag, with_dt, 0.01);
        std::vector<sh_quat> got(s.count(), sh_quat{9, 9, 9, 9});
        uint32_t processed = 0;
        ASSERT_EQ(
            sh_filter_update_batch(batch, static_cast<uint32_t>(s.count()), s.gyro.data(),
                                   s.accel.data(), with_mag ? s.mag.data() : nullptr,
                                   with_dt ? s.dt.data() : nullptr, 0.01, got.data(), &processed),
            SH_OK)
            << sh_get_last_error_message();
        EXPECT_EQ(processed, s.count());
        EXPECT_TRUE(same_bits(want, got));
        EXPECT_TRUE(same_state(single, batch));
        // The samples initialise the filter, and it then moves: not a trivially equal output.
        EXPECT_EQ(got.front().w, 0.0f);
        EXPECT_NE(got.back().w, 0.0f);
        EXPECT_NE(std::memcmp(&got.back(), &got[got.size() / 2], sizeof(sh_quat)), 0);
        sh_filter_destroy(single);
        sh_filter_destroy(batch);
      }
    }
  }
}

TEST(FilterBatch, ChunksContinueWhereTheLastStopped) {
  const Samples s = make_samples(900, 11);
  sh_filter* whole = make_filter(SH_FILTER_MODE_IMPROVED);
  sh_filter* chunked = make_filter(SH_FILTER_MODE_IMPROVED);
  std::vector<sh_quat> a(s.count()), b(s.count());
  ASSERT_EQ(sh_filter_update_batch(whole, 900, s.gyro.data(), s.accel.data(), s.mag.data(),
                                   s.dt.data(), 0, a.data(), nullptr),
            SH_OK);
  for (uint32_t start = 0; start < 900; start += 128) {
    uint32_t n = std::min<uint32_t>(128, 900 - start);
    ASSERT_EQ(sh_filter_update_batch(chunked, n, &s.gyro[3 * start], &s.accel[3 * start],
                                     &s.mag[3 * start], &s.dt[start], 0, &b[start], nullptr),
              SH_OK);
  }
  EXPECT_TRUE(same_bits(a, b));
  sh_filter_destroy(whole);
  sh_filter_destroy(chunked);
}

TEST(FilterBatch, ABadSampleStopsThereWithEverythingBeforeItApplied) {
  Samples s = make_samples(400, 3);
  s.accel[3 * 250 + 1] = NAN;  // sample 250
  sh_filter* batch = make_filter(SH_FILTER_MODE_IMPROVED);
  sh_filter* single = make_filter(SH_FILTER_MODE_IMPROVED);
  std::vector<sh_quat> got(s.count(), sh_quat{9, 9, 9, 9});
  uint32_t processed = 12345;
  EXPECT_EQ(sh_filter_update_batch(batch, 400, s.gyro.data(), s.accel.data(), s.mag.data(),
                                   s.dt.data(), 0, got.data(), &processed),
            SH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(processed, 250u);
  EXPECT_NE(std::string(sh_get_last_error_message()).find("sample 250"), std::string::npos)
      << sh_get_last_error_message();
  EXPECT_EQ(got[250].x, 9.0f);  // nothing written for the bad sample or after it
  EXPECT_EQ(got[399].x, 9.0f);
  Samples first = s;
  first.dt.resize(250);
  one_by_one(single, first, true, true, 0);
  EXPECT_TRUE(same_state(single, batch));

  s.accel[3 * 250 + 1] = 0.0f;
  s.dt[17] = 0.0;  // a time step out of range
  sh_filter* again = make_filter(SH_FILTER_MODE_IMPROVED);
  EXPECT_EQ(sh_filter_update_batch(again, 400, s.gyro.data(), s.accel.data(), nullptr, s.dt.data(),
                                   0, nullptr, &processed),
            SH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(processed, 17u);
  EXPECT_NE(std::string(sh_get_last_error_message()).find("sample 17"), std::string::npos);
  sh_filter_destroy(batch);
  sh_filter_destroy(single);
  sh_filter_destroy(again);
}

TEST(FilterBatch, MisuseIsRefusedWithAMessage) {
  const Samples s = make_samples(10, 5);
  sh_filter* f = make_filter(SH_FILTER_MODE_IMPROVED);
  uint32_t processed = 99;
  EXPECT_EQ(sh_filter_update_batch(nullptr, 10, s.gyro.data(), s.accel.data(), nullptr, nullptr,
                                   0.01, nullptr, &processed),
            SH_ERROR_INVALID_HANDLE);
  EXPECT_EQ(processed, 0u);
  EXPECT_EQ(sh_filter_update_batch(f, 10, nullptr, s.accel.data(), nullptr, nullptr, 0.01, nullptr,
                                   nullptr),
            SH_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(sh_get_last_error_message()).find("gyro_rad_s"), std::string::npos);
  EXPECT_EQ(sh_filter_update_batch(f, 10, s.gyro.data(), nullptr, nullptr, nullptr, 0.01, nullptr,
                                   nullptr),
            SH_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(sh_get_last_error_message()).find("accel_m_s2"), std::string::npos);
  for (double bad : {0.0, -0.01, 1.5, static_cast<double>(NAN)}) {
    EXPECT_EQ(sh_filter_update_batch(f, 10, s.gyro.data(), s.accel.data(), nullptr, nullptr, bad,
                                     nullptr, &processed),
              SH_ERROR_INVALID_ARGUMENT);
    EXPECT_EQ(processed, 0u);
    EXPECT_NE(std::string(sh_get_last_error_message()).find("fixed_dt_s"), std::string::npos);
  }
  // Nothing to do is fine, with any pointers.
  EXPECT_EQ(
      sh_filter_update_batch(f, 0, nullptr, nullptr, nullptr, nullptr, 0, nullptr, &processed),
      SH_OK);
  EXPECT_EQ(processed, 0u);
  sh_filter_state st;
  st.struct_size = sizeof(st);
  ASSERT_EQ(sh_filter_get_state(f, &st), SH_OK);
  EXPECT_EQ(st.samples, 0u);  // no refused call applied a sample
  sh_filter_destroy(f);
}
