// The "Experiments" panel: the cube task (subject, trials, start, the task's prompt, per-cube
// times, Table 1) and the static test (drift per segment and mode, the palm's quaternion per
// mode as in the paper's Figs. 11/12).
#pragma once

#include "../experiments.hpp"
#include "panel_layout.hpp"

namespace demo {

void draw_experiments_panel(Experiments& experiments, const PanelPlace& place);

}  // namespace demo
