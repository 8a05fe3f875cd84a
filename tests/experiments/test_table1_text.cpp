// format_table1 (what `steadyhand cube-stats` and the headless demo print): the paper's Table 1
// layout, read back as a person reads it, by column position.
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "steadyhand_experiments/cube_task.hpp"

using namespace steadyhand::experiments;

namespace {

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> v;
  std::istringstream in(s);
  std::string l;
  while (std::getline(in, l)) v.push_back(l);
  return v;
}

std::vector<TrialResult> trials() {
  // Front 2 3 4 5 (mean 3.5), left 1.5 x4, right 3 6 3 6, up 2.25 .. 3.75, down 10 2 4 4;
  // hand-checked in CubeStatsCli too. A slow trial makes the total need four digits left of
  // the point: 1234.5.
  std::vector<TrialResult> v(4);
  const double t[4][5] = {
      {2, 1.5, 3, 2.25, 10}, {3, 1.5, 6, 2.75, 2}, {4, 1.5, 3, 3.25, 4}, {5, 1.5, 6, 3.75, 1214}};
  for (size_t i = 0; i < 4; ++i) {
    v[i].trial = static_cast<int>(i) + 1;
    for (size_t c = 0; c < 5; ++c) {
      v[i].time_s[c] = t[i][c];
      v[i].total_s += t[i][c];
    }
  }
  return v;
}

}  // namespace

TEST(Table1Text, ThePapersRowsAndColumnsWithEveryValueUnderItsHeader) {
  Table1 table = table1(trials());
  std::string text = format_table1(table);
  std::printf("%s", text.c_str());
  std::vector<std::string> lines = lines_of(text);
  ASSERT_EQ(lines.size(), 8u) << "caption, spanner, headers, 4 rows, n";
  EXPECT_EQ(lines[0].rfind("Table 1.", 0), 0u);
  // The header row: the stub header, then the six column headers in the paper's order.
  const std::string& header = lines[2];
  EXPECT_EQ(header.rfind("Statistic values", 0), 0u) << header;
  const char* headers[] = {"1st cube (front)", "2nd cube (left)", "3rd cube (right)",
                           "4th cube (up)",    "5th cube (down)", "Total time"};
  std::vector<size_t> end_col;  // one past each header's last character
  size_t from = 0;
  for (const char* h : headers) {
    size_t at = header.find(h, from);
    ASSERT_NE(at, std::string::npos) << h << " in order in: " << header;
    end_col.push_back(at + std::string(h).size());
    from = end_col.back();
  }
  // "Time in seconds" spans the six time columns, not the statistic names.
  const std::string& span = lines[1];
  size_t s_at = span.find("Time in seconds");
  ASSERT_NE(s_at, std::string::npos) << span;
  size_t span_begin = span.find_first_not_of(' ');
  EXPECT_GE(span_begin, std::string("Statistic values").size()) << span;
  EXPECT_GE(s_at, header.find(headers[0]));
  EXPECT_LE(span.size(), end_col.back()) << span;
  EXPECT_GE(span.size(), end_col.back() - 1) << "reaches the last column: " << span;
  // Rows Mean, SD, Min, Max; each value ends in its header's last column and is the statistic.
  const char* rows[] = {"Mean", "SD", "Min", "Max"};
  for (int r = 0; r < 4; ++r) {
    const std::string& l = lines[static_cast<size_t>(3 + r)];
    SCOPED_TRACE(l);
    ASSERT_EQ(l.rfind(rows[r], 0), 0u);
    for (int c = 0; c < 6; ++c) {
      size_t end = end_col[static_cast<size_t>(c)];
      ASSERT_LE(end, l.size());
      EXPECT_NE(l[end - 1], ' ') << "column " << c << " is right-aligned under its header";
      EXPECT_TRUE(end == l.size() || l[end] == ' ');
      size_t begin = l.rfind(' ', end - 1) + 1;
      double v = std::strtod(l.substr(begin, end - begin).c_str(), nullptr);
      EXPECT_NEAR(v, table1_value(table, r, c), 0.005) << "row " << rows[r] << " column " << c;
    }
  }
  EXPECT_NEAR(table1_value(table, 0, 0), 3.5, 1e-12);
  EXPECT_NEAR(table1_value(table, 3, 5), 1214 + 5 + 1.5 + 6 + 3.75, 1e-9);
  EXPECT_NE(lines[7].find("n = 4 trials"), std::string::npos) << lines[7];
}
