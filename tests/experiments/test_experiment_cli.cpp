// `steadyhand cube-stats` and `steadyhand static-test`, run as a user runs them.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <stb_image.h>

#include "common/run_process.hpp"

using namespace steadyhand::testing;

namespace {

std::string cli() {
  const char* c = std::getenv("STEADYHAND_CLI");
  return c ? c : "";
}

std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream f(path);
  std::string line;
  while (std::getline(f, line)) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream ss(line);
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

}  // namespace

TEST(CubeStatsCli, ReproducesHandCheckedTable1OverTwoFiles) {
  ASSERT_FALSE(cli().empty()) << "STEADYHAND_CLI not set";
  TempDir dir("cubestats");
  // Four trials in two files. Hand-checked (sample SD, n - 1):
  //   front 2 3 4 5           mean 3.5  sd sqrt(5/3)  = 1.291  min 2    max 5
  //   left  1.5 x4            mean 1.5  sd 0                   min 1.5  max 1.5
  //   right 3 6 3 6           mean 4.5  sd sqrt(3)    = 1.732  min 3    max 6
  //   up    2.25 2.75 3.25 3.75 mean 3  sd sqrt(1.25/3) = 0.645 min 2.25 max 3.75
  //   down  10 2 4 4          mean 5    sd sqrt(12)   = 3.464  min 2    max 10
  //   total 18.75 15.25 15.75 20.25  mean 17.5  sd sqrt(5.75) = 2.398  min 15.25  max 20.25
  const char* header = "subject_id,trial,front_s,left_s,right_s,up_s,down_s,total_s\n";
  {
    std::ofstream a(dir / "a.csv");
    a << header << "S01,1,2,1.5,3,2.25,10,18.75\nS01,2,3,1.5,6,2.75,2,15.25\n";
    std::ofstream b(dir / "b.csv");
    b << header << "S02,1,4,1.5,3,3.25,4,15.75\r\nS02,2,5,1.5,6,3.75,4,20.25\r\n";
  }
  ProcessResult r =
      run_process(shell_quote(cli()) + " cube-stats " + shell_quote(dir / "a.csv") + " " +
                  shell_quote(dir / "b.csv") + " -o " + shell_quote(dir / "t.csv") + " 2>&1");
  std::printf("%s", r.out.c_str());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  auto rows = read_csv(dir / "t.csv");
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_EQ(rows[0][0], "statistic");
  EXPECT_EQ(rows[0][6], "total_s");
  const std::map<std::string, std::vector<double>> expected = {
      {"n", {4, 4, 4, 4, 4, 4}},
      {"mean", {3.5, 1.5, 4.5, 3.0, 5.0, 17.5}},
      {"sd", {1.291, 0.0, 1.732, 0.645, 3.464, 2.398}},
      {"min", {2, 1.5, 3, 2.25, 2, 15.25}},
      {"max", {5, 1.5, 6, 3.75, 10, 20.25}}};
  for (size_t i = 1; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), 7u);
    auto it = expected.find(rows[i][0]);
    ASSERT_NE(it, expected.end()) << rows[i][0];
    for (size_t c = 0; c < 6; ++c) {
      EXPECT_NEAR(std::strtod(rows[i][c + 1].c_str(), nullptr), it->second[c], 0.0006)
          << rows[i][0] << " column " << c;
    }
  }
  // The printed table has the paper's rows.
  EXPECT_NE(r.out.find("Mean"), std::string::npos);
  EXPECT_NE(r.out.find("17.50"), std::string::npos);
}

TEST(CubeStatsCli, BadFilesGiveAClearErrorNamingTheLine) {
  TempDir dir("cubestats-bad");
  {
    std::ofstream a(dir / "wrong_header.csv");
    a << "time,cube\n1,2\n";
    std::ofstream b(dir / "bad_number.csv");
    b << "subject_id,trial,front_s,left_s,right_s,up_s,down_s,total_s\nS,1,2,x,3,4,5,14\n";
    std::ofstream c(dir / "short.csv");
    c << "subject_id,trial,front_s,left_s,right_s,up_s,down_s,total_s\nS,1,2,3\n";
  }
  ProcessResult r = run_process(shell_quote(cli()) + " cube-stats " +
                                shell_quote(dir / "wrong_header.csv") + " 2>&1");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("not a cube-task results file"), std::string::npos) << r.out;
  r = run_process(shell_quote(cli()) + " cube-stats " + shell_quote(dir / "bad_number.csv") +
                  " 2>&1");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("bad_number.csv:2"), std::string::npos) << r.out;
  r = run_process(shell_quote(cli()) + " cube-stats " + shell_quote(dir / "short.csv") + " 2>&1");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("expected 8 columns"), std::string::npos) << r.out;
  r = run_process(shell_quote(cli()) + " cube-stats " + shell_quote(dir / "missing.csv") + " 2>&1");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("cannot open"), std::string::npos) << r.out;
  r = run_process(shell_quote(cli()) + " cube-stats 2>&1");
  EXPECT_EQ(r.exit_code, 2);
}

TEST(StaticTestCli, ShortSimulatedSessionDriftsWithOffAndNotWithPaper) {
  ASSERT_FALSE(cli().empty()) << "STEADYHAND_CLI not set";
  TempDir dir("static");
  ProcessResult r = run_process(shell_quote(cli()) + " static-test --minutes 1 --period 2 -o " +
                                shell_quote(dir.path()) + " 2>&1");
  std::printf("%s", r.out.c_str());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  auto rows = read_csv(dir / "static_test.csv");
  ASSERT_GT(rows.size(), 10u);
  ASSERT_EQ(rows[0], (std::vector<std::string>{"t_s", "segment", "mode", "qx", "qy", "qz", "qw",
                                               "drift_deg", "error_deg"}));
  struct Series {
    std::vector<double> t, drift, err;
  };
  std::map<std::pair<std::string, std::string>, Series> series;
  for (size_t i = 1; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), 9u) << i;
    Series& s = series[{rows[i][1], rows[i][2]}];
    s.t.push_back(std::strtod(rows[i][0].c_str(), nullptr));
    double q2 = 0;
    for (int c = 3; c < 7; ++c)
      q2 += std::pow(std::strtod(rows[i][static_cast<size_t>(c)].c_str(), nullptr), 2);
    EXPECT_NEAR(q2, 1.0, 1e-3) << "row " << i << " is not a unit quaternion";
    s.drift.push_back(std::strtod(rows[i][7].c_str(), nullptr));
    s.err.push_back(std::strtod(rows[i][8].c_str(), nullptr));
  }
  // Three segments x OFF, PAPER, IMPROVED.
  EXPECT_EQ(series.size(), 9u);
  for (const char* seg : {"palm", "index_proximal", "index_intermediate"}) {
    for (const char* mode : {"OFF", "PAPER", "IMPROVED"}) {
      auto it = series.find({seg, mode});
      ASSERT_NE(it, series.end()) << seg << " " << mode;
      const Series& s = it->second;
      ASSERT_GE(s.t.size(), 25u) << seg << " " << mode;
      EXPECT_GT(s.t.back(), 55.0);
      EXPECT_LE(s.t.back(), 60.01);
      std::printf(
          "%-19s %-8s drift after %.0f s: %.3f deg (half-way %.3f), error to truth %.3f deg\n", seg,
          mode, s.t.back(), s.drift.back(), s.drift[s.drift.size() / 2], s.err.back());
      if (std::string(mode) == "OFF") {
        // Default sim biases 0.5 / 1 / 2 deg/s: at least 20 deg after ~57 s, growing steadily.
        EXPECT_GT(s.drift.back(), 20.0) << seg;
        double half = s.drift[s.drift.size() / 2];
        EXPECT_GT(half, 0.35 * s.drift.back()) << seg;
        EXPECT_LT(half, 0.65 * s.drift.back()) << seg;
        EXPECT_GT(s.err.back(), 20.0) << seg;
      } else {
        EXPECT_LT(s.drift.back(), 1.0) << seg << " " << mode;
        EXPECT_LT(s.err.back(), 1.0) << seg << " " << mode;
      }
    }
  }
  int w = 0, h = 0, n = 0;
  unsigned char* px = stbi_load((dir / "static_test.png").c_str(), &w, &h, &n, 3);
  ASSERT_NE(px, nullptr) << "static_test.png is not a PNG";
  EXPECT_EQ(w, 1500);
  EXPECT_EQ(h, 900);
  // All four component colours are drawn (qx red, qy green, qz blue, qw near black).
  int seen[4] = {0, 0, 0, 0};
  for (int i = 0; i < w * h; ++i) {
    const unsigned char* p = px + 3 * i;
    if (p[0] == 214 && p[1] == 39 && p[2] == 40) ++seen[0];
    if (p[0] == 44 && p[1] == 160 && p[2] == 44) ++seen[1];
    if (p[0] == 31 && p[1] == 119 && p[2] == 180) ++seen[2];
    if (p[0] == 30 && p[1] == 30 && p[2] == 30) ++seen[3];
  }
  stbi_image_free(px);
  for (int c = 0; c < 4; ++c) EXPECT_GT(seen[c], 200) << "component " << c;
}

TEST(StaticTestCli, BadArgumentsAndSourcesAreClearErrors) {
  TempDir dir("static-bad");
  ProcessResult r = run_process(shell_quote(cli()) + " static-test --minutes -3 2>&1");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  r = run_process(shell_quote(cli()) + " static-test --minutes 0.1 -o " + shell_quote(dir.path()) +
                  " 'sim:?colour=red' 2>&1");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("colour"), std::string::npos) << r.out;
}

// The documented offline path (issue 15): record, then `static-test --replay` and `stream` on
// the recording at speed=max. Both step the recording sample by sample, so nothing is lost to
// the polling: every row has data, and the stream prints the whole recording, not its end.
TEST(StaticTestCli, ReplayedRecordingGivesEveryRowAndTheWholeStream) {
  ASSERT_FALSE(cli().empty()) << "STEADYHAND_CLI not set";
  TempDir dir("static-replay");
  std::string rec = dir.path() + "/s.rec";
  ProcessResult r = run_process(shell_quote(cli()) + " record " +
                                shell_quote("sim:?motion=static&realtime=0&duration_s=8") + " -o " +
                                shell_quote(rec) + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  r = run_process(shell_quote(cli()) + " static-test --replay " + shell_quote(rec) +
                  " --minutes 0.05 -o " + shell_quote(dir.path()) + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(r.out.find("no data"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("no IMU sample"), std::string::npos) << r.out;
  auto rows = read_csv(dir.path() + "/static_test.csv");
  std::map<std::string, int> per_series;
  for (size_t i = 1; i < rows.size(); ++i) {
    if (rows[i].size() >= 3) ++per_series[rows[i][1] + "/" + rows[i][2]];
  }
  EXPECT_EQ(per_series.size(), 9u) << r.out;  // 3 segments x OFF, PAPER, IMPROVED
  // The stream: --rate 10 over 8 s of recorded time, 3 measured IMU segments: about 80 rows
  // each (a polling reader at speed=max saw one).
  r = run_process(shell_quote(cli()) + " stream --measured " +
                  shell_quote("replay:" + rec + "?speed=max") + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  std::istringstream lines(r.out);
  std::string line;
  int palm = 0;
  double last_t = -1;
  bool ordered = true;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream f(line);
    double t;
    std::string hand, segment;
    f >> t >> hand >> segment;
    if (segment != "palm") continue;
    ++palm;
    ordered = ordered && t >= last_t;
    last_t = t;
  }
  EXPECT_GE(palm, 75) << r.out.substr(0, 2000);
  EXPECT_LE(palm, 85);
  EXPECT_TRUE(ordered);
  EXPECT_GT(last_t, 7.5);  // the recording's own time, to its end
}
