// The live plots: a rolling history of the IMU channels' states and an ImGui box that draws
// several series in one.
#pragma once

#include <deque>
#include <vector>

#include <imgui.h>

#include "steadyhand/steadyhand.h"

namespace demo {

/// Rolling history for the live plots.
struct History {
  static constexpr size_t kMax = 600;
  struct Row {
    double t;
    float q[3][4];   // palm, index proximal, index intermediate (corrected)
    float bias[3];   // |estimated gyro bias|, deg/s
    float alpha[3];  // stillness alpha
    float err[3];    // error to truth, deg (NaN if unknown)
  };
  std::deque<Row> rows;
  void push(const Row& r) {
    rows.push_back(r);
    if (rows.size() > kMax) rows.pop_front();
  }
};

/// The angle between two orientations, degrees.
float angle_deg(const sh_quat& a, const sh_quat& b);

/// Several series in one ImGui plot box; non-finite points are gaps.
void plot_lines(const char* label, const std::vector<std::vector<float>>& series,
                const ImU32* colours, float lo, float hi, ImVec2 size);

}  // namespace demo
