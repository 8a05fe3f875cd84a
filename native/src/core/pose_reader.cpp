#include "core/pose_reader.hpp"

#include "base/error.hpp"
#include "core/optical_match.hpp"
#include "core/plain_arrays.hpp"
#include "filter/conventions.hpp"

namespace steadyhand {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

sh_vec3 sh3(const float v[3]) { return sh_vec3{v[0], v[1], v[2]}; }

sh_pose to_pose(const skeleton::JointPose& j, sh_convention convention) {
  sh_pose p{};
  p.position_m = to_sh(position_from_yup(j.position_m, convention));
  p.orientation = to_sh(orientation_from_yup(j.orientation, convention));
  p.flags = j.flags;
  p.timestamp_ns = j.timestamp_ns;
  p.sequence = j.sequence;
  return p;
}

bool has(const ChannelSnapshot& snap, bool truth) {
  return (snap.flags & (truth ? SH_CHANNEL_HAS_TRUTH : SH_CHANNEL_VALID)) != 0;
}

}  // namespace

void PoseReader::build_input(sh_hand hand, skeleton::HandInput& in, bool truth) const {
  in.hand = hand;
  const GlobalConfig g = config_.global();
  const HandConfig hc = config_.hand(hand);
  for (int s = 0; s < SH_SEGMENT_COUNT; ++s) in.geometry.bone_length_m[s] = hc.bone_length_m[s];
  in.geometry.anchor_m = v_from(hc.anchor_yup);
  const Quaterniond align = yup_from_enu() * heading_rotation(g.heading_rad);

  Quaterniond palm_yup = Quaterniond::Identity();
  bool palm_valid = false;
  for (int seg = 0; seg < SH_SEGMENT_COUNT; ++seg) {
    skeleton::SegmentInput& si = in.segments[seg];
    si = skeleton::SegmentInput{};
    int slot = registry_.imu_slot(hand, seg);
    if (slot < 0) continue;
    const ChannelSlot& cs = registry_.slot(slot);
    ChannelSnapshot snap;
    ChannelConfig cfg;
    if (!cs.value.load(snap) || !cs.config.load(cfg) || !has(snap, truth)) continue;
    // The truth of a segment is known directly; measured ones go through the mounting.
    Quaterniond q = truth ? yup_from_enu() * q_from(snap.q_truth_seg)
                          : align * q_from(snap.q) * q_from(cfg.mount);
    si.valid = true;
    si.orientation = q.normalized();
    si.timestamp_ns = snap.timestamp_ns;
    si.sequence = snap.samples;
    int64_t now = registry_.source_now_ns(cs.source_index.load(std::memory_order_relaxed));
    si.stale = !truth && now - snap.timestamp_ns > g.stale_ns;
    if (seg == SH_SEGMENT_PALM) {
      palm_yup = si.orientation;
      palm_valid = true;
    }
  }
  in.position = skeleton::PositionInput{};
  int pslot = registry_.position_slot(hand);
  if (pslot < 0) return;
  const ChannelSlot& cs = registry_.slot(pslot);
  ChannelSnapshot snap;
  ChannelConfig cfg;
  if (!cs.value.load(snap) || !cs.config.load(cfg) || !has(snap, truth)) return;
  Vector3d marker = v_from(truth ? snap.position_truth : snap.position);
  bool matched = false;
  const int64_t t_palm = in.segments[SH_SEGMENT_PALM].timestamp_ns;
  if (!truth && palm_valid) {
    OpticalTrack track;
    track.last_m = marker;
    track.last_ns = snap.last_tracked_ns;
    track.prev_m = v_from(snap.prev_position);
    track.prev_ns = snap.prev_tracked_ns;
    track.occluded = (snap.flags & SH_CHANNEL_OCCLUDED) != 0;
    OpticalMatch m = match_optical(track, t_palm);
    marker = m.position_m;
    matched = m.matched;
  }
  Vector3d offset = v_from(cfg.marker_to_wrist);
  in.position.valid = true;
  in.position.wrist_m = marker + (palm_valid ? palm_yup : Quaterniond::Identity()) * offset;
  int64_t now = registry_.source_now_ns(cs.source_index.load(std::memory_order_relaxed));
  int64_t age = now - snap.last_tracked_ns;
  in.position.tracked = truth || age <= g.lost_ns;
  in.position.stale = !truth && age > g.stale_ns;
  // A position matched to the palm sample describes the palm sample's instant.
  in.position.timestamp_ns = matched ? t_palm : snap.timestamp_ns;
  in.position.sequence = snap.samples;
}

void PoseReader::hand_pose(sh_hand hand, sh_hand_pose& out, bool truth) const {
  skeleton::HandInput in;
  build_input(hand, in, truth);
  skeleton::HandOutput solved;
  skeleton::solve_hand(in, solved);
  for (int s = 0; s < SH_SEGMENT_COUNT; ++s) {
    out.segments[s] = to_pose(solved.joints[s], convention_);
  }
  out.timestamp_ns = solved.timestamp_ns;
  out.index_flexion_rad = static_cast<float>(solved.index_flexion_rad);
  out.flags = (solved.active ? uint32_t{SH_HAND_ACTIVE} : 0u) |
              (flex_.flexed(hand) ? uint32_t{SH_HAND_INDEX_FLEXED} : 0u);
}

void PoseReader::segment_pose(sh_hand hand, sh_segment segment, sh_pose& out, bool truth) const {
  sh_hand_pose hp;
  hand_pose(hand, hp, truth);
  out = hp.segments[segment];
}

void PoseReader::channel_state(int slot, sh_channel_id channel, sh_channel_kind kind,
                               sh_channel_state& out) const {
  const ChannelSlot& cs = registry_.slot(slot);
  ChannelSnapshot snap;
  if (!cs.value.load(snap)) throw Error(SH_ERROR_INTERNAL, "channel snapshot busy");
  const GlobalConfig g = config_.global();
  sh_channel_state st{};
  st.struct_size = sizeof(st);
  st.id = channel;
  st.kind = kind;
  st.flags = snap.flags;
  int64_t now = registry_.source_now_ns(cs.source_index.load());
  int64_t last = kind == SH_CHANNEL_IMU ? snap.timestamp_ns : snap.last_tracked_ns;
  if (snap.samples > 0 && now - last > g.stale_ns) st.flags |= SH_CHANNEL_STALE;
  st.timestamp_ns = snap.timestamp_ns;
  st.samples = snap.samples;
  const Quaterniond align = heading_rotation(g.heading_rad);
  st.orientation = to_sh(orientation_from_enu(align * q_from(snap.q), convention_));
  st.orientation_uncorrected = to_sh(orientation_from_enu(align * q_from(snap.q_off), convention_));
  st.orientation_truth = to_sh(orientation_from_enu(q_from(snap.q_truth), convention_));
  if (kind != SH_CHANNEL_IMU) {
    st.position_m = to_sh(position_from_yup(v_from(snap.position), convention_));
    st.position_truth_m = to_sh(position_from_yup(v_from(snap.position_truth), convention_));
    st.orientation = to_sh(orientation_from_yup(q_from(snap.rb_q), convention_));
  }
  st.gyro_bias_rad_s = sh3(snap.bias);
  st.gyro_bias_truth_rad_s = sh3(snap.bias_truth);
  st.gyro_rad_s = sh3(snap.gyro);
  st.accel_m_s2 = sh3(snap.accel);
  st.mag_uT = sh3(snap.mag);
  st.stillness_alpha = snap.alpha;
  st.correction_gravity_rad = snap.corr_a;
  st.correction_mag_rad = snap.corr_m;
  out = st;
}

}  // namespace steadyhand
