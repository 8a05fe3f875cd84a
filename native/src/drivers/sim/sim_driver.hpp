// The `sim:` source: the simulated glove (by default three IMUs and a wrist marker; up to 16
// IMUs a hand, one hand or both) on its own thread, in real time or faster than real time.
// Keys: docs/uris.md.
#pragma once

#include <memory>

#include "base/driver.hpp"
#include "drivers/sim/glove_model.hpp"
#include "drivers/sim/sample_clock.hpp"

namespace steadyhand::sim {

struct SimOptions {
  GloveConfig glove;
  double rate_hz = 100.0;
  bool realtime = true;
  double duration_s = 0.0;  ///< 0 = endless (real time only)
  bool marker = true;       ///< a wrist marker for each hand
  /// hands=both: glove.hand and the other hand, from the same thread (docs/simulator.md).
  bool both_hands = false;
  /// realtime=0 only: simulated seconds per host second (0 = as fast as possible).
  double speed = 0.0;
  /// Jitter and gaps (rate_hz and seed are copied here by the parser).
  SampleTiming timing;
};

/// Parses and validates the URI's options (throws Error(SH_ERROR_URI) naming the key).
SimOptions parse_sim_options(const Uri& uri);

std::unique_ptr<Driver> make_sim_driver(const Uri& uri);

}  // namespace steadyhand::sim
