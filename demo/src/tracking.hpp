// The demo's one tracker (SH_TRACKER_COMPARE_MODES): its sources, and every frame the hand as
// the three correction modes see it from the same samples, the ground truth where the
// sources know it, each mode's error to the truth (or its drift since start), and the
// sources' health rows the source panel and the layout JSON show. Public C API only.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "steadyhand/steadyhand.h"

namespace demo {

/// The hand as one correction mode sees it this frame.
struct ModeView {
  sh_filter_mode mode{};     ///< set by Tracking::open
  const char* name = "OFF";  ///< "OFF", "PAPER", "IMPROVED"
  sh_hand_pose pose{};       ///< the demo's hand (--hand)
  sh_hand_pose other{};      ///< the other hand; drawn when SH_HAND_ACTIVE (both hands tracked)
  bool has_data = false;     ///< the palm has a valid orientation
  bool has_truth = false;    ///< error_deg is the error to the truth
  float error_deg = 0;       ///< mean angle of the measured segments (both hands) to the truth
  bool has_drift = false;    ///< drift_deg is known (a first valid frame was seen)
  float drift_deg = 0;       ///< palm orientation change since the first valid frame
  bool has_start = false;
  sh_quat palm_start{0, 0, 0, 1};
};

/// One source as the source panel shows it (from sh_tracker_get_source_status).
struct SourceRow {
  sh_source_id id = 0;
  std::string uri, state;  ///< state: the library's name in capitals, e.g. "CONNECTED"
  double rate_hz = 0;
  uint64_t samples = 0;  ///< packets
  uint64_t errors = 0;
  std::string last_error;
  bool finished = false;  ///< FINISHED or FAILED: nothing more will come
};

/// The current (or last) recording.
struct RecordingRow {
  std::string path;
  bool active = false;
  bool failed = false;
  uint64_t samples = 0;
  std::string last_error;
};

class Tracking {
 public:
  static constexpr int kModes = 3;  ///< OFF, PAPER, IMPROVED, in pane order

  ~Tracking();
  /// Creates the tracker in `mode` with every mode run alongside, adds `uris` and starts it.
  bool open(const std::vector<std::string>& uris, sh_filter_mode mode, sh_hand hand,
            std::string* error);
  sh_tracker* tracker() const { return tracker_; }
  sh_hand hand() const { return hand_; }
  sh_filter_mode own_mode() const { return mode_; }

  /// Adds a source to the running tracker (a device opens at once); false with the API's
  /// message in `error`.
  bool add_source(const std::string& uri, std::string* error);
  bool remove_source(sh_source_id id, std::string* error);
  const std::vector<sh_source_id>& sources() const { return sources_; }

  /// Reads this frame: the tracker's own pose, the three modes, the truth, the health rows.
  void read();
  const sh_hand_pose& own_pose() const { return own_; }
  const ModeView& view(int i) const { return views_[i]; }
  /// Index (0..2) of a mode in pane order.
  static int index_of(sh_filter_mode mode);
  bool has_truth() const { return has_truth_; }
  const sh_hand_pose& truth() const { return truth_; }
  /// The other hand's truth, when it is tracked and its truth known.
  bool has_truth_other() const { return has_truth_other_; }
  const sh_hand_pose& truth_other() const { return truth_other_; }
  sh_hand other_hand() const { return hand_ == SH_HAND_LEFT ? SH_HAND_RIGHT : SH_HAND_LEFT; }
  const std::vector<SourceRow>& source_rows() const { return rows_; }
  const RecordingRow& recording() const { return recording_; }
  /// Every source has finished or failed (headless stop conditions).
  bool all_finished() const;

 private:
  void read_mode(ModeView* v);
  sh_tracker* tracker_ = nullptr;
  sh_hand hand_ = SH_HAND_RIGHT;
  sh_filter_mode mode_{};  ///< the tracker's own mode (--mode, else the library's default)
  std::vector<sh_source_id> sources_;
  sh_hand_pose own_{}, truth_{}, truth_other_{};
  bool has_truth_ = false, has_truth_other_ = false;
  ModeView views_[kModes];
  std::vector<SourceRow> rows_;
  RecordingRow recording_;
};

/// The angle between two orientations, degrees.
float angle_deg(const sh_quat& a, const sh_quat& b);

}  // namespace demo
