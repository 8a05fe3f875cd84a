// The live plots: a rolling history (the last 10 s) of the IMU channels' states and of each
// mode's error, and an ImGui box that draws several series against time with labelled axes.
#pragma once

#include <deque>
#include <vector>

#include <imgui.h>

#include "steadyhand/steadyhand.h"

namespace demo {

/// Rolling history for the live plots: rows of the last kSpan_s seconds.
struct History {
  static constexpr double kSpan_s = 10.0;
  static constexpr size_t kMaxRows = 4000;
  struct Row {
    double t_s;
    float q[3][4];        // palm, index proximal, index intermediate (the tracker's own mode)
    float bias_deg_s[3];  // |estimated gyro bias|
    float alpha[3];       // stillness alpha
    float mode_deg[3];    // OFF, PAPER, IMPROVED: error to truth (or drift since start); NaN
    bool mode_is_error;   // mode_deg is the error to the truth (else the drift since start)
  };
  std::deque<Row> rows;
  void push(const Row& r) {
    rows.push_back(r);
    while (rows.size() > kMaxRows || (rows.size() > 1 && r.t_s - rows.front().t_s > kSpan_s))
      rows.pop_front();
  }
};

/// One plot's axes: the y range, its unit ("deg", "deg/s", "" for unitless) and the time span,
/// ending at the last sample (ticks -span .. 0 s), or from 0 when `from_zero` (ticks 0 .. span).
struct PlotAxes {
  float lo, hi;
  const char* y_unit;
  double span_s = History::kSpan_s;
  bool from_zero = false;
};

/// Several series (values at times t_s) in one box: the title with the y unit ("TITLE, deg" or
/// "TITLE (unitless)"), y ticks (lo, hi), the time axis in s under it; non-finite points are gaps.
void plot_lines(const char* title, const std::vector<double>& t_s,
                const std::vector<std::vector<float>>& series, const ImU32* colours,
                const PlotAxes& axes, ImVec2 size);

}  // namespace demo
