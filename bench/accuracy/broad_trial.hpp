// Reads BROAD trial files (MATLAB 5.0 .mat, zlib-compressed elements) into plain arrays, and
// the trial groups from trials.json. Only what the accuracy benchmark and its test need:
// real double / uint8 / logical matrices by name. Every malformed input is an error
// (std::runtime_error with the file name and what is wrong), never a crash.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace steadyhand::bench {

/// One numeric matrix from a .mat file, column-major as MATLAB stores it, converted to double.
struct MatArray {
  size_t rows = 0, cols = 0;
  std::vector<double> data;  ///< rows * cols, column-major
  double at(size_t r, size_t c) const { return data[c * rows + r]; }
};

/// Every real numeric matrix of a MATLAB 5.0 file by variable name (char/struct/cell skipped).
std::map<std::string, MatArray> read_mat_file(const std::string& path);

struct BroadTrial {
  std::string name;  ///< file name without .mat, e.g. "01_undisturbed_slow_rotation_A"
  double rate_hz = 0;
  std::vector<std::array<double, 3>> gyr, acc, mag;  ///< rad/s, m/s^2, uT
  std::vector<std::array<double, 4>> opt_quat;       ///< [w x y z] sensor -> ENU; NaN = lost
  std::vector<uint8_t> movement;                     ///< 1 = counts for the errors
  size_t size() const { return gyr.size(); }
  /// Movement sample with a finite, non-zero truth quaternion.
  bool counts(size_t k) const;
};

/// Loads <dir>/<name>.mat; checks shapes (N x 3, N x 4, N x 1) and the sampling rate.
BroadTrial load_broad_trial(const std::string& dir, const std::string& name);

/// The trial names found in <dir> (*.mat, sorted) and the group ("undisturbed" / "disturbed")
/// of each from <dir>/trials.json; a trial missing from trials.json is an error.
struct BroadIndex {
  std::vector<std::string> trials;
  std::map<std::string, std::string> group;
};
BroadIndex index_broad_dir(const std::string& dir);

/// Default data location relative to a source tree: <repo>/../shared/data/broad. The CMake
/// cache variable STEADYHAND_BROAD_DIR and the tools' --data flag override it.
bool broad_dir_present(const std::string& dir);

}  // namespace steadyhand::bench
