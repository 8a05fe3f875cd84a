// Small helpers for the command-line tool's argument parsing and output.
#pragma once

#include <string>
#include <vector>

#include "steadyhand/steadyhand.h"

namespace steadyhand::cli {

/// Parses argv into options (--key value / --flag) and positional arguments.
/// `flags` lists the options that take no value. Unknown options are an error.
struct Args {
  std::vector<std::string> positional;
  std::vector<std::pair<std::string, std::string>> options;
  bool ok = true;
  std::string error;

  bool has(const std::string& name) const;
  std::string get(const std::string& name, const std::string& fallback) const;
  double get_double(const std::string& name, double fallback);
};

Args parse_args(int argc, char** argv, const std::vector<std::string>& valued,
                const std::vector<std::string>& flags);

/// "flags" of a pose as letters: O orientation valid, P position valid, T/t orientation /
/// position tracked, I inferred, S stale.
std::string pose_flags_string(uint32_t flags);

/// Prints the last error of a failed call and returns 1.
int report(sh_result r, const char* what);

/// "off" | "paper" | "improved" -> mode; an empty name keeps `out` (the library default).
/// Prints a message and returns false for anything else.
bool parse_filter_mode(const std::string& name, sh_filter_mode& out);

/// Adds every URI as a source; on the first failure reports it and returns false (the caller
/// destroys the tracker).
bool add_sources(sh_tracker* tracker, const std::vector<std::string>& uris,
                 std::vector<sh_source_id>& ids);

/// True when every source has finished or failed (nothing more will come).
bool all_sources_ended(sh_tracker* tracker, const std::vector<sh_source_id>& ids);

/// A replay URI at speed=max becomes speed=step: the command then steps the recording itself
/// (sh_tracker_step_source), so that no sample is lost between two reads. True if rewritten.
bool replay_max_to_step(std::string& uri);

/// Installs SIGINT/SIGTERM handlers that set a flag; returns the flag.
volatile int* install_interrupt_flag();

}  // namespace steadyhand::cli
