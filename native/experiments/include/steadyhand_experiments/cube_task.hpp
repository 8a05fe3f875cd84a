// The cube task of the seed paper (§3.2), as defined once for every front end in
// docs/cube-task.md: a blue start cube at the origin, then five red cubes one at a time
// (front, left, right, up, down), each acquired by touching it with the hand and flexing the
// index finger. The state machine is in the library (sh_cube_task_*); CubeTask here is its C++
// view. Results CSV and Table 1 of files are here too (steadyhand cube-stats). Written
// against the public C API only.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "steadyhand/steadyhand.h"

namespace steadyhand::experiments {

/// Geometry of docs/cube-task.md (metres, the tracker's output frame).
inline constexpr double kCubeEdge_m = 0.10;      ///< edge of every cube
inline constexpr double kCubeDistance_m = 0.25;  ///< red cube centres from the origin
inline constexpr int kRedCubes = 5;
/// The segment whose joint position must be inside a cube (the index knuckle: it does not
/// move when the index flexes, so "touch, then flex" is well defined).
inline constexpr sh_segment kTouchSegment = SH_SEGMENT_INDEX_PROXIMAL;

/// "front", "left", "right", "up", "down" for 0..4.
const char* cube_name(int red_cube);

struct Vec3 {
  double x = 0, y = 0, z = 0;
};

/// Offset of red cube i (0..4) from the origin in the given output convention.
Vec3 red_cube_offset(int red_cube, sh_convention convention);

/// One completed trial: the acquisition time of each red cube (s since the previous
/// acquisition, the blue cube's for the first) and their sum.
struct TrialResult {
  std::string subject_id;
  int trial = 0;  ///< 1, 2, ...
  std::array<double, kRedCubes> time_s{};
  double total_s = 0;
};

enum class CubePhase {
  WaitingForHand = SH_CUBE_PHASE_WAITING_FOR_HAND,  ///< no valid touch-segment pose yet
  Blue = SH_CUBE_PHASE_BLUE,                        ///< the blue start cube is shown
  Red = SH_CUBE_PHASE_RED,                          ///< red cube current_red() is shown
  Done = SH_CUBE_PHASE_DONE,                        ///< all trials completed
};

struct CubeTaskConfig {
  std::string subject_id = "subject";
  int trials = 3;  ///< trials before Done (>= 1)
  sh_hand hand = SH_HAND_RIGHT;
  sh_convention convention = SH_CONVENTION_RIGHT_HANDED_Y_UP;
};

/// A C++ view of the C API's cube task (sh_cube_task_*, where the state machine lives): owns
/// the handle, feeds it, and mirrors its state after every call. Throws std::runtime_error if
/// the task cannot be created (a bad config: the library's message).
class CubeTask {
 public:
  explicit CubeTask(const CubeTaskConfig& config);
  ~CubeTask();
  CubeTask(const CubeTask&) = delete;
  CubeTask& operator=(const CubeTask&) = delete;

  /// Feed the hand's pose every frame (read before the frame's events are handled). The first
  /// pose with a valid touch-segment position sets the origin and shows the blue cube.
  void on_pose(const sh_hand_pose& pose);
  /// Feed every event polled from the tracker; only SH_EVENT_FLEX_BEGIN of the configured
  /// hand acts: it acquires the current cube if the touch segment is inside it.
  void on_event(const sh_event& event);

  CubePhase phase() const { return static_cast<CubePhase>(state_.phase); }
  int current_red() const { return state_.red_cube < 0 ? 0 : state_.red_cube; }  ///< 0..4
  int trial() const { return static_cast<int>(state_.trial); }  ///< 1-based, current trial
  bool touching() const { return (state_.flags & SH_CUBE_TOUCHING) != 0; }
  bool flexed() const { return (state_.flags & SH_CUBE_FLEXED) != 0; }
  Vec3 origin() const { return {state_.origin_m.x, state_.origin_m.y, state_.origin_m.z}; }
  /// Centre of the cube currently shown (blue or red); the origin before that.
  Vec3 current_cube_centre() const {
    return {state_.cube_centre_m.x, state_.cube_centre_m.y, state_.cube_centre_m.z};
  }
  Vec3 touch_point() const {
    return {state_.touch_point_m.x, state_.touch_point_m.y, state_.touch_point_m.z};
  }
  int acquisitions() const { return static_cast<int>(state_.acquisitions); }
  int flex_events() const { return static_cast<int>(state_.flex_events); }
  const std::vector<TrialResult>& results() const { return results_; }
  /// Red-cube times of the trial in progress (those acquired so far).
  const std::vector<double>& current_times() const { return current_; }
  const CubeTaskConfig& config() const { return config_; }
  /// The full state as the C API reports it (the prompt, the shown cube's role and edge).
  const sh_cube_task_state& state() const { return state_; }
  sh_cube_task* handle() const { return task_; }

 private:
  void refresh();
  CubeTaskConfig config_;
  sh_cube_task* task_ = nullptr;
  sh_cube_task_state state_{};
  std::vector<double> current_;
  std::vector<TrialResult> results_;
};

/// Results CSV of docs/cube-task.md: header
/// "subject_id,trial,front_s,left_s,right_s,up_s,down_s,total_s", one row per completed trial.
bool write_results_csv(const std::string& path, const std::vector<TrialResult>& results,
                       std::string* error);
/// Reads such a file (appends to `out`). A bad header, a short row or a bad number is an error
/// naming the file and line.
bool read_results_csv(const std::string& path, std::vector<TrialResult>* out, std::string* error);

/// Descriptive statistics of one column (SD is the sample SD, n - 1; 0 when n < 2).
struct Stat {
  int n = 0;
  double mean = 0, sd = 0, min = 0, max = 0;
};
Stat describe(const std::vector<double>& values);

/// The paper's Table 1: per red cube and for the total.
struct Table1 {
  std::array<Stat, kRedCubes> cube;
  Stat total;
};
Table1 table1(const std::vector<TrialResult>& results);
/// The paper's Table 1 layout, for every front end that shows it (format_table1, the demo):
/// a stub column of statistics under "Statistic values", then the red cubes and the total
/// under the spanning header "Time in seconds".
inline constexpr const char* kTable1Caption =
    "Table 1. Statistical data of the time used to acquire red cubes";
inline constexpr const char* kTable1StubHeader = "Statistic values";
inline constexpr const char* kTable1Spanner = "Time in seconds";
inline constexpr int kTable1Columns = kRedCubes + 1;
inline constexpr std::array<const char*, kTable1Columns> kTable1ColumnHeaders = {
    "1st cube (front)", "2nd cube (left)", "3rd cube (right)",
    "4th cube (up)",    "5th cube (down)", "Total time"};
inline constexpr int kTable1Rows = 4;
inline constexpr std::array<const char*, kTable1Rows> kTable1RowNames = {"Mean", "SD", "Min",
                                                                         "Max"};
/// The value in row `row` (0..3: Mean, SD, Min, Max) and column `column` (0..4: the red cubes,
/// 5: the total), seconds.
double table1_value(const Table1& table, int row, int column);

/// "statistic,front_s,...,total_s" with rows n, mean, sd, min, max.
bool write_table1_csv(const std::string& path, const Table1& table, std::string* error);
/// The table as aligned text in the paper's layout: the caption, the spanning header over the
/// six time columns, the column headers, the rows Mean, SD, Min, Max (two decimals, each value
/// right-aligned under its header), then the number of trials.
std::string format_table1(const Table1& table);

}  // namespace steadyhand::experiments
