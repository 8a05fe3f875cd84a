#include "core/sample_pipeline.hpp"

#include <algorithm>

#include "base/clock.hpp"
#include "core/plain_arrays.hpp"

namespace steadyhand {

using Eigen::Vector3d;

void SamplePipeline::push_imu(int source_index, int slot, const ImuSample& sample,
                              SourceCounters& counters, Frame* frame) {
  ChannelSlot& s = registry_.slot(slot);
  if (taps_.active()) {  // raw, as received
    const int64_t arrival_ns = registry_.source_now_ns(source_index);
    taps_.each_active([&](SampleTap& t) { t.imu(source_index, s.id, arrival_ns, sample); });
  }
  if (frame && frame->holds(slot)) end_frame(source_index, *frame);  // a second sample: a new frame
  Pending p{slot, sample.time_ns, sample.arrival_ns, sample.device_sequence, {}};
  p.times.entry_ns = monotonic_ns();
  if (!publish_imu(s, sample, counters, p.times)) return;
  finish(source_index, p, frame);
}

void SamplePipeline::push_position(int source_index, int slot, const PositionSample& sample,
                                   Frame* frame) {
  ChannelSlot& s = registry_.slot(slot);
  if (taps_.active()) {
    const int64_t arrival_ns = registry_.source_now_ns(source_index);
    taps_.each_active([&](SampleTap& t) { t.position(source_index, s.id, arrival_ns, sample); });
  }
  if (frame && frame->holds(slot)) end_frame(source_index, *frame);
  Pending p{slot, sample.time_ns, sample.arrival_ns, sample.device_sequence, {}};
  p.times.entry_ns = monotonic_ns();
  p.times.filtered_ns = p.times.entry_ns;  // no filter
  publish_position(s, sample, p.times);
  finish(source_index, p, frame);
}

void SamplePipeline::finish(int source_index, Pending& p, Frame* frame) {
  if (frame) {  // the hands are solved once, at the frame's end
    frame->pending[frame->count++] = p;
    frame->slots |= uint64_t{1} << p.slot;
    for (int h = 0; h < SH_HAND_COUNT; ++h) {
      const int bound = bound_segment(static_cast<sh_hand>(h), p.slot);
      if (bound < 0) continue;
      frame->hands |= 1u << h;
      if (is_flex_input(bound)) {
        frame->flex_hands |= 1u << h;
        frame->flex_time_ns[h] = p.sample_ns;
      }
    }
    return;
  }
  for (int h = 0; h < SH_HAND_COUNT; ++h) {
    const sh_hand hand = static_cast<sh_hand>(h);
    const int bound = bound_segment(hand, p.slot);
    if (bound >= 0) solve(hand, is_flex_input(bound), p.sample_ns, p.times);
  }
  published(source_index, p);
}

void SamplePipeline::end_frame(int source_index, Frame& frame) {
  SampleTimes shared;
  for (int h = 0; h < SH_HAND_COUNT; ++h) {
    if (!(frame.hands & (1u << h))) continue;
    solve(static_cast<sh_hand>(h), (frame.flex_hands & (1u << h)) != 0, frame.flex_time_ns[h],
          shared);
  }
  for (int i = 0; i < frame.count; ++i) {
    Pending& p = frame.pending[static_cast<size_t>(i)];
    p.times.solve_ns += shared.solve_ns;
    p.times.publish_ns += shared.publish_ns;
    p.times.done_ns = shared.done_ns;
    published(source_index, p);
  }
  frame.count = 0;
  frame.slots = 0;
  frame.hands = 0;
  frame.flex_hands = 0;
}

void SamplePipeline::published(int source_index, Pending& p) {
  ChannelSlot& s = registry_.slot(p.slot);
  if (p.times.done_ns == 0) p.times.done_ns = monotonic_ns();  // drives no hand
  // A source on its own clock (replay, simulated time): its times say nothing of the host's.
  const bool host_clock = !registry_.has_own_clock(source_index);
  p.times.sample_ns = host_clock ? p.sample_ns : 0;
  p.times.arrival_ns = host_clock ? p.arrival_ns : 0;
  s.latency.record(p.times);
  s.latency.device_sequence(p.device_sequence);
  taps_.each_active([&](SampleTap& t) { t.published(s.id, s.snap); });
}

bool SamplePipeline::publish_imu(ChannelSlot& s, const ImuSample& x, SourceCounters& counters,
                                 SampleTimes& times) {
  if (!s.filter) return false;
  bool finite =
      x.gyro_rad_s.allFinite() && x.accel_m_s2.allFinite() && (!x.has_mag || x.mag_uT.allFinite());
  if (!finite) {
    counters.malformed_packets.fetch_add(1, std::memory_order_relaxed);
    counters.errors.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  ChannelSnapshot& snap = s.snap;
  if (s.has_last) {
    double dt = ns_to_seconds(x.time_ns - s.last_time_ns);
    if (dt <= 0.0) {
      counters.errors.fetch_add(1, std::memory_order_relaxed);  // time went backwards
      return false;
    }
    if (dt <= 1.0) {
      Vector3d g = x.gyro_rad_s.cast<double>();
      Vector3d a = x.accel_m_s2.cast<double>();
      Vector3d m = x.mag_uT.cast<double>();
      s.filter->update(g, a, x.has_mag ? &m : nullptr, dt);
      s.filter_off->update(g, a, x.has_mag ? &m : nullptr, dt);
      for (auto& c : s.filter_compare) {
        if (c) c->update(g, a, x.has_mag ? &m : nullptr, dt);
      }
    }
    // A gap longer than 1 s is not integrated (the next sample continues from the state).
  }
  s.has_last = true;
  s.last_time_ns = x.time_ns;
  times.filtered_ns = monotonic_ns();

  const OrientationFilter& f = *s.filter;
  snap.flags = (f.initialised() ? uint32_t{SH_CHANNEL_VALID} : 0u) |
               (f.still() ? uint32_t{SH_CHANNEL_STILL} : 0u) |
               (x.has_truth ? uint32_t{SH_CHANNEL_HAS_TRUTH} : 0u);
  snap.timestamp_ns = x.time_ns;
  snap.samples += 1;
  q_to(f.orientation_enu(), snap.q);
  q_to(s.filter_off->orientation_enu(), snap.q_off);
  for (int k = 0; k < 2; ++k) {
    if (s.filter_compare[k]) q_to(s.filter_compare[k]->orientation_enu(), snap.q_compare[k]);
  }
  q_to(x.truth.cast<double>(), snap.q_truth);
  q_to(x.truth_segment.cast<double>(), snap.q_truth_seg);
  v_to(f.bias(), snap.bias);
  v_to(x.bias_truth_rad_s, snap.bias_truth);
  v_to(x.gyro_rad_s, snap.gyro);
  v_to(x.accel_m_s2, snap.accel);
  v_to(x.mag_uT, snap.mag);
  snap.alpha = static_cast<float>(f.alpha());
  snap.corr_a = static_cast<float>(f.correction_gravity_rad());
  snap.corr_m = static_cast<float>(f.correction_mag_rad());
  s.value.store(snap);
  times.publish_ns += monotonic_ns() - times.filtered_ns;
  return true;
}

void SamplePipeline::publish_position(ChannelSlot& s, const PositionSample& x, SampleTimes& times) {
  ChannelSnapshot& snap = s.snap;
  snap.timestamp_ns = x.time_ns;
  snap.samples += 1;
  bool finite =
      x.position_m.allFinite() && (!x.has_orientation || x.orientation.coeffs().allFinite());
  if (x.tracked && finite) {
    if (snap.last_tracked_ns > 0 && x.time_ns > snap.last_tracked_ns) {
      std::copy(snap.position, snap.position + 3, snap.prev_position);
      snap.prev_tracked_ns = snap.last_tracked_ns;
    }
    v_to(x.position_m, snap.position);
    if (x.has_orientation) q_to(x.orientation.cast<double>().normalized(), snap.rb_q);
    snap.last_tracked_ns = x.time_ns;
    snap.flags = SH_CHANNEL_VALID;
  } else {
    snap.flags = (snap.flags & SH_CHANNEL_VALID) | SH_CHANNEL_OCCLUDED;
  }
  if (x.has_truth) {
    snap.flags |= SH_CHANNEL_HAS_TRUTH;
    v_to(x.position_truth_m, snap.position_truth);
  }
  s.value.store(snap);
  times.publish_ns += monotonic_ns() - times.filtered_ns;
}

int SamplePipeline::bound_segment(sh_hand hand, int slot) const {
  if (registry_.position_slot(hand) == slot) return SH_SEGMENT_WRIST;
  for (int seg = 0; seg < SH_SEGMENT_COUNT; ++seg) {
    if (registry_.imu_slot(hand, seg) == slot) return seg;
  }
  return -1;
}

bool SamplePipeline::is_flex_input(int segment) {
  return segment == SH_SEGMENT_INDEX_PROXIMAL || segment == SH_SEGMENT_INDEX_INTERMEDIATE;
}

void SamplePipeline::solve(sh_hand hand, bool flex_input, int64_t t_ns, SampleTimes& times) {
  const float flexion = static_cast<float>(poses_.refresh(hand, &times));
  // Flexion events: a new sample of the index finger's proximal or intermediate phalanx.
  if (!flex_input) return;
  auto change = flex_.update(hand, flexion);
  if (change == skeleton::FlexDetector::Change::None) return;
  sh_event e = make_event(
      change == skeleton::FlexDetector::Change::Begin ? SH_EVENT_FLEX_BEGIN : SH_EVENT_FLEX_END,
      t_ns, hand);
  e.value = flexion;
  events_.push(e);
}

}  // namespace steadyhand
