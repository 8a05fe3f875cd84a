#include "core/sample_pipeline.hpp"

#include <algorithm>

#include "base/clock.hpp"
#include "core/plain_arrays.hpp"

namespace steadyhand {

using Eigen::Vector3d;

void SamplePipeline::push_imu(int source_index, int slot, const ImuSample& sample,
                              SourceCounters& counters) {
  ChannelSlot& s = registry_.slot(slot);
  if (taps_.active()) {  // raw, as received
    const int64_t arrival_ns = registry_.source_now_ns(source_index);
    taps_.each_active([&](SampleTap& t) { t.imu(source_index, s.id, arrival_ns, sample); });
  }
  SampleTimes times;
  times.entry_ns = monotonic_ns();
  if (!publish_imu(s, sample, counters, times)) return;
  refresh_hands(slot, sample.time_ns, times);
  measured(source_index, s, sample.time_ns, sample.arrival_ns, sample.device_sequence, times);
  taps_.each_active([&](SampleTap& t) { t.published(s.id, s.snap); });
}

void SamplePipeline::push_position(int source_index, int slot, const PositionSample& sample) {
  ChannelSlot& s = registry_.slot(slot);
  if (taps_.active()) {
    const int64_t arrival_ns = registry_.source_now_ns(source_index);
    taps_.each_active([&](SampleTap& t) { t.position(source_index, s.id, arrival_ns, sample); });
  }
  SampleTimes times;
  times.entry_ns = monotonic_ns();
  times.filtered_ns = times.entry_ns;  // no filter
  publish_position(s, sample, times);
  refresh_hands(slot, sample.time_ns, times);
  measured(source_index, s, sample.time_ns, sample.arrival_ns, sample.device_sequence, times);
  taps_.each_active([&](SampleTap& t) { t.published(s.id, s.snap); });
}

void SamplePipeline::measured(int source_index, ChannelSlot& s, int64_t sample_ns,
                              int64_t arrival_ns, uint64_t device_sequence, SampleTimes& times) {
  if (times.done_ns == 0) times.done_ns = monotonic_ns();  // drives no hand
  // A source on its own clock (replay, simulated time): its times say nothing of the host's.
  const bool host_clock = !registry_.has_own_clock(source_index);
  times.sample_ns = host_clock ? sample_ns : 0;
  times.arrival_ns = host_clock ? arrival_ns : 0;
  s.latency.record(times);
  s.latency.device_sequence(device_sequence);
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

void SamplePipeline::refresh_hands(int slot, int64_t t_ns, SampleTimes& times) {
  for (int h = 0; h < SH_HAND_COUNT; ++h) {
    const sh_hand hand = static_cast<sh_hand>(h);
    int bound = registry_.position_slot(hand) == slot ? SH_SEGMENT_WRIST : -1;
    for (int seg = 0; seg < SH_SEGMENT_COUNT && bound < 0; ++seg) {
      if (registry_.imu_slot(hand, seg) == slot) bound = seg;
    }
    if (bound < 0) continue;
    const float flexion = static_cast<float>(poses_.refresh(hand, &times));
    // Flexion events: a new sample of the index finger's proximal or intermediate phalanx.
    if (bound != SH_SEGMENT_INDEX_PROXIMAL && bound != SH_SEGMENT_INDEX_INTERMEDIATE) continue;
    auto change = flex_.update(hand, flexion);
    if (change == skeleton::FlexDetector::Change::None) continue;
    sh_event e = make_event(
        change == skeleton::FlexDetector::Change::Begin ? SH_EVENT_FLEX_BEGIN : SH_EVENT_FLEX_END,
        t_ns, hand);
    e.value = flexion;
    events_.push(e);
  }
}

}  // namespace steadyhand
