#include "tracking.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

namespace demo {

float angle_deg(const sh_quat& a, const sh_quat& b) {
  double d = std::fabs(static_cast<double>(a.x) * b.x + static_cast<double>(a.y) * b.y +
                       static_cast<double>(a.z) * b.z + static_cast<double>(a.w) * b.w);
  return static_cast<float>(2.0 * std::acos(std::min(1.0, d)) * 180.0 / M_PI);
}

namespace {

// clang-format off
constexpr sh_filter_mode kPaneModes[] = {SH_FILTER_MODE_OFF, SH_FILTER_MODE_PAPER, SH_FILTER_MODE_IMPROVED};
// clang-format on
static_assert(sizeof kPaneModes / sizeof kPaneModes[0] == Tracking::kModes, "a pane per mode");
const char* const kPaneNames[Tracking::kModes] = {"OFF", "PAPER", "IMPROVED"};

std::string api_error(const char* what, sh_result r) {
  return std::string(what) + ": " + sh_result_string(r) + ": " + sh_get_last_error_message();
}

std::string upper(const char* s) {
  std::string u = s ? s : "?";
  for (char& c : u) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return u;
}

/// A segment measured by a sensor in this pose (not inferred, not held from a stale input).
bool measured(const sh_pose& p) {
  const uint32_t need = SH_POSE_ORIENTATION_VALID | SH_POSE_ORIENTATION_TRACKED;
  return (p.flags & need) == need && !(p.flags & SH_POSE_INFERRED);
}

}  // namespace

Tracking::~Tracking() { sh_tracker_destroy(tracker_); }

int Tracking::index_of(sh_filter_mode mode) {
  for (int i = 0; i < kModes; ++i) {
    if (kPaneModes[i] == mode) return i;
  }
  return kModes - 1;
}

bool Tracking::open(const std::vector<std::string>& uris, sh_filter_mode mode, sh_hand hand,
                    std::string* error) {
  hand_ = hand;
  mode_ = mode;
  for (int i = 0; i < kModes; ++i) {
    views_[i] = ModeView{};
    views_[i].mode = kPaneModes[i];
    views_[i].name = kPaneNames[i];
  }
  sh_tracker_desc desc;
  sh_tracker_desc_init(&desc);
  desc.filter_mode = mode;
  desc.flags = SH_TRACKER_COMPARE_MODES;  // OFF, PAPER and IMPROVED from the same samples
  sh_result r = sh_tracker_create(&desc, &tracker_);
  if (SH_FAILED(r)) {
    *error = api_error("tracker", r);
    return false;
  }
  for (const auto& u : uris) {
    if (!add_source(u, error)) return false;
  }
  r = sh_tracker_start(tracker_);
  if (SH_FAILED(r)) {
    *error = api_error("start", r);
    return false;
  }
  return true;
}

bool Tracking::add_source(const std::string& uri, std::string* error) {
  sh_source_id id = SH_INVALID_ID;
  sh_result r = sh_tracker_add_source(tracker_, uri.c_str(), &id);
  if (SH_FAILED(r)) {
    *error = api_error(("source '" + uri + "'").c_str(), r);
    return false;
  }
  sources_.push_back(id);
  return true;
}

bool Tracking::remove_source(sh_source_id id, std::string* error) {
  sh_result r = sh_tracker_remove_source(tracker_, id);
  if (SH_FAILED(r)) {
    *error = api_error("remove source", r);
    return false;
  }
  sources_.erase(std::remove(sources_.begin(), sources_.end(), id), sources_.end());
  return true;
}

void Tracking::read_mode(ModeView* v) {
  v->pose = sh_hand_pose{};
  sh_tracker_get_hand_pose_in_mode(tracker_, hand_, v->mode, &v->pose);
  v->other = sh_hand_pose{};
  sh_tracker_get_hand_pose_in_mode(tracker_, other_hand(), v->mode, &v->other);
  const sh_pose& palm = v->pose.segments[SH_SEGMENT_PALM];
  v->has_data = (palm.flags & SH_POSE_ORIENTATION_VALID) != 0;
  // Error to the truth: the mean over the segments this pose measures.
  double sum = 0;
  int n = 0;
  auto add_errors = [&](const sh_hand_pose& pose, const sh_hand_pose& truth) {
    for (int s = 0; s < SH_SEGMENT_COUNT; ++s) {
      const sh_pose& p = pose.segments[s];
      const sh_pose& t = truth.segments[s];
      if (!measured(p) || !(t.flags & SH_POSE_ORIENTATION_VALID)) continue;
      sum += angle_deg(p.orientation, t.orientation);
      ++n;
    }
  };
  if (has_truth_) add_errors(v->pose, truth_);
  if (has_truth_other_ && (v->other.flags & SH_HAND_ACTIVE)) add_errors(v->other, truth_other_);
  v->has_truth = n > 0;
  v->error_deg = n > 0 ? static_cast<float>(sum / n) : 0.0f;
  // Drift since start: how far the palm turned since the first valid frame.
  if (v->has_data && !v->has_start) {
    v->has_start = true;
    v->palm_start = palm.orientation;
  }
  v->has_drift = v->has_data && v->has_start;
  v->drift_deg = v->has_drift ? angle_deg(palm.orientation, v->palm_start) : 0.0f;
}

void Tracking::read() {
  own_ = sh_hand_pose{};
  sh_tracker_get_hand_pose(tracker_, hand_, &own_);
  // The simulator's truth, all segments from one solve (live sources know none).
  has_truth_ = sh_tracker_get_hand_truth(tracker_, hand_, &truth_) == SH_OK;
  has_truth_other_ = sh_tracker_get_hand_truth(tracker_, other_hand(), &truth_other_) == SH_OK;
  for (auto& v : views_) read_mode(&v);

  rows_.clear();
  for (sh_source_id id : sources_) {
    sh_source_status st{};
    st.struct_size = sizeof st;
    if (sh_tracker_get_source_status(tracker_, id, &st) != SH_OK) continue;
    SourceRow row;
    row.id = id;
    row.uri = st.uri;
    row.state = upper(sh_source_state_name(st.state));
    row.rate_hz = st.sample_rate_hz;
    row.samples = st.packets;
    row.errors = st.errors;
    row.last_error = st.last_error;
    row.finished = st.state == SH_SOURCE_FINISHED || st.state == SH_SOURCE_FAILED;
    rows_.push_back(row);
  }
  sh_recording_status rs{};
  rs.struct_size = sizeof rs;
  if (sh_tracker_get_recording_status(tracker_, &rs) == SH_OK) {
    recording_.path = rs.path;
    recording_.active = rs.state == SH_RECORDING_ACTIVE;
    recording_.failed = rs.state == SH_RECORDING_FAILED;
    recording_.samples = rs.samples;
    recording_.last_error = rs.last_error;
  }
}

bool Tracking::all_finished() const {
  for (const auto& r : rows_) {
    if (!r.finished) return false;
  }
  return true;
}

}  // namespace demo
