// The command line: `steadyhand export` writes the expected CSV; a `steadyhand record` process
// killed with SIGKILL leaves a readable file with every complete record and no gap.
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <gtest/gtest.h>

#include "common/robustness_log.hpp"
#include "record/reader.hpp"
#include "record/record_helpers.hpp"

extern char** environ;

using namespace steadyhand;
using steadyhand::testing::TempDir;

namespace {

std::string cli() {
  const char* p = std::getenv("STEADYHAND_CLI");
  return p ? p : "";
}

pid_t spawn(const std::vector<std::string>& args, const std::string& out_file) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, (out_file + ".err").c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

int run(const std::vector<std::string>& args, const std::string& out_file) {
  pid_t pid = spawn(args, out_file);
  if (pid < 0) return -1;
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    rows.push_back(cells);
  }
  return rows;
}

}  // namespace

TEST(RecordCli, ExportWritesTheSamplesAsCsv) {
  ASSERT_FALSE(cli().empty()) << "STEADYHAND_CLI is not set (run through ctest)";
  TempDir dir;
  std::string file = dir.file("s.shrec");
  steadyhand::testing::run_captured({"sim:?realtime=0&duration_s=0.2"}, SH_FILTER_MODE_PAPER, file);
  ASSERT_EQ(run({cli(), "export", file, "--csv", dir.file("csv")}, dir.file("export.out")), 0);
  auto imu = read_csv(dir.file("csv/imu.csv"));
  auto pos = read_csv(dir.file("csv/position.csv"));
  auto chans = read_csv(dir.file("csv/channels.csv"));
  ASSERT_EQ(imu.size(), 1u + 21u * 3u);
  ASSERT_EQ(pos.size(), 1u + 21u);
  ASSERT_EQ(chans.size(), 1u + 4u);
  ASSERT_EQ(imu[0].size(), 19u);
  EXPECT_EQ(imu[0][0], "channel");
  EXPECT_EQ(imu[0][4], "gyro_x_rad_s");
  EXPECT_EQ(imu[0][7], "accel_x_m_s2");
  EXPECT_EQ(imu[0][11], "mag_x_uT");
  EXPECT_EQ(chans[1][3], "imu");
  EXPECT_EQ(chans[1][7], "palm");
  EXPECT_EQ(chans[4][3], "position");
  // Every value equals the recorded float exactly (9 significant digits round-trip).
  record::ReadAll all = record::read_all(file);
  size_t row = 1;
  for (const auto& r : all.records) {
    if (r.type != record::kImu) continue;
    record::ImuRecord s;
    ASSERT_TRUE(record::decode_imu(r.payload.data(), r.payload.size(), s));
    const auto& c = imu[row++];
    ASSERT_EQ(c.size(), 19u);
    EXPECT_EQ(std::stoul(c[0]), s.channel);
    EXPECT_EQ(std::stoll(c[1]), s.sample.time_ns);
    EXPECT_EQ(std::stof(c[4]), s.sample.gyro_rad_s.x());
    EXPECT_EQ(std::stof(c[9]), s.sample.accel_m_s2.z());
    EXPECT_EQ(std::stof(c[13]), s.sample.mag_uT.z());
    EXPECT_EQ(c[10], "1");
  }
  EXPECT_EQ(row, imu.size());
  EXPECT_EQ(std::stof(pos[1][6]), 1.0f);  // the simulator's wrist starts at y = 1 m
  std::ifstream sj(dir.file("csv/session.json"));
  std::string session((std::istreambuf_iterator<char>(sj)), std::istreambuf_iterator<char>());
  EXPECT_NE(session.find("\"subject\": \"T1\""), std::string::npos) << session;

  // A damaged file still exports, and the damage is reported with its offset.
  std::vector<uint8_t> bytes = steadyhand::testing::read_bytes(file);
  size_t at = all.records[10].offset;
  bytes[at + 20] ^= 0xFF;
  steadyhand::testing::write_bytes(dir.file("bad.shrec"), bytes);
  ASSERT_EQ(
      run({cli(), "export", dir.file("bad.shrec"), "--csv", dir.file("csv2")}, dir.file("bad.out")),
      0);
  std::ifstream err(dir.file("bad.out.err"));
  std::string text((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("corrupt record at byte " + std::to_string(at)), std::string::npos) << text;
  // Usage and missing files.
  EXPECT_EQ(run({cli(), "export", file}, dir.file("u.out")), 2);
  EXPECT_EQ(
      run({cli(), "export", dir.file("none.shrec"), "--csv", dir.file("c3")}, dir.file("n.out")),
      1);
}

TEST(RecordCli, KillMinus9LeavesEveryCompleteRecordReadable) {
  ASSERT_FALSE(cli().empty()) << "STEADYHAND_CLI is not set (run through ctest)";
  TempDir dir;
  std::string file = dir.file("killed.shrec");
  pid_t pid = spawn({cli(), "record", "sim:?rate_hz=200", "-o", file, "--quiet", "--subject", "K9"},
                    dir.file("rec.out"));
  ASSERT_GT(pid, 0);
  // Wait until a good part of a second has been written (real-time simulator, 200 Hz x 4).
  struct stat sb {};
  for (int i = 0; i < 1000; ++i) {
    if (stat(file.c_str(), &sb) == 0 && sb.st_size > 60 * 1024) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status));
  ASSERT_GT(sb.st_size, 60 * 1024) << "the recording did not grow";

  record::ReadAll all = record::read_all(file);
  ASSERT_LE(all.issues.size(), 1u);
  if (!all.issues.empty()) {
    EXPECT_TRUE(all.issues[0].at_end) << record::Reader::describe(all.issues[0]);
  }
  ASSERT_GT(all.records.size(), 100u);
  EXPECT_EQ(all.records.front().type, record::kSession);
  EXPECT_NE(all.records.front().text().find("K9"), std::string::npos);
  // No gap: every channel's samples are 5 ms apart from the first to the last.
  std::map<uint32_t, std::vector<int64_t>> times;
  for (const auto& r : all.records) {
    if (r.type != record::kImu) continue;
    record::ImuRecord s;
    ASSERT_TRUE(record::decode_imu(r.payload.data(), r.payload.size(), s));
    times[s.channel].push_back(s.sample.time_ns);
  }
  ASSERT_EQ(times.size(), 3u);
  int64_t missing = 0;  // samples absent between each channel's first and last recorded one
  for (const auto& [ch, t] : times) {
    missing += (t.back() - t.front()) / 5'000'000 + 1 - static_cast<int64_t>(t.size());
  }
  for (const auto& [ch, t] : times) {
    ASSERT_GT(t.size(), 50u);
    for (size_t i = 1; i < t.size(); ++i)
      ASSERT_EQ(t[i] - t[i - 1], 5'000'000) << "channel " << ch << " sample " << i;
  }
  steadyhand::testing::log_fault(
      "recording", "kill -9 of a recording process", 1, missing == 0 ? 1 : 0,
      "every complete record readable, no gap in any channel's samples, only a torn tail reported",
      std::to_string(all.records.size()) + " intact records, " +
          std::to_string(all.issues.empty() ? size_t{0}
                                            : static_cast<size_t>(all.issues[0].length)) +
          " bytes of torn tail",
      missing);
  std::printf("killed after %lld bytes: %zu intact records, %zu bytes of torn tail\n",
              static_cast<long long>(sb.st_size), all.records.size(),
              all.issues.empty() ? size_t{0} : static_cast<size_t>(all.issues[0].length));
}
