// The emulator's scene from the simulator: the simulated glove's wrist trajectory
// (GloveModel::truth_at(t).wrist_tracking_m, tracking frame) and the back-of-hand
// orientation converted from ENU to the tracking frame (right-handed, Y up, -Z north).
#pragma once

#include "drivers/sim/glove_model.hpp"
#include "natnet/natnet_emulator.hpp"

namespace steadyhand::natnet_emu {

/// A pose generator for EmulatorConfig::pose (thread safe: the model is only read).
PoseFn make_glove_pose(const sim::GloveConfig& config);

}  // namespace steadyhand::natnet_emu
