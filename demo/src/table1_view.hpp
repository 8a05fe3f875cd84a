// The cube task's Table 1 as an ImGui table, in the paper's layout (the same headers as
// steadyhand::experiments::format_table1): rows Mean, SD, Min, Max; columns the five red cubes
// and the total under "Time in seconds".
#pragma once

#include "steadyhand_experiments/cube_task.hpp"

namespace demo {

/// Draws the caption and the table in the current ImGui window.
void draw_table1(const steadyhand::experiments::Table1& table);

}  // namespace demo
