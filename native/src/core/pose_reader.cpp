#include "core/pose_reader.hpp"

#include <cstddef>

#include "base/clock.hpp"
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

/// A solved hand in the output convention (hand flags: SH_HAND_ACTIVE only).
void to_hand_pose(const skeleton::HandOutput& h, sh_convention convention, sh_hand_pose& out) {
  for (int s = 0; s < SH_SEGMENT_COUNT; ++s) out.segments[s] = to_pose(h.joints[s], convention);
  out.timestamp_ns = h.timestamp_ns;
  out.index_flexion_rad = static_cast<float>(h.index_flexion_rad);
  out.flags = h.active ? uint32_t{SH_HAND_ACTIVE} : 0u;
}

bool has(const ChannelSnapshot& snap, bool truth) {
  return (snap.flags & (truth ? SH_CHANNEL_HAS_TRUTH : SH_CHANNEL_VALID)) != 0;
}

}  // namespace

PoseReader::PoseReader(const ChannelRegistry& registry, const TrackerConfig& config,
                       const FlexState& flex, sh_convention convention)
    : registry_(registry), config_(config), flex_(flex), convention_(convention) {
  for (int h = 0; h < SH_HAND_COUNT; ++h) {
    skeleton::HandInput in;
    in.hand = static_cast<sh_hand>(h);
    skeleton::HandOutput solved;
    skeleton::solve_hand(in, solved);
    to_hand_pose(solved, convention_, no_data_[h]);
    refresh(static_cast<sh_hand>(h));
  }
}

/// A channel's sensor -> ENU orientation from `source` (not Truth).
static const double* source_orientation(const ChannelSnapshot& snap, PoseSource source) {
  switch (source) {
    case PoseSource::Off: return snap.q_off;
    case PoseSource::Paper: return snap.q_compare[0];
    case PoseSource::Improved: return snap.q_compare[1];
    default: return snap.q;
  }
}

void PoseReader::build_input(sh_hand hand, skeleton::HandInput& in, HandSnapshot* times,
                             PoseSource source) const {
  const bool truth = source == PoseSource::Truth;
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
    if (!cs.value.load(snap) || !cs.config.load(cfg)) continue;
    if (!has(snap, truth)) continue;
    // The truth of a segment is known directly; measured ones go through the mounting.
    Quaterniond q = truth ? yup_from_enu() * q_from(snap.q_truth_seg)
                          : align * q_from(source_orientation(snap, source)) * q_from(cfg.mount);
    si.valid = true;
    si.orientation = q.normalized();
    si.timestamp_ns = snap.timestamp_ns;
    si.sequence = snap.samples;
    if (times) {  // staleness is the reader's to judge
      times->present |= 1u << seg;
      times->inputs[seg].source_index = cs.source_index.load(std::memory_order_relaxed);
      times->inputs[seg].last_ns = snap.timestamp_ns;
    }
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
  if (!cs.value.load(snap) || !cs.config.load(cfg)) return;
  if (!has(snap, truth)) return;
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
  in.position.tracked = true;  // truth: always; measured: judged by the reader
  in.position.stale = false;
  if (times) {
    constexpr int p = skeleton::kPositionInput;
    times->present |= 1u << p;
    times->inputs[p].source_index = cs.source_index.load(std::memory_order_relaxed);
    times->inputs[p].last_ns = snap.last_tracked_ns;
  }
  // A position matched to the palm sample describes the palm sample's instant.
  in.position.timestamp_ns = matched ? t_palm : snap.timestamp_ns;
  in.position.sequence = snap.samples;
}

void PoseReader::solve(sh_hand hand, PoseSource source, HandSnapshot& snap) const {
  skeleton::HandInput in;
  build_input(hand, in, &snap, source);
  skeleton::HandOutput solved;
  skeleton::solve_hand(in, solved);
  for (int s = 0; s < SH_SEGMENT_COUNT; ++s) {
    snap.segments[s].pose = to_pose(solved.joints[s], convention_);
    snap.segments[s].stale_inputs = solved.joints[s].stale_inputs;
  }
  const GlobalConfig g = config_.global();
  snap.timeouts = {g.stale_ns, g.lost_ns};
  snap.timestamp_ns = solved.timestamp_ns;
  snap.index_flexion_rad = static_cast<float>(solved.index_flexion_rad);
  snap.flags = solved.active ? uint32_t{SH_HAND_ACTIVE} : 0u;
}

double PoseReader::refresh(sh_hand hand, SampleTimes* times) {
  std::lock_guard<std::mutex> lock(solve_mu_[hand]);
  const int64_t start_ns = times ? monotonic_ns() : 0;
  HandSnapshot snap{};
  solve(hand, PoseSource::Filtered, snap);
  const int64_t solved_ns = times ? monotonic_ns() : 0;
  hands_[hand].store(snap);
  if (times) {
    times->done_ns = monotonic_ns();
    times->solve_ns += solved_ns - start_ns;
    times->publish_ns += times->done_ns - solved_ns;
  }
  return snap.index_flexion_rad;
}

uint32_t PoseReader::stale_now(const HandSnapshot::Input* inputs,
                               const HandSnapshot::Timeouts& timeouts, uint32_t wanted,
                               bool* position_lost) const {
  uint32_t stale = 0;
  int64_t host_now = 0;  // the host's clock, read once for all the inputs on it
  for (uint32_t m = wanted; m != 0; m &= m - 1) {
    const int i = __builtin_ctz(m);
    const int64_t age =
        registry_.source_now_coarse_ns(inputs[i].source_index, host_now) - inputs[i].last_ns;
    if (age > timeouts.stale_ns) stale |= 1u << i;
    if (i == skeleton::kPositionInput && age > timeouts.lost_ns) *position_lost = true;
  }
  return stale;
}

namespace {
void judge(sh_pose& p, uint32_t inputs, uint32_t stale, bool position_lost) {
  if (inputs & stale) p.flags |= SH_POSE_STALE;
  if (position_lost) p.flags &= ~uint32_t{SH_POSE_POSITION_TRACKED};
}
}  // namespace

void PoseReader::hand_pose(sh_hand hand, sh_hand_pose& out, bool truth) const {
  const uint32_t flexed = flex_.flexed(hand) ? uint32_t{SH_HAND_INDEX_FLEXED} : 0u;
  if (truth) {  // diagnostics (the simulator's truth): solved here, from the channels' truths
    skeleton::HandInput in;
    build_input(hand, in, nullptr, PoseSource::Truth);
    skeleton::HandOutput t;
    skeleton::solve_hand(in, t);
    to_hand_pose(t, convention_, out);
    out.flags |= flexed;
    return;
  }
  HandSnapshot s;
  if (!hands_[hand].load(s)) {
    out = no_data_[hand];
    out.flags |= flexed;
    return;
  }
  judged(s, hand, out);
}

void PoseReader::hand_pose_from(sh_hand hand, PoseSource source, sh_hand_pose& out) const {
  HandSnapshot s{};
  solve(hand, source, s);
  judged(s, hand, out);
}

void PoseReader::judged(const HandSnapshot& s, sh_hand hand, sh_hand_pose& out) const {
  const uint32_t flexed = flex_.flexed(hand) ? uint32_t{SH_HAND_INDEX_FLEXED} : 0u;
  bool lost = false;
  const uint32_t stale = stale_now(s.inputs, s.timeouts, s.present, &lost);
  for (int j = 0; j < SH_SEGMENT_COUNT; ++j) {
    out.segments[j] = s.segments[j].pose;
    judge(out.segments[j], s.segments[j].stale_inputs, stale, lost);
  }
  out.timestamp_ns = s.timestamp_ns;
  out.index_flexion_rad = s.index_flexion_rad;
  out.flags = s.flags | flexed;
}

void PoseReader::segment_pose(sh_hand hand, sh_segment segment, sh_pose& out, bool truth) const {
  if (truth) {
    sh_hand_pose hp;
    hand_pose(hand, hp, true);
    out = hp.segments[segment];
    return;
  }
  // Only what this segment needs from the snapshot: its pose and the inputs it depends on,
  // those inputs' sources and times, and the time-outs — all from one solve.
  // (Locals, not a whole HandSnapshot: zeroing one would cost more than the copy.)
  HandSnapshot::Segment seg;
  HandSnapshot::Timeouts timeouts;
  HandSnapshot::Input inputs[HandSnapshot::kInputs];
  constexpr uint32_t kAll = (1u << HandSnapshot::kInputs) - 1u;
  const bool ok = hands_[hand].load_parts([&](auto part) {
    part(offsetof(HandSnapshot, segments) +
             sizeof(HandSnapshot::Segment) * static_cast<size_t>(segment),
         sizeof(HandSnapshot::Segment), &seg);
    part(offsetof(HandSnapshot, timeouts), sizeof(HandSnapshot::Timeouts), &timeouts);
    for (uint32_t m = seg.stale_inputs & kAll; m != 0; m &= m - 1) {
      const size_t i = static_cast<size_t>(__builtin_ctz(m));
      part(offsetof(HandSnapshot, inputs) + sizeof(HandSnapshot::Input) * i,
           sizeof(HandSnapshot::Input), &inputs[i]);
    }
  });
  if (!ok) {
    out = no_data_[hand].segments[segment];
    return;
  }
  bool lost = false;
  const uint32_t stale = stale_now(inputs, timeouts, seg.stale_inputs & kAll, &lost);
  out = seg.pose;
  judge(out, seg.stale_inputs, stale, lost);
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
