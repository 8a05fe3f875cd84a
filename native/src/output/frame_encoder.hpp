// What one tick of a pose output sends: the two hands, encoded as OSC packets, one datagram
// each. vmc: one bundle of the 16 Bone/Pos messages per active hand, then one bundle with
// the wrists as trackers (Tra/Pos), OK and T. osc: one bundle per active hand of our own
// address space (docs/vmc.md "Plain OSC"). Every bundle of a tick carries its time tag.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "output/osc.hpp"
#include "output/output_config.hpp"
#include "output/vmc_mapping.hpp"
#include "steadyhand/steadyhand.h"

namespace steadyhand::output {

/// At most this many datagrams a tick.
constexpr int kMaxPackets = 3;

struct OutputFrame {
  std::array<sh_hand_pose, SH_HAND_COUNT> hands{};  ///< in `convention`
  sh_convention convention = SH_CONVENTION_RIGHT_HANDED_Y_UP;
  uint64_t timetag = osc::kImmediately;  ///< NTP time of the tick
  double elapsed_s = 0;                  ///< since the output started (VMC's /VMC/Ext/T)
};

/// Whether a hand has anything to send: active and its wrist orientation valid.
bool hand_is_sendable(const sh_hand_pose& hand);

class FrameEncoder {
 public:
  explicit FrameEncoder(const OutputConfig& config);
  /// Encodes a tick into packets[0 .. n) and returns n (0 .. kMaxPackets). Allocates nothing
  /// once the packets' buffers have grown to their size.
  int encode(const OutputFrame& frame, std::array<osc::Writer, kMaxPackets>& packets);

 private:
  int encode_vmc(const OutputFrame& frame, std::array<osc::Writer, kMaxPackets>& packets);
  int encode_osc(const OutputFrame& frame, std::array<osc::Writer, kMaxPackets>& packets);

  OutputConfig config_;
  std::array<std::array<std::string, kVmcBones>, SH_HAND_COUNT> bone_names_;
  std::array<std::string, SH_HAND_COUNT> tracker_serials_;
  std::array<std::array<std::string, SH_SEGMENT_COUNT + 1>, SH_HAND_COUNT> osc_addresses_;
  std::array<VmcLocalPose, kVmcBones> local_{};
};

}  // namespace steadyhand::output
