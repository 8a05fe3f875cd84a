#include "output/frame_encoder.hpp"

#include "base/names.hpp"
#include "filter/conventions.hpp"

namespace steadyhand::output {
namespace {

constexpr sh_hand kHands[SH_HAND_COUNT] = {SH_HAND_LEFT, SH_HAND_RIGHT};

bool hand_is_active(const sh_hand_pose& hand) { return (hand.flags & SH_HAND_ACTIVE) != 0; }

void to_yup(const sh_hand_pose& in, sh_convention convention, sh_hand_pose& out) {
  out = in;
  if (convention == SH_CONVENTION_RIGHT_HANDED_Y_UP) return;
  for (sh_pose& p : out.segments) {
    p.orientation = to_sh(orientation_to_yup(from_sh(p.orientation), convention));
    p.position_m = to_sh(position_to_yup(from_sh(p.position_m), convention));
  }
}

void add_pose(osc::Writer& w, const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  w.add_float32(static_cast<float>(p.x()));
  w.add_float32(static_cast<float>(p.y()));
  w.add_float32(static_cast<float>(p.z()));
  w.add_float32(static_cast<float>(q.x()));
  w.add_float32(static_cast<float>(q.y()));
  w.add_float32(static_cast<float>(q.z()));
  w.add_float32(static_cast<float>(q.w()));
}

}  // namespace

bool hand_is_sendable(const sh_hand_pose& hand) {
  return hand_is_active(hand) &&
         (hand.segments[SH_SEGMENT_WRIST].flags & SH_POSE_ORIENTATION_VALID) != 0;
}

FrameEncoder::FrameEncoder(const OutputConfig& config) : config_(config) {
  for (sh_hand hand : kHands) {
    const char* side = hand == SH_HAND_LEFT ? "left" : "right";
    for (int b = 0; b < kVmcBones; ++b) bone_names_[hand][b] = vmc_bone_name(hand, b);
    tracker_serials_[hand] = std::string("steadyhand_") + side + "_wrist";
    for (int s = 0; s < SH_SEGMENT_COUNT; ++s) {
      osc_addresses_[hand][s] = config_.prefix + "/" + side + "/" + segment_name(s);
    }
    osc_addresses_[hand][SH_SEGMENT_COUNT] = config_.prefix + "/" + side + "/hand";
  }
}

int FrameEncoder::encode(const OutputFrame& frame, std::array<osc::Writer, kMaxPackets>& packets) {
  return config_.protocol == Protocol::kVmc ? encode_vmc(frame, packets)
                                            : encode_osc(frame, packets);
}

int FrameEncoder::encode_vmc(const OutputFrame& frame,
                             std::array<osc::Writer, kMaxPackets>& packets) {
  int n = 0;
  bool sent[SH_HAND_COUNT] = {false, false};
  bool tracking = false;
  sh_hand_pose yup[SH_HAND_COUNT];
  for (sh_hand hand : kHands) {
    if (!config_.hands[hand] || !hand_is_sendable(frame.hands[hand])) continue;
    to_yup(frame.hands[hand], frame.convention, yup[hand]);
    vmc_local_poses(hand, yup[hand], local_);
    osc::Writer& w = packets[n++];
    w.clear();
    w.begin_bundle(frame.timetag);
    for (int b = 0; b < kVmcBones; ++b) {
      w.begin_message("/VMC/Ext/Bone/Pos", "sfffffff");
      w.add_string(bone_names_[hand][b]);
      add_pose(w, local_[b].position_m, local_[b].rotation);
      w.end_message();
    }
    w.end_bundle();
    sent[hand] = true;
    const uint32_t wrist = yup[hand].segments[SH_SEGMENT_WRIST].flags;
    tracking = tracking || ((wrist & SH_POSE_ORIENTATION_TRACKED) && !(wrist & SH_POSE_STALE));
  }
  osc::Writer& w = packets[n++];
  w.clear();
  w.begin_bundle(frame.timetag);
  if (config_.trackers) {
    for (sh_hand hand : kHands) {
      if (!sent[hand]) continue;
      const sh_pose& wrist = yup[hand].segments[SH_SEGMENT_WRIST];
      w.begin_message("/VMC/Ext/Tra/Pos", "sfffffff");
      w.add_string(tracker_serials_[hand]);
      add_pose(w, position_from_yup(from_sh(wrist.position_m), SH_CONVENTION_UNITY),
               orientation_from_yup(from_sh(wrist.orientation), SH_CONVENTION_UNITY));
      w.end_message();
    }
  }
  // loaded, calibration state (3: calibrated), calibration mode (0: normal), tracking.
  w.begin_message("/VMC/Ext/OK", "iiii");
  w.add_int32(sent[SH_HAND_LEFT] || sent[SH_HAND_RIGHT] ? 1 : 0);
  w.add_int32(3);
  w.add_int32(0);
  w.add_int32(tracking ? 1 : 0);
  w.end_message();
  w.begin_message("/VMC/Ext/T", "f");
  w.add_float32(static_cast<float>(frame.elapsed_s));
  w.end_message();
  w.end_bundle();
  return n;
}

int FrameEncoder::encode_osc(const OutputFrame& frame,
                             std::array<osc::Writer, kMaxPackets>& packets) {
  int n = 0;
  for (sh_hand hand : kHands) {
    const sh_hand_pose& h = frame.hands[hand];
    if (!config_.hands[hand] || !hand_is_active(h)) continue;
    osc::Writer& w = packets[n++];
    w.clear();
    w.begin_bundle(frame.timetag);
    for (int s = 0; s < SH_SEGMENT_COUNT; ++s) {
      const sh_pose& p = h.segments[s];
      w.begin_message(osc_addresses_[hand][s], "fffffffih");
      w.add_float32(p.position_m.x);
      w.add_float32(p.position_m.y);
      w.add_float32(p.position_m.z);
      w.add_float32(p.orientation.x);
      w.add_float32(p.orientation.y);
      w.add_float32(p.orientation.z);
      w.add_float32(p.orientation.w);
      w.add_int32(static_cast<int32_t>(p.flags));
      w.add_int64(p.timestamp_ns);
      w.end_message();
    }
    w.begin_message(osc_addresses_[hand][SH_SEGMENT_COUNT], "ifh");
    w.add_int32(static_cast<int32_t>(h.flags));
    w.add_float32(h.index_flexion_rad);
    w.add_int64(h.timestamp_ns);
    w.end_message();
    w.end_bundle();
  }
  return n;
}

}  // namespace steadyhand::output
