// The recording format: CRC-32C, bit-exact sample encoding, and damage. A real recording of
// the simulator is cut at every byte offset and has every byte flipped in turn: the reader
// must return exactly the intact records, report the damage at its byte offset, never
// crash (this test runs under ASan+UBSan in CI). Future versions are refused by name.
#include <gtest/gtest.h>

#include "base/error.hpp"
#include "common/robustness_log.hpp"
#include "record/crc32c.hpp"
#include "record/format.hpp"
#include "record/reader.hpp"
#include "record/record_helpers.hpp"

using namespace steadyhand;
using namespace steadyhand::record;
using steadyhand::testing::TempDir;

namespace {

/// A small real recording: 0.05 s of the simulator (6 steps x 4 channels + metadata).
std::vector<uint8_t> small_recording(const TempDir& dir) {
  std::string path = dir.file("small.shrec");
  steadyhand::testing::run_captured({"sim:?realtime=0&duration_s=0.05"}, SH_FILTER_MODE_PAPER,
                                    path);
  return steadyhand::testing::read_bytes(path);
}

/// Offsets and sizes of the records of an intact file, by walking the framing.
std::vector<std::pair<size_t, size_t>> layout(const std::vector<uint8_t>& b) {
  std::vector<std::pair<size_t, size_t>> out;
  for (size_t i = kPreambleSize; i + kRecordHeaderSize <= b.size();) {
    size_t n = kRecordHeaderSize + get_u32(&b[i + 4]);
    out.emplace_back(i, n);
    i += n;
  }
  return out;
}

}  // namespace

TEST(RecordFormat, Crc32cMatchesTheStandardCheckValue) {
  const char* s = "123456789";
  EXPECT_EQ(crc32c(s, 9), 0xE3069283u);
  EXPECT_EQ(crc32c(s + 4, 5, crc32c(s, 4)), 0xE3069283u);  // incremental
  EXPECT_EQ(crc32c("", 0), 0u);
  uint8_t zeros[32] = {};
  EXPECT_EQ(crc32c(zeros, 32), 0x8A9136AAu);  // RFC 3720 B.4
}

TEST(RecordFormat, SamplesRoundTripBitExact) {
  ImuRecord r;
  r.channel = 7;
  r.arrival_ns = 123456789012;
  r.sample.time_ns = -5;
  r.sample.device_time_ns = 42;
  r.sample.gyro_rad_s = Eigen::Vector3f(0.1f, -1e-30f, std::numeric_limits<float>::quiet_NaN());
  r.sample.accel_m_s2 = Eigen::Vector3f(9.81f, 0, -0.0f);
  r.sample.mag_uT = Eigen::Vector3f(1, 2, 3);
  r.sample.has_mag = false;
  r.sample.has_truth = true;
  r.sample.truth = Eigen::Quaternionf(0.5f, 0.5f, -0.5f, 0.5f);
  uint8_t buf[kMaxSamplePayload];
  size_t n = encode_imu(r, buf);
  EXPECT_EQ(n, kImuPayloadBase + kImuPayloadTruth);
  ImuRecord d;
  ASSERT_TRUE(decode_imu(buf, n, d));
  EXPECT_EQ(d.channel, 7u);
  EXPECT_EQ(d.arrival_ns, r.arrival_ns);
  EXPECT_EQ(d.sample.time_ns, -5);
  EXPECT_EQ(d.sample.device_time_ns, 42);
  EXPECT_FALSE(d.sample.has_mag);
  EXPECT_EQ(std::memcmp(d.sample.gyro_rad_s.data(), r.sample.gyro_rad_s.data(), 12),
            0);  // NaN, -0 kept
  EXPECT_EQ(std::memcmp(d.sample.accel_m_s2.data(), r.sample.accel_m_s2.data(), 12), 0);
  EXPECT_EQ(std::memcmp(d.sample.truth.coeffs().data(), r.sample.truth.coeffs().data(), 16), 0);
  EXPECT_FALSE(decode_imu(buf, n - 1, d));  // size must match the flags

  PositionRecord p;
  p.channel = 3;
  p.sample.tracked = false;
  p.sample.position_m = Eigen::Vector3f(0.25f, 1.5f, -0.125f);
  n = encode_position(p, buf);
  EXPECT_EQ(n, kPosPayloadBase);
  PositionRecord q;
  ASSERT_TRUE(decode_position(buf, n, q));
  EXPECT_FALSE(q.sample.tracked);
  EXPECT_EQ(q.sample.position_m, p.sample.position_m);
}

TEST(RecordFormat, CutAtEveryByteOffsetYieldsExactlyTheCompleteRecords) {
  TempDir dir;
  std::vector<uint8_t> file = small_recording(dir);
  auto recs = layout(file);
  ASSERT_GT(recs.size(), 20u);
  ASSERT_EQ(recs.back().first + recs.back().second, file.size())
      << "the intact file must parse fully";
  size_t checked = 0, exact = 0;
  for (size_t cut = 0; cut <= file.size(); ++cut) {
    std::vector<uint8_t> part(file.begin(), file.begin() + static_cast<long>(cut));
    if (cut < kPreambleSize) {
      try {
        read_all(part);
        ADD_FAILURE() << "a " << cut << "-byte file was accepted";
      } catch (const Error& e) {
        EXPECT_EQ(e.code(), SH_ERROR_FORMAT);
        EXPECT_NE(std::string(e.what()).find("recording"), std::string::npos) << e.what();
        exact += e.code() == SH_ERROR_FORMAT;
      }
      ++checked;
      continue;
    }
    ReadAll all = read_all(part);
    size_t complete = 0;
    while (complete < recs.size() && recs[complete].first + recs[complete].second <= cut)
      ++complete;
    ASSERT_EQ(all.records.size(), complete) << "cut at " << cut;
    for (size_t i = 0; i < complete; ++i) {
      ASSERT_EQ(all.records[i].offset, recs[i].first);
      ASSERT_EQ(all.records[i].payload.size() + kRecordHeaderSize, recs[i].second);
      ASSERT_EQ(std::memcmp(all.records[i].payload.data(), &file[recs[i].first + kRecordHeaderSize],
                            all.records[i].payload.size()),
                0);
    }
    bool on_boundary =
        cut == kPreambleSize ||
        (complete > 0 && recs[complete - 1].first + recs[complete - 1].second == cut);
    if (on_boundary) {
      EXPECT_TRUE(all.issues.empty()) << "cut at " << cut;
    } else {
      ASSERT_EQ(all.issues.size(), 1u) << "cut at " << cut;
      EXPECT_TRUE(all.issues[0].at_end);
      EXPECT_EQ(all.issues[0].offset, recs[complete].first) << "cut at " << cut;
      EXPECT_EQ(all.issues[0].length, cut - recs[complete].first);
      EXPECT_NE(
          Reader::describe(all.issues[0]).find("byte " + std::to_string(recs[complete].first)),
          std::string::npos);
    }
    ++checked;
    ++exact;  // every ASSERT above held: exactly the complete records, the tail reported
  }
  std::printf("cut a %zu-byte recording (%zu records) at every offset: %zu cuts checked\n",
              file.size(), recs.size(), checked);
  steadyhand::testing::log_fault(
      "recording", "truncated file (cut at every byte offset)", checked, exact,
      "exactly the complete records before the cut; the torn tail reported at its offset",
      std::to_string(file.size()) + "-byte recording of " + std::to_string(recs.size()) +
          " records",
      0);
}

TEST(RecordFormat, EveryFlippedByteIsReportedAtItsRecordAndSkipped) {
  TempDir dir;
  std::vector<uint8_t> file = small_recording(dir);
  auto recs = layout(file);
  size_t survived = 0;
  for (size_t pos = 0; pos < file.size(); ++pos) {
    std::vector<uint8_t> bad = file;
    bad[pos] ^= 0x5A;
    if (pos < kPreambleSize) {
      EXPECT_THROW(read_all(bad), Error) << "damaged preamble byte " << pos << " accepted";
      ++survived;
      continue;
    }
    size_t hit = 0;
    while (!(recs[hit].first <= pos && pos < recs[hit].first + recs[hit].second)) ++hit;
    ReadAll all = read_all(bad);
    ASSERT_EQ(all.records.size(), recs.size() - 1) << "flipped byte " << pos;
    ASSERT_EQ(all.issues.size(), 1u) << "flipped byte " << pos;
    EXPECT_EQ(all.issues[0].offset, recs[hit].first) << "flipped byte " << pos;
    EXPECT_EQ(all.issues[0].length, recs[hit].second) << "flipped byte " << pos;
    for (size_t i = 0, j = 0; i < recs.size(); ++i) {
      if (i == hit) continue;
      ASSERT_EQ(all.records[j++].offset, recs[i].first) << "flipped byte " << pos;
    }
    ++survived;
  }
  // Only the damaged record is lost; every other record is returned intact.
  steadyhand::testing::log_fault(
      "recording", "corrupted byte (every byte flipped in turn)", file.size(), survived,
      "the damaged record reported at its offset and skipped, all others read",
      std::to_string(file.size()) + "-byte recording of " + std::to_string(recs.size()) +
          " records",
      0);
}

TEST(RecordFormat, GarbageBetweenRecordsIsSkippedAndReported) {
  TempDir dir;
  std::vector<uint8_t> file = small_recording(dir);
  auto recs = layout(file);
  size_t at = recs[5].first;
  std::vector<uint8_t> junk = {'S', 'R', 'E', 'C', 0x10, 0, 0, 0, 1, 2, 3};  // a false sync too
  file.insert(file.begin() + static_cast<long>(at), junk.begin(), junk.end());
  std::string path = dir.file("junk.shrec");
  steadyhand::testing::write_bytes(path, file);
  ReadAll all = read_all(path);
  EXPECT_EQ(all.records.size(), recs.size());
  ASSERT_EQ(all.issues.size(), 1u);
  EXPECT_EQ(all.issues[0].offset, at);
  EXPECT_EQ(all.issues[0].length, junk.size());
  EXPECT_FALSE(all.issues[0].at_end);
}

TEST(RecordFormat, FutureVersionAndForeignFilesAreRejectedWithAMessage) {
  TempDir dir;
  std::vector<uint8_t> file = small_recording(dir);
  encode_preamble(file.data(), kFormatVersion + 1);
  std::string path = dir.file("future.shrec");
  steadyhand::testing::write_bytes(path, file);
  try {
    read_all(path);
    ADD_FAILURE() << "a version " << kFormatVersion + 1 << " file was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), SH_ERROR_FORMAT);
    EXPECT_NE(std::string(e.what()).find("format version 2 is newer than this library reads (1)"),
              std::string::npos)
        << e.what();
  }
  // The same through the public API: the replay source refuses it when added.
  sh_tracker_desc desc;
  sh_tracker_desc_init(&desc);
  sh_tracker* t = nullptr;
  ASSERT_EQ(sh_tracker_create(&desc, &t), SH_OK);
  EXPECT_EQ(sh_tracker_add_source(t, ("replay:" + path).c_str(), nullptr), SH_ERROR_FORMAT);
  EXPECT_NE(std::string(sh_get_last_error_message()).find("newer"), std::string::npos)
      << sh_get_last_error_message();
  std::string text = dir.file("notes.txt");
  steadyhand::testing::write_bytes(
      text, std::vector<uint8_t>{'h', 'e', 'l', 'l', 'o', '\n', 'x', 'y', 'z', 'w', 'v', 'u', 't',
                                 's', 'r', 'q', 'p'});
  EXPECT_EQ(sh_tracker_add_source(t, ("replay:" + text).c_str(), nullptr), SH_ERROR_FORMAT);
  EXPECT_NE(std::string(sh_get_last_error_message()).find("not a steadyhand recording"),
            std::string::npos);
  EXPECT_EQ(sh_tracker_add_source(t, ("replay:" + dir.file("absent.shrec")).c_str(), nullptr),
            SH_ERROR_IO);
  EXPECT_EQ(sh_tracker_add_source(t, ("replay:" + path + "?speed=fast").c_str(), nullptr),
            SH_ERROR_URI);
  EXPECT_NE(std::string(sh_get_last_error_message()).find("speed"), std::string::npos);
  sh_tracker_destroy(t);
}

TEST(RecordFormat, UnknownRecordTypesOfTheSameVersionAreSkipped) {
  TempDir dir;
  std::vector<uint8_t> file = small_recording(dir);
  size_t before = layout(file).size();
  const char payload[] = "future";
  append_record(file, 0x7777, payload, sizeof(payload));
  std::string path = dir.file("extra.shrec");
  steadyhand::testing::write_bytes(path, file);
  ReadAll all = read_all(path);
  ASSERT_EQ(all.records.size(), before + 1);
  EXPECT_EQ(all.records.back().type, 0x7777);
  EXPECT_TRUE(all.issues.empty());
}
