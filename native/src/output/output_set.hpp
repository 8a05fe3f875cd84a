// A tracker's pose outputs (sh_tracker_add_output): ids from 1, at most SH_MAX_OUTPUTS at once.
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "output/pose_output.hpp"

namespace steadyhand::output {

class OutputSet {
 public:
  /// `read` and `logger` must outlive the set.
  OutputSet(sh_convention convention, HandReader read, const Logger& logger);
  /// Stops every output.
  ~OutputSet();
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  /// Parses the URI and starts the output. Throws Error: SH_ERROR_URI,
  /// SH_ERROR_UNKNOWN_SCHEME, SH_ERROR_DEVICE (host, socket), SH_ERROR_LIMIT.
  sh_output_id add(const std::string& uri);
  /// Stops the output (joins its thread). Throws Error(SH_ERROR_NOT_FOUND).
  void remove(sh_output_id id);
  /// Any thread. Throws Error(SH_ERROR_NOT_FOUND).
  void status(sh_output_id id, sh_output_status& out) const;
  size_t size() const;

 private:
  const sh_convention convention_;
  const HandReader read_;
  const Logger& logger_;
  mutable std::mutex mu_;
  std::vector<std::unique_ptr<PoseOutput>> outputs_;  ///< mu_
  sh_output_id next_id_ = 1;                          ///< mu_
};

}  // namespace steadyhand::output
