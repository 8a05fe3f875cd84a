// The cube task of the seed paper (§3.2), as docs/cube-task.md defines it once for every front
// end: a blue start cube at the origin, then five red cubes one at a time (front, left, right,
// up, down), each acquired by touching it with the hand and flexing the index finger; the
// per-cube times and the paper's Table 1. The state machine is fed only what a person
// produces: the hand poses read every frame and the flex events. It is behind the C API
// (sh_cube_task_*), so the demo, the Unity sample and the Godot scene only feed and render it.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "steadyhand/steadyhand.h"

namespace steadyhand::tasks {

inline constexpr int kRedCubes = SH_CUBE_RED_COUNT;
/// The segment whose joint position must be inside a cube (the index knuckle: it does not
/// move when the index flexes, so "touch, then flex" is well defined).
inline constexpr sh_segment kTouchSegment = SH_SEGMENT_INDEX_PROXIMAL;

/// "front", "left", "right", "up", "down" for 0..4; nullptr otherwise.
const char* cube_name(int red_cube);

struct Vec3 {
  double x = 0, y = 0, z = 0;
};

/// Unit direction of red cube i (0..4) from the origin in the given output convention.
Vec3 red_cube_direction(int red_cube, sh_convention convention);

/// The descriptor's defaults (docs/cube-task.md).
sh_cube_task_desc default_desc();
/// Throws Error(SH_ERROR_INVALID_ARGUMENT) naming the field unless the descriptor is usable.
void validate(const sh_cube_task_desc& d);

struct TrialResult {
  int trial = 0;  ///< 1, 2, ...
  std::array<double, kRedCubes> time_s{};
  double total_s = 0;
  int64_t started_ns = 0, finished_ns = 0;
};

class CubeTask {
 public:
  /// `desc` must have passed validate().
  explicit CubeTask(const sh_cube_task_desc& desc);

  /// The hand's pose, every frame, before that frame's events. The first pose with a valid
  /// touch-segment position and orientation sets the origin and shows the blue cube.
  void on_pose(const sh_hand_pose& pose);
  /// Every polled event; only SH_EVENT_FLEX_BEGIN of the task's hand acts: it acquires the
  /// shown cube if the touch point is inside it.
  void on_event(const sh_event& event);

  sh_cube_task_state state() const;
  const std::vector<TrialResult>& results() const { return results_; }
  sh_cube_summary summary() const;
  const sh_cube_task_desc& desc() const { return desc_; }

 private:
  Vec3 cube_centre() const;  ///< the shown cube's centre (the origin before a red cube)
  bool inside(const Vec3& p, const Vec3& centre) const;
  /// Was the touch point inside the shown cube at the flex? The newest pose, or the newest
  /// one sampled at or before the event's time (frames may lag the event).
  bool touched_at(int64_t event_ns) const;

  sh_cube_task_desc desc_;
  struct Sample {
    int64_t t_ns;
    Vec3 p;
  };
  std::array<Sample, 32> recent_{};  ///< ring of the last touch-point positions
  size_t recent_count_ = 0, recent_next_ = 0;
  sh_cube_phase phase_ = SH_CUBE_PHASE_WAITING_FOR_HAND;
  int red_ = 0;
  int trial_ = 1;
  bool touching_ = false;
  bool flexed_ = false;
  Vec3 origin_, touch_;
  int64_t last_acquired_ns_ = 0, trial_started_ns_ = 0;
  double last_time_s_ = 0;
  uint32_t acquisitions_ = 0;
  uint32_t flex_events_ = 0;
  std::vector<double> current_;
  std::vector<TrialResult> results_;
};

/// Table 1 of completed trials: per red cube and for the total, n, mean, the sample SD (n - 1;
/// 0 when n < 2), min and max (all 0 when n = 0).
sh_cube_summary table1(const std::vector<TrialResult>& results);

/// The results CSV of docs/cube-task.md (subject_id: ',', '"' and line breaks become '_').
std::string results_csv(const std::string& subject_id, const std::vector<TrialResult>& results);
/// Table 1 as CSV: header "statistic,front_s,...,total_s", rows n, mean, sd, min, max.
std::string table1_csv(const sh_cube_summary& summary);

}  // namespace steadyhand::tasks
