#include "steadyhand_experiments/cube_task.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace steadyhand::experiments {

namespace {
const char* const kCubeNames[kRedCubes] = {"front", "left", "right", "up", "down"};
// Right-handed Y-up: front is -Z (forward), left -X, right +X, up +Y, down -Y.
const Vec3 kOffsetsYUp[kRedCubes] = {{0, 0, -kCubeDistance_m},
                                     {-kCubeDistance_m, 0, 0},
                                     {kCubeDistance_m, 0, 0},
                                     {0, kCubeDistance_m, 0},
                                     {0, -kCubeDistance_m, 0}};
const char* const kResultsHeader = "subject_id,trial,front_s,left_s,right_s,up_s,down_s,total_s";
}  // namespace

const char* cube_name(int i) { return i >= 0 && i < kRedCubes ? kCubeNames[i] : "?"; }

Vec3 red_cube_offset(int i, sh_convention convention) {
  Vec3 v = kOffsetsYUp[std::clamp(i, 0, kRedCubes - 1)];
  switch (convention) {
    case SH_CONVENTION_UNITY: return {v.x, v.y, -v.z};
    case SH_CONVENTION_ENU: return {v.x, -v.z, v.y};
    default: return v;
  }
}

CubeTask::CubeTask(const CubeTaskConfig& config) : config_(config) {
  sh_cube_task_desc d;
  sh_cube_task_desc_init(&d);
  d.trials = static_cast<uint32_t>(std::max(config_.trials, 1));
  d.hand = config_.hand;
  d.convention = config_.convention;
  std::snprintf(d.subject_id, sizeof d.subject_id, "%s", config_.subject_id.c_str());
  sh_result r = sh_cube_task_create(&d, &task_);
  if (SH_FAILED(r)) {
    throw std::runtime_error(std::string("sh_cube_task_create: ") + sh_result_string(r) + " - " +
                             sh_get_last_error_message());
  }
  config_.trials = static_cast<int>(d.trials);
  refresh();
}

CubeTask::~CubeTask() { sh_cube_task_destroy(task_); }

void CubeTask::on_pose(const sh_hand_pose& pose) {
  sh_cube_task_update(task_, &pose);
  refresh();
}

void CubeTask::on_event(const sh_event& event) {
  sh_cube_task_handle_event(task_, &event);
  refresh();
}

void CubeTask::refresh() {
  state_.struct_size = sizeof state_;
  sh_cube_task_get_state(task_, &state_);
  current_.assign(state_.times_s, state_.times_s + std::min<uint32_t>(state_.times_count, 5));
  while (results_.size() < state_.trials_done) {
    sh_cube_trial tr{};
    tr.struct_size = sizeof tr;
    if (SH_FAILED(sh_cube_task_get_trial(task_, static_cast<uint32_t>(results_.size()), &tr)))
      break;
    TrialResult r;
    r.subject_id = config_.subject_id;
    r.trial = static_cast<int>(tr.trial);
    for (size_t i = 0; i < static_cast<size_t>(kRedCubes); ++i) r.time_s[i] = tr.time_s[i];
    r.total_s = tr.total_s;
    results_.push_back(r);
  }
}

bool write_results_csv(const std::string& path, const std::vector<TrialResult>& results,
                       std::string* error) {
  std::ofstream f(path);
  if (!f) {
    if (error) *error = "cannot write '" + path + "'";
    return false;
  }
  f << kResultsHeader << "\n";
  char buf[64];
  for (const TrialResult& r : results) {
    std::string id = r.subject_id;
    for (char& ch : id) {
      if (ch == ',' || ch == '\n' || ch == '\r' || ch == '"') ch = '_';
    }
    f << id << "," << r.trial;
    for (double t : r.time_s) {
      std::snprintf(buf, sizeof buf, ",%.3f", t);
      f << buf;
    }
    std::snprintf(buf, sizeof buf, ",%.3f", r.total_s);
    f << buf << "\n";
  }
  f.flush();
  if (!f) {
    if (error) *error = "error writing '" + path + "'";
    return false;
  }
  return true;
}

namespace {
bool parse_number(const std::string& s, double* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  double v = std::strtod(s.c_str(), &end);
  if (*end != '\0' || !std::isfinite(v)) return false;
  *out = v;
  return true;
}
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream ss(line);
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}
}  // namespace

bool read_results_csv(const std::string& path, std::vector<TrialResult>* out, std::string* error) {
  std::ifstream f(path);
  if (!f) {
    if (error) *error = "cannot open '" + path + "'";
    return false;
  }
  std::string line;
  int lineno = 0;
  bool header = false;
  while (std::getline(f, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (!header) {
      if (line != kResultsHeader) {
        if (error) {
          *error = path + ":" + std::to_string(lineno) +
                   ": not a cube-task results file (expected header '" + kResultsHeader + "')";
        }
        return false;
      }
      header = true;
      continue;
    }
    std::vector<std::string> c = split(line);
    auto fail = [&](const std::string& what) {
      if (error) *error = path + ":" + std::to_string(lineno) + ": " + what;
      return false;
    };
    if (c.size() != 8) return fail("expected 8 columns, found " + std::to_string(c.size()));
    TrialResult r;
    r.subject_id = c[0];
    double trial = 0;
    if (!parse_number(c[1], &trial) || trial < 0 || trial != std::floor(trial)) {
      return fail("trial must be a whole number, got '" + c[1] + "'");
    }
    r.trial = static_cast<int>(trial);
    for (size_t i = 0; i < 6; ++i) {
      double v = 0;
      if (!parse_number(c[2 + i], &v) || v < 0) {
        return fail("column " + std::to_string(3 + i) + " must be a time >= 0 in seconds, got '" +
                    c[2 + i] + "'");
      }
      if (i < 5)
        r.time_s[i] = v;
      else
        r.total_s = v;
    }
    out->push_back(r);
  }
  if (!header) {
    if (error)
      *error = path + ": empty file (expected header '" + std::string(kResultsHeader) + "')";
    return false;
  }
  return true;
}

Stat describe(const std::vector<double>& v) {
  Stat s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  double sum = 0;
  s.min = v[0];
  s.max = v[0];
  for (double x : v) {
    sum += x;
    s.min = std::min(s.min, x);
    s.max = std::max(s.max, x);
  }
  s.mean = sum / static_cast<double>(v.size());
  if (v.size() > 1) {
    double ss = 0;
    for (double x : v) ss += (x - s.mean) * (x - s.mean);
    s.sd = std::sqrt(ss / static_cast<double>(v.size() - 1));
  }
  return s;
}

Table1 table1(const std::vector<TrialResult>& results) {
  Table1 t;
  for (int i = 0; i < kRedCubes; ++i) {
    std::vector<double> col;
    for (const TrialResult& r : results) col.push_back(r.time_s[static_cast<size_t>(i)]);
    t.cube[static_cast<size_t>(i)] = describe(col);
  }
  std::vector<double> tot;
  for (const TrialResult& r : results) tot.push_back(r.total_s);
  t.total = describe(tot);
  return t;
}

bool write_table1_csv(const std::string& path, const Table1& t, std::string* error) {
  std::ofstream f(path);
  if (!f) {
    if (error) *error = "cannot write '" + path + "'";
    return false;
  }
  f << "statistic,front_s,left_s,right_s,up_s,down_s,total_s\n";
  const char* names[] = {"n", "mean", "sd", "min", "max"};
  char buf[64];
  for (int row = 0; row < 5; ++row) {
    f << names[row];
    for (int c = 0; c < kRedCubes + 1; ++c) {
      const Stat& s = c < kRedCubes ? t.cube[static_cast<size_t>(c)] : t.total;
      if (row == 0) {
        f << "," << s.n;
        continue;
      }
      double v = row == 1 ? s.mean : row == 2 ? s.sd : row == 3 ? s.min : s.max;
      std::snprintf(buf, sizeof buf, ",%.3f", v);
      f << buf;
    }
    f << "\n";
  }
  f.flush();
  if (!f) {
    if (error) *error = "error writing '" + path + "'";
    return false;
  }
  return true;
}

double table1_value(const Table1& t, int row, int column) {
  const Stat& s = column < kRedCubes ? t.cube[static_cast<size_t>(column)] : t.total;
  switch (row) {
    case 0: return s.mean;
    case 1: return s.sd;
    case 2: return s.min;
    default: return s.max;
  }
}

std::string format_table1(const Table1& t) {
  // Column widths: the widest of the header and the values; two spaces between columns.
  const size_t stub_w = std::char_traits<char>::length(kTable1StubHeader);
  std::array<size_t, kTable1Columns> w{};
  std::array<std::array<std::string, kTable1Columns>, kTable1Rows> cells;
  char buf[64];
  for (int c = 0; c < kTable1Columns; ++c) {
    w[static_cast<size_t>(c)] =
        std::char_traits<char>::length(kTable1ColumnHeaders[static_cast<size_t>(c)]);
    for (int r = 0; r < kTable1Rows; ++r) {
      std::snprintf(buf, sizeof buf, "%.2f", table1_value(t, r, c));
      cells[static_cast<size_t>(r)][static_cast<size_t>(c)] = buf;
      w[static_cast<size_t>(c)] = std::max(w[static_cast<size_t>(c)], std::string(buf).size());
    }
  }
  auto pad_left = [](const std::string& s, size_t n) {
    return std::string(n > s.size() ? n - s.size() : 0, ' ') + s;
  };
  auto pad_right = [](const std::string& s, size_t n) {
    return s + std::string(n > s.size() ? n - s.size() : 0, ' ');
  };
  std::string out = std::string(kTable1Caption) + "\n";
  // The spanning header, centred over the time columns between rules.
  size_t span = 0;
  for (size_t c = 0; c < w.size(); ++c) span += w[c] + 2;
  span -= 2;
  std::string label = std::string(" ") + kTable1Spanner + " ";
  size_t rule = span > label.size() ? span - label.size() : 0;
  out += std::string(stub_w + 2, ' ') + std::string(rule / 2, '-') + label +
         std::string(rule - rule / 2, '-') + "\n";
  out += kTable1StubHeader;
  for (size_t c = 0; c < w.size(); ++c) out += "  " + pad_left(kTable1ColumnHeaders[c], w[c]);
  out += "\n";
  for (size_t r = 0; r < cells.size(); ++r) {
    out += pad_right(kTable1RowNames[r], stub_w);
    for (size_t c = 0; c < w.size(); ++c) out += "  " + pad_left(cells[r][c], w[c]);
    out += "\n";
  }
  std::snprintf(buf, sizeof buf, "(n = %d trials; SD is the sample SD)\n", t.total.n);
  out += buf;
  return out;
}

}  // namespace steadyhand::experiments
