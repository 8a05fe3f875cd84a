// The recording reader of the C API (sh_recording_*): a recorded simulator session read back —
// channels, every sample bit for bit as the record layer decodes it, the session metadata —,
// damage skipped and listed, and misuse (NULL, the wrong handle kind, a closed handle, the
// wrong channel kind, short buffers) refused with clear errors.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "common/robustness_log.hpp"
#include "record/reader.hpp"
#include "record_helpers.hpp"
#include "steadyhand/steadyhand.h"

using namespace steadyhand;
using steadyhand::testing::TempDir;

namespace {

std::string recorded_session(const TempDir& dir) {
  const std::string path = dir.file("s.shrec");
  steadyhand::testing::run_captured({"sim:?motion=flex&realtime=0&duration_s=2&rate_hz=100"},
                                    SH_FILTER_MODE_IMPROVED, path);
  return path;
}

sh_recording* open_ok(const std::string& path) {
  sh_recording* r = nullptr;
  EXPECT_EQ(sh_recording_open(path.c_str(), &r), SH_OK) << sh_get_last_error_message();
  return r;
}

std::vector<sh_channel_info> channels_of(const sh_recording* r) {
  uint32_t n = 0;
  EXPECT_EQ(sh_recording_enumerate_channels(r, 0, &n, nullptr), SH_ERROR_SIZE_INSUFFICIENT);
  std::vector<sh_channel_info> list(n);
  for (auto& c : list) c.struct_size = sizeof c;
  EXPECT_EQ(sh_recording_enumerate_channels(r, n, &n, list.data()), SH_OK);
  return list;
}

}  // namespace

TEST(RecordingReaderApi, ReadsBackEveryChannelAndSample) {
  TempDir dir;
  const std::string path = recorded_session(dir);
  sh_recording* r = open_ok(path);
  ASSERT_NE(r, nullptr);
  sh_recording_info info{};
  info.struct_size = sizeof info;
  ASSERT_EQ(sh_recording_get_info(r, &info), SH_OK);
  EXPECT_EQ(info.struct_size, sizeof info);
  EXPECT_EQ(info.channel_count, 4u);
  EXPECT_EQ(info.complete, 1u);
  EXPECT_EQ(info.damage_count, 0u);
  EXPECT_EQ(info.malformed_samples, 0u);
  auto list = channels_of(r);
  ASSERT_EQ(list.size(), 4u);
  EXPECT_EQ(list[0].segment, SH_SEGMENT_PALM);
  EXPECT_EQ(list[3].kind, SH_CHANNEL_POSITION);
  EXPECT_EQ(list[3].segment, SH_SEGMENT_WRIST);

  // The same samples, in the same order, as the record layer's reader decodes them.
  auto all = record::read_all(path);
  std::vector<record::ImuRecord> palm;
  for (const auto& rec : all.records) {
    record::ImuRecord ir;
    if (rec.type == record::kImu &&
        record::decode_imu(rec.payload.data(), rec.payload.size(), ir) &&
        ir.channel == list[0].id) {
      palm.push_back(ir);
    }
  }
  uint64_t total = 0;
  uint32_t got = 0;
  std::vector<sh_recorded_imu_sample> s(palm.size() + 5);
  ASSERT_EQ(sh_recording_get_imu_samples(r, list[0].id, 0, static_cast<uint32_t>(s.size()), &got,
                                         &total, s.data()),
            SH_OK);
  ASSERT_EQ(total, palm.size());
  ASSERT_EQ(got, palm.size());
  ASSERT_GT(got, 150u);
  for (size_t i = 0; i < palm.size(); ++i) {
    EXPECT_EQ(s[i].time_ns, palm[i].sample.time_ns);
    EXPECT_EQ(s[i].gyro_rad_s.x, palm[i].sample.gyro_rad_s.x());
    EXPECT_EQ(s[i].accel_m_s2.z, palm[i].sample.accel_m_s2.z());
    EXPECT_EQ(s[i].mag_uT.y, palm[i].sample.mag_uT.y());
    EXPECT_EQ(s[i].truth.w, palm[i].sample.truth.w());
    EXPECT_EQ(s[i].flags, uint32_t{SH_RECORDED_HAS_MAG | SH_RECORDED_HAS_TRUTH});
  }
  // Paging: from an offset, and past the end.
  ASSERT_EQ(sh_recording_get_imu_samples(r, list[0].id, 10, 3, &got, nullptr, s.data()), SH_OK);
  EXPECT_EQ(got, 3u);
  EXPECT_EQ(s[0].time_ns, palm[10].sample.time_ns);
  ASSERT_EQ(sh_recording_get_imu_samples(r, list[0].id, total, 3, &got, nullptr, s.data()), SH_OK);
  EXPECT_EQ(got, 0u);
  std::vector<sh_recorded_position_sample> p(1000);
  ASSERT_EQ(sh_recording_get_position_samples(r, list[3].id, 0, 1000, &got, &total, p.data()),
            SH_OK);
  EXPECT_EQ(got, total);
  EXPECT_GT(got, 100u);
  EXPECT_TRUE(p[0].flags & SH_RECORDED_TRACKED);
  EXPECT_EQ(info.imu_samples + info.position_samples,
            static_cast<uint64_t>(palm.size()) * 3 + total);

  // The session record.
  uint32_t size = 0;
  EXPECT_EQ(sh_recording_get_metadata(r, nullptr, 0, &size), SH_ERROR_SIZE_INSUFFICIENT);
  std::vector<char> text(size);
  ASSERT_EQ(sh_recording_get_metadata(r, text.data(), size, &size), SH_OK);
  EXPECT_NE(std::string(text.data()).find("\"format\":\"steadyhand-recording\""),
            std::string::npos);
  sh_recording_close(r);
}

TEST(RecordingReaderApi, DamageIsSkippedAndListed) {
  TempDir dir;
  auto bytes = steadyhand::testing::read_bytes(recorded_session(dir));
  const size_t mid = bytes.size() / 2;
  bytes[mid] ^= 0x5A;
  const std::string bad = dir.file("bad.shrec");
  steadyhand::testing::write_bytes(bad, bytes);
  sh_recording* r = open_ok(bad);
  ASSERT_NE(r, nullptr);
  sh_recording_info info{};
  info.struct_size = sizeof info;
  ASSERT_EQ(sh_recording_get_info(r, &info), SH_OK);
  ASSERT_EQ(info.damage_count, 1u);
  sh_recording_damage d{};
  ASSERT_EQ(sh_recording_get_damage(r, 0, &d), SH_OK);
  EXPECT_LE(d.offset, mid);
  EXPECT_GT(d.offset + d.length, mid);
  EXPECT_EQ(d.at_end, 0u);
  EXPECT_EQ(info.damaged_bytes, d.length);
  EXPECT_EQ(sh_recording_get_damage(r, 1, &d), SH_ERROR_NOT_FOUND);
  sh_recording_close(r);
  // Cut off: the damage runs to the end of the file.
  bytes.resize(bytes.size() - 20);
  steadyhand::testing::write_bytes(bad, bytes);
  r = open_ok(bad);
  ASSERT_EQ(sh_recording_get_info(r, &info), SH_OK);
  ASSERT_GE(info.damage_count, 1u);
  ASSERT_EQ(sh_recording_get_damage(r, info.damage_count - 1, &d), SH_OK);
  EXPECT_EQ(d.at_end, 1u);
  EXPECT_EQ(info.complete, 0u);
  sh_recording_close(r);
}

TEST(RecordingReaderApi, MisuseIsRefusedWithClearErrors) {
  TempDir dir;
  const std::string path = recorded_session(dir);
  sh_recording* r = nullptr;
  SH_EXPECT_MISUSE(sh_recording_open(nullptr, &r), SH_ERROR_INVALID_ARGUMENT, "path");
  SH_EXPECT_MISUSE(sh_recording_open(path.c_str(), nullptr), SH_ERROR_INVALID_ARGUMENT,
                   "out_recording");
  SH_EXPECT_MISUSE(sh_recording_open(dir.file("missing.shrec").c_str(), &r), SH_ERROR_IO,
                   "missing.shrec");
  EXPECT_EQ(r, nullptr);
  const std::string junk = dir.file("junk.shrec");
  steadyhand::testing::write_bytes(junk, std::vector<uint8_t>(64, 'x'));
  SH_EXPECT_MISUSE(sh_recording_open(junk.c_str(), &r), SH_ERROR_FORMAT, "junk.shrec");

  r = open_ok(path);
  auto list = channels_of(r);
  sh_recording_info info{};
  info.struct_size = 8;
  SH_EXPECT_MISUSE(sh_recording_get_info(r, &info), SH_ERROR_STRUCT_SIZE, "struct_size");
  uint32_t got = 0;
  sh_recorded_imu_sample s{};
  sh_recorded_position_sample p{};
  SH_EXPECT_MISUSE(sh_recording_get_imu_samples(r, list[3].id, 0, 1, &got, nullptr, &s),
                   SH_ERROR_NOT_FOUND, "not an IMU channel");
  SH_EXPECT_MISUSE(sh_recording_get_position_samples(r, list[0].id, 0, 1, &got, nullptr, &p),
                   SH_ERROR_NOT_FOUND, "an IMU channel");
  SH_EXPECT_MISUSE(sh_recording_get_imu_samples(r, 999, 0, 1, &got, nullptr, &s),
                   SH_ERROR_NOT_FOUND, "no channel 999");
  SH_EXPECT_MISUSE(sh_recording_get_imu_samples(r, list[0].id, 0, 1, nullptr, nullptr, &s),
                   SH_ERROR_INVALID_ARGUMENT, "out_count");
  SH_EXPECT_MISUSE(sh_recording_get_imu_samples(r, list[0].id, 0, 1, &got, nullptr, nullptr),
                   SH_ERROR_INVALID_ARGUMENT, "out_samples");
  char small[4];
  uint32_t size = 0;
  SH_EXPECT_MISUSE(sh_recording_get_metadata(r, small, sizeof small, &size),
                   SH_ERROR_SIZE_INSUFFICIENT, "capacity");
  EXPECT_GT(size, sizeof small);
  // A tracker is not a recording; a closed recording is not live.
  sh_tracker_desc d;
  sh_tracker_desc_init(&d);
  sh_tracker* t = nullptr;
  ASSERT_EQ(sh_tracker_create(&d, &t), SH_OK);
  info.struct_size = sizeof info;
  SH_EXPECT_MISUSE(sh_recording_get_info(reinterpret_cast<sh_recording*>(t), &info),
                   SH_ERROR_INVALID_HANDLE, "not a live recording handle");
  sh_recording_close(reinterpret_cast<sh_recording*>(t));  // not a recording: a no-op
  EXPECT_EQ(sh_tracker_is_running(t), 0);
  sh_tracker_destroy(t);
  sh_recording_close(r);
  SH_EXPECT_MISUSE(sh_recording_get_info(r, &info), SH_ERROR_INVALID_HANDLE,
                   "not a live recording handle");
  SH_EXPECT_MISUSE(sh_recording_get_info(nullptr, &info), SH_ERROR_INVALID_HANDLE, "NULL");
  sh_recording_close(r);        // twice: a no-op
  sh_recording_close(nullptr);  // a no-op
}
