#include "tasks/cube_task.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "base/error.hpp"

namespace steadyhand::tasks {

namespace {
const char* const kCubeNames[kRedCubes] = {"front", "left", "right", "up", "down"};
// Right-handed Y-up: front is -Z (forward), left -X, right +X, up +Y, down -Y.
const Vec3 kDirectionsYUp[kRedCubes] = {{0, 0, -1}, {-1, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}};

sh_vec3 to_abi(const Vec3& v) {
  return {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)};
}

sh_cube_stat describe(const std::vector<double>& v) {
  sh_cube_stat s{};
  s.n = static_cast<uint32_t>(v.size());
  if (v.empty()) return s;
  double sum = 0;
  s.min_s = v[0];
  s.max_s = v[0];
  for (double x : v) {
    sum += x;
    s.min_s = std::min(s.min_s, x);
    s.max_s = std::max(s.max_s, x);
  }
  s.mean_s = sum / static_cast<double>(v.size());
  if (v.size() > 1) {
    double ss = 0;
    for (double x : v) ss += (x - s.mean_s) * (x - s.mean_s);
    s.sd_s = std::sqrt(ss / static_cast<double>(v.size() - 1));
  }
  return s;
}

void invalid(const std::string& what) { throw Error(SH_ERROR_INVALID_ARGUMENT, what); }
}  // namespace

const char* cube_name(int i) { return i >= 0 && i < kRedCubes ? kCubeNames[i] : nullptr; }

Vec3 red_cube_direction(int i, sh_convention convention) {
  Vec3 v = kDirectionsYUp[std::clamp(i, 0, kRedCubes - 1)];
  switch (convention) {
    case SH_CONVENTION_UNITY: return {v.x, v.y, -v.z};
    case SH_CONVENTION_ENU: return {v.x, -v.z, v.y};
    default: return v;
  }
}

sh_cube_task_desc default_desc() {
  sh_cube_task_desc d{};
  d.struct_size = sizeof d;
  d.trials = 3;
  d.hand = SH_HAND_RIGHT;
  d.convention = SH_CONVENTION_RIGHT_HANDED_Y_UP;
  d.cube_edge_m = 0.10f;
  d.cube_distance_m = 0.25f;
  std::snprintf(d.subject_id, sizeof d.subject_id, "%s", "subject");
  return d;
}

void validate(const sh_cube_task_desc& d) {
  if (d.trials < 1 || d.trials > SH_CUBE_MAX_TRIALS) {
    invalid("desc->trials is " + std::to_string(d.trials) + ", expected 1 to " +
            std::to_string(SH_CUBE_MAX_TRIALS));
  }
  if (d.hand != SH_HAND_LEFT && d.hand != SH_HAND_RIGHT) {
    invalid("desc->hand is " + std::to_string(static_cast<int64_t>(d.hand)) +
            ", expected SH_HAND_LEFT (0) or SH_HAND_RIGHT (1)");
  }
  if (d.convention != SH_CONVENTION_RIGHT_HANDED_Y_UP && d.convention != SH_CONVENTION_UNITY &&
      d.convention != SH_CONVENTION_ENU) {
    invalid("desc->convention is " + std::to_string(static_cast<int64_t>(d.convention)) +
            ", not an sh_convention");
  }
  if (!std::isfinite(d.cube_edge_m) || d.cube_edge_m <= 0.0f || d.cube_edge_m > 1.0f) {
    invalid("desc->cube_edge_m must be in (0, 1] m");
  }
  if (!std::isfinite(d.cube_distance_m) || d.cube_distance_m < d.cube_edge_m ||
      d.cube_distance_m > 2.0f) {
    invalid(
        "desc->cube_distance_m must be at least cube_edge_m (the cubes must not overlap) and at "
        "most 2 m");
  }
  if (std::memchr(d.subject_id, '\0', sizeof d.subject_id) == nullptr) {
    invalid("desc->subject_id is not NUL-terminated within its 64 bytes");
  }
}

CubeTask::CubeTask(const sh_cube_task_desc& desc) : desc_(desc) {}

bool CubeTask::inside(const Vec3& p, const Vec3& c) const {
  const double h = 0.5 * static_cast<double>(desc_.cube_edge_m);
  return std::fabs(p.x - c.x) <= h && std::fabs(p.y - c.y) <= h && std::fabs(p.z - c.z) <= h;
}

Vec3 CubeTask::cube_centre() const {
  if (phase_ != SH_CUBE_PHASE_RED) return origin_;
  const Vec3 d = red_cube_direction(red_, desc_.convention);
  const double r = static_cast<double>(desc_.cube_distance_m);
  return {origin_.x + r * d.x, origin_.y + r * d.y, origin_.z + r * d.z};
}

void CubeTask::on_pose(const sh_hand_pose& pose) {
  flexed_ = (pose.flags & SH_HAND_INDEX_FLEXED) != 0;
  const sh_pose& p = pose.segments[kTouchSegment];
  // The knuckle's position is the wrist's plus the bones turned by the palm's orientation:
  // both must be known (a filter that has not initialised gives no orientation).
  const uint32_t need = SH_POSE_POSITION_VALID | SH_POSE_ORIENTATION_VALID;
  if ((p.flags & need) != need) {
    touching_ = false;
    return;
  }
  touch_ = {p.position_m.x, p.position_m.y, p.position_m.z};
  size_t newest = (recent_next_ + recent_.size() - 1) % recent_.size();
  if (recent_count_ > 0 && recent_[newest].t_ns == p.timestamp_ns) {
    recent_[newest].p = touch_;  // the same sample read again
  } else {
    recent_[recent_next_] = {p.timestamp_ns, touch_};
    recent_next_ = (recent_next_ + 1) % recent_.size();
    recent_count_ = std::min(recent_count_ + 1, recent_.size());
  }
  if (phase_ == SH_CUBE_PHASE_WAITING_FOR_HAND) {
    origin_ = touch_;
    phase_ = SH_CUBE_PHASE_BLUE;
  }
  touching_ = phase_ != SH_CUBE_PHASE_DONE && inside(touch_, cube_centre());
}

bool CubeTask::touched_at(int64_t event_ns) const {
  if (touching_) return true;
  // The newest pose sampled at or before the flex.
  const Sample* best = nullptr;
  for (size_t i = 0; i < recent_count_; ++i) {
    const Sample& s = recent_[i];
    if (s.t_ns <= event_ns && (!best || s.t_ns > best->t_ns)) best = &s;
  }
  return best && inside(best->p, cube_centre());
}

void CubeTask::on_event(const sh_event& e) {
  if (e.type != SH_EVENT_FLEX_BEGIN || e.hand != desc_.hand) return;
  ++flex_events_;
  if (phase_ == SH_CUBE_PHASE_DONE || phase_ == SH_CUBE_PHASE_WAITING_FOR_HAND ||
      !touched_at(e.timestamp_ns))
    return;
  ++acquisitions_;
  touching_ = false;  // the next cube is elsewhere; the next pose decides
  recent_count_ = 0;
  if (phase_ == SH_CUBE_PHASE_BLUE) {
    last_acquired_ns_ = e.timestamp_ns;
    trial_started_ns_ = e.timestamp_ns;
    current_.clear();
    phase_ = SH_CUBE_PHASE_RED;
    red_ = 0;
    return;
  }
  last_time_s_ = static_cast<double>(e.timestamp_ns - last_acquired_ns_) * 1e-9;
  current_.push_back(last_time_s_);
  last_acquired_ns_ = e.timestamp_ns;
  if (++red_ < kRedCubes) return;
  TrialResult r;
  r.trial = trial_;
  r.total_s = 0;
  for (size_t i = 0; i < static_cast<size_t>(kRedCubes); ++i) {
    r.time_s[i] = current_[i];
    r.total_s += current_[i];
  }
  r.started_ns = trial_started_ns_;
  r.finished_ns = e.timestamp_ns;
  results_.push_back(r);
  current_.clear();
  red_ = 0;
  if (static_cast<uint32_t>(trial_) >= desc_.trials) {
    phase_ = SH_CUBE_PHASE_DONE;
  } else {
    ++trial_;
    phase_ = SH_CUBE_PHASE_BLUE;
  }
}

sh_cube_task_state CubeTask::state() const {
  sh_cube_task_state s{};
  s.struct_size = sizeof s;
  s.phase = phase_;
  s.red_cube = phase_ == SH_CUBE_PHASE_RED ? red_ : -1;
  s.trial = static_cast<uint32_t>(trial_);
  s.trials = desc_.trials;
  s.trials_done = static_cast<uint32_t>(results_.size());
  s.acquisitions = acquisitions_;
  s.flex_events = flex_events_;
  s.flags = (touching_ ? static_cast<uint32_t>(SH_CUBE_TOUCHING) : 0u) |
            (flexed_ ? static_cast<uint32_t>(SH_CUBE_FLEXED) : 0u);
  s.cube_role = phase_ == SH_CUBE_PHASE_BLUE  ? SH_CUBE_ROLE_START
                : phase_ == SH_CUBE_PHASE_RED ? SH_CUBE_ROLE_TARGET
                                              : SH_CUBE_ROLE_NONE;
  s.cube_centre_m = to_abi(cube_centre());
  s.cube_edge_m = desc_.cube_edge_m;
  s.origin_m = to_abi(origin_);
  s.touch_point_m = to_abi(touch_);
  s.times_count = static_cast<uint32_t>(current_.size());
  for (size_t i = 0; i < current_.size() && i < static_cast<size_t>(kRedCubes); ++i)
    s.times_s[i] = current_[i];
  s.last_time_s = last_time_s_;
  s.last_acquired_ns = last_acquired_ns_;
  const unsigned trial = static_cast<unsigned>(trial_), trials = desc_.trials;
  switch (phase_) {
    case SH_CUBE_PHASE_WAITING_FOR_HAND:
      std::snprintf(s.prompt, sizeof s.prompt,
                    "Waiting for the hand (the index knuckle) to be tracked");
      break;
    case SH_CUBE_PHASE_BLUE:
      std::snprintf(s.prompt, sizeof s.prompt,
                    "Trial %u/%u: touch the blue cube and flex the index finger", trial, trials);
      break;
    case SH_CUBE_PHASE_RED:
      std::snprintf(s.prompt, sizeof s.prompt, "Trial %u/%u: red cube %d of %d (%s)%s", trial,
                    trials, red_ + 1, kRedCubes, kCubeNames[red_],
                    touching_ ? " - touching: flex" : "");
      break;
    default: {
      sh_cube_summary t = table1(results_);
      std::snprintf(s.prompt, sizeof s.prompt, "Done: %u trials, mean total %.2f s (SD %.2f s)",
                    t.trials, t.total.mean_s, t.total.sd_s);
      break;
    }
  }
  return s;
}

sh_cube_summary CubeTask::summary() const { return table1(results_); }

sh_cube_summary table1(const std::vector<TrialResult>& results) {
  sh_cube_summary t{};
  t.struct_size = sizeof t;
  t.trials = static_cast<uint32_t>(results.size());
  for (size_t i = 0; i < static_cast<size_t>(kRedCubes); ++i) {
    std::vector<double> col;
    for (const TrialResult& r : results) col.push_back(r.time_s[i]);
    t.cube[i] = describe(col);
  }
  std::vector<double> tot;
  for (const TrialResult& r : results) tot.push_back(r.total_s);
  t.total = describe(tot);
  return t;
}

std::string results_csv(const std::string& subject_id, const std::vector<TrialResult>& results) {
  std::string out = "subject_id,trial,front_s,left_s,right_s,up_s,down_s,total_s\n";
  std::string id = subject_id;
  for (char& ch : id) {
    if (ch == ',' || ch == '\n' || ch == '\r' || ch == '"') ch = '_';
  }
  char buf[64];
  for (const TrialResult& r : results) {
    out += id + "," + std::to_string(r.trial);
    for (double t : r.time_s) {
      std::snprintf(buf, sizeof buf, ",%.3f", t);
      out += buf;
    }
    std::snprintf(buf, sizeof buf, ",%.3f\n", r.total_s);
    out += buf;
  }
  return out;
}

std::string table1_csv(const sh_cube_summary& t) {
  std::string out = "statistic,front_s,left_s,right_s,up_s,down_s,total_s\n";
  const char* names[] = {"n", "mean", "sd", "min", "max"};
  char buf[64];
  for (int row = 0; row < 5; ++row) {
    out += names[row];
    for (int c = 0; c < kRedCubes + 1; ++c) {
      const sh_cube_stat& s = c < kRedCubes ? t.cube[c] : t.total;
      if (row == 0) {
        out += "," + std::to_string(s.n);
        continue;
      }
      double v = row == 1 ? s.mean_s : row == 2 ? s.sd_s : row == 3 ? s.min_s : s.max_s;
      std::snprintf(buf, sizeof buf, ",%.3f", v);
      out += buf;
    }
    out += "\n";
  }
  return out;
}

}  // namespace steadyhand::tasks
