// Helpers of the recording tests: temporary directories, a recorded simulator session, and
// a per-sample capture of a tracker's outputs (the Tracker's sample observer).
#pragma once

#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "api/api_common.hpp"
#include "steadyhand/steadyhand.h"

namespace steadyhand::testing {

/// A fresh directory under $TMPDIR (or /tmp), removed with its files at destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

/// What a tracker published, sample by sample, per channel (by channel name, so that live
/// and replay channels match), plus the right hand's pose after every palm sample.
struct Capture {
  struct Sample {
    ChannelSnapshot snap;
  };
  std::map<std::string, std::vector<ChannelSnapshot>> channels;
  std::vector<sh_hand_pose> palm_poses;
};

/// Runs `uris` to the end (every source FINISHED) with a per-sample capture. If record_path is
/// not empty the session is recorded there. Asserts on failure (gtest).
Capture run_captured(const std::vector<std::string>& uris, sh_filter_mode mode,
                     const std::string& record_path = "", const sh_filter_params* params = nullptr,
                     sh_recording_status* out_status = nullptr);

/// Field-by-field bitwise comparison of two snapshots; "" if equal, else the first difference.
std::string diff_snapshots(const ChannelSnapshot& a, const ChannelSnapshot& b);
/// "" if the captures are bit-identical, else the first difference (channel, sample, field).
std::string diff_captures(const Capture& a, const Capture& b);

std::vector<uint8_t> read_bytes(const std::string& path);
void write_bytes(const std::string& path, const std::vector<uint8_t>& bytes);

}  // namespace steadyhand::testing
