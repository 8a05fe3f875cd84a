// The "Live plots" panel: the last 10 s of each IMU segment's quaternion (the tracker's own
// mode), the estimated gyro bias (deg/s), the stillness alpha (unitless) and each mode's error
// to the truth (or drift since start), deg, against time (s).
#pragma once

#include "../layout_report.hpp"
#include "../plots.hpp"
#include "../tracking.hpp"
#include "panel_layout.hpp"

namespace demo {

class PlotsPanel {
 public:
  /// This frame's row of the history, `now_s` on the demo's clock.
  void record(const Tracking& tracking, double now_s);
  void draw(const PanelPlace& place);
  const History& history() const { return hist_; }

 private:
  History hist_;
};

}  // namespace demo
