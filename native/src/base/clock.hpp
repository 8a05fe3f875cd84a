// The tracker clock: host monotonic time in nanoseconds.
#pragma once

#include <cstdint>

namespace steadyhand {

/// CLOCK_MONOTONIC in ns. Wait-free, any thread.
int64_t monotonic_ns() noexcept;
/// CLOCK_MONOTONIC_COARSE where the system has it: the same clock as of its last tick (behind
/// monotonic_ns by at most its resolution, a few ms) for a quarter of the cost; where it has
/// none, monotonic_ns. For judgements a tick's error does not change (staleness, time-outs).
int64_t monotonic_coarse_ns() noexcept;

constexpr int64_t seconds_to_ns(double s) noexcept { return static_cast<int64_t>(s * 1e9); }
constexpr double ns_to_seconds(int64_t ns) noexcept { return static_cast<double>(ns) * 1e-9; }

}  // namespace steadyhand
