// The tracker clock on Windows: QueryPerformanceCounter (monotonic, sub-microsecond).
#include <windows.h>

#include "base/clock.hpp"

namespace steadyhand {
namespace {

int64_t qpc_frequency() noexcept {
  LARGE_INTEGER f;
  QueryPerformanceFrequency(&f);  // never fails on XP and later
  return f.QuadPart;
}

}  // namespace

int64_t monotonic_ns() noexcept {
  static const int64_t freq = qpc_frequency();
  LARGE_INTEGER c;
  QueryPerformanceCounter(&c);
  // Whole seconds and the remainder apart, so that the product cannot overflow.
  const int64_t s = c.QuadPart / freq;
  const int64_t r = c.QuadPart % freq;
  return s * 1000000000LL + r * 1000000000LL / freq;
}

// GetTickCount64 counts from another origin, so it cannot stand in for the same clock:
// staleness compares coarse readings with sample stamps from monotonic_ns. QPC is cheap
// enough on every Windows 10 machine (an invariant TSC read).
int64_t monotonic_coarse_ns() noexcept { return monotonic_ns(); }

}  // namespace steadyhand
