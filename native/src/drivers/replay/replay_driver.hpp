// The `replay:FILE` source: a recording played back with its recorded channels, bindings,
// calibration and time stamps, at real speed, N x, or as fast as possible; optionally
// re-filtered with other parameters. Keys: docs/uris.md; format: docs/recording.md.
#pragma once

#include <memory>

#include "base/driver.hpp"

namespace steadyhand::replay {

std::unique_ptr<Driver> make_replay_driver(const Uri& uri);

}  // namespace steadyhand::replay
