#include "core/optical_match.hpp"

#include <algorithm>

namespace steadyhand {

OpticalMatch match_optical(const OpticalTrack& track, int64_t t_ns) {
  OpticalMatch m{track.last_m, false};
  if (track.prev_ns <= 0 || track.occluded) return m;
  const int64_t frame_ns = track.last_ns - track.prev_ns;
  const int64_t ahead_ns = std::min<int64_t>(2 * frame_ns, kMaxAheadNs);
  if (t_ns <= track.prev_ns) {
    m.position_m = track.prev_m;
  } else if (t_ns <= track.last_ns + ahead_ns) {
    double u = static_cast<double>(t_ns - track.prev_ns) / static_cast<double>(frame_ns);
    m.position_m = (1.0 - u) * track.prev_m + u * track.last_m;
    m.matched = true;
  }
  return m;
}

}  // namespace steadyhand
