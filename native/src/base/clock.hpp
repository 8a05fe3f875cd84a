// The tracker clock: host monotonic time in nanoseconds.
#pragma once

#include <cstdint>

namespace steadyhand {

/// CLOCK_MONOTONIC in ns. Wait-free, any thread.
int64_t monotonic_ns() noexcept;

constexpr int64_t seconds_to_ns(double s) noexcept { return static_cast<int64_t>(s * 1e9); }
constexpr double ns_to_seconds(int64_t ns) noexcept { return static_cast<double>(ns) * 1e-9; }

}  // namespace steadyhand
