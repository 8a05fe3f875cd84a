#include "core/tracker.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "base/clock.hpp"
#include "base/error.hpp"
#include "base/names.hpp"
#include "base/unit_quaternion.hpp"
#include "core/source_host.hpp"
#include "drivers/driver_registry.hpp"
#include "filter/conventions.hpp"
#include "filter/filter_params_map.hpp"

namespace steadyhand {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

Quaterniond q_from(const double q[4]) { return Quaterniond(q[3], q[0], q[1], q[2]); }
void q_to(const Quaterniond& q, double out[4]) {
  out[0] = q.x();
  out[1] = q.y();
  out[2] = q.z();
  out[3] = q.w();
}
Vector3d v_from(const double v[3]) { return Vector3d(v[0], v[1], v[2]); }
void v_to(const Vector3d& v, double out[3]) {
  out[0] = v.x();
  out[1] = v.y();
  out[2] = v.z();
}
void vf_to(const Eigen::Vector3f& v, float out[3]) {
  out[0] = v.x();
  out[1] = v.y();
  out[2] = v.z();
}
void vd_to_f(const Vector3d& v, float out[3]) {
  out[0] = static_cast<float>(v.x());
  out[1] = static_cast<float>(v.y());
  out[2] = static_cast<float>(v.z());
}
sh_vec3 sh3(const float v[3]) { return sh_vec3{v[0], v[1], v[2]}; }

Quaterniond heading_rotation(double yaw_rad) {
  return Quaterniond(Eigen::AngleAxisd(yaw_rad, Vector3d::UnitZ()));
}


sh_pose to_pose(const skeleton::JointPose& j, sh_convention convention) {
  sh_pose p{};
  p.position_m = to_sh(position_from_yup(j.position_m, convention));
  p.orientation = to_sh(orientation_from_yup(j.orientation, convention));
  p.flags = j.flags;
  p.timestamp_ns = j.timestamp_ns;
  p.sequence = j.sequence;
  return p;
}

}  // namespace

Tracker::Tracker(const sh_tracker_desc& desc)
    : convention_(desc.convention),
      filter_params_(default_abi_filter_params()),
      logger_(desc.log_callback, desc.log_user, desc.log_level) {
  for (auto& hand : imu_binding_) {
    for (auto& b : hand) b.store(-1);
  }
  for (auto& b : position_binding_) b.store(-1);
  for (int h = 0; h < SH_HAND_COUNT; ++h) {
    skeleton::HandGeometry g = skeleton::default_geometry(static_cast<sh_hand>(h));
    HandConfig c;
    for (int s = 0; s < SH_SEGMENT_COUNT; ++s) c.bone_length_m[s] = g.bone_length_m[s];
    v_to(g.anchor_m, c.anchor_yup);
    hand_config_[h].store(c);
  }
  global_.store(GlobalConfig{});
  filter_params_.mode = desc.filter_mode;
}

Tracker::~Tracker() {
  std::vector<SourceHost*> hosts;
  {
    std::lock_guard<std::mutex> lock(registry_mu_);
    for (auto& s : sources_) hosts.push_back(s.get());
  }
  for (SourceHost* h : hosts) h->stop();  // every sample pushed is queued ...
  stop_recording();                       // ... before the recording is closed
  std::vector<std::unique_ptr<SourceHost>> sources;
  {
    std::lock_guard<std::mutex> lock(registry_mu_);
    sources.swap(sources_);
  }
}

// --- sources -------------------------------------------------------------------------------

sh_source_id Tracker::add_source(const std::string& uri_text) {
  Uri uri = Uri::parse(uri_text);
  DriverFactory factory = find_driver_factory(uri.scheme);
  if (!factory) {
    throw Error(SH_ERROR_UNKNOWN_SCHEME, "unknown source scheme '" + uri.scheme + "' in '" +
                                             uri_text + "' (known: " + known_schemes() + ")");
  }
  std::unique_ptr<Driver> driver = factory(uri);
  int index = -1;
  sh_source_id id;
  SourceHost* host;
  {
    std::lock_guard<std::mutex> lock(registry_mu_);
    for (int i = 0; i < SH_MAX_SOURCES; ++i) {
      if (!clock_used_[i]) {
        index = i;
        break;
      }
    }
    if (index < 0) {
      throw Error(SH_ERROR_LIMIT, "too many sources (at most " + std::to_string(SH_MAX_SOURCES) + ")");
    }
    clock_used_[index] = true;
    clocks_[index].own.store(driver->has_own_clock());
    clocks_[index].now_ns.store(0);
    id = next_source_id_++;
    sources_.push_back(std::make_unique<SourceHost>(*this, index, id, uri_text, std::move(driver)));
    host = sources_.back().get();
    if (recorder_.active()) record_source(*host);
  }
  try {
    host->declare();
  } catch (...) {
    remove_source(id);
    throw;
  }
  if (running()) host->start();
  logger_.log(SH_LOG_INFO, "added source " + std::to_string(id) + ": " + uri_text);
  return id;
}

SourceHost* Tracker::find_source(sh_source_id id) const {
  for (const auto& s : sources_) {
    if (s->id() == id) return s.get();
  }
  return nullptr;
}

void Tracker::remove_source(sh_source_id id) {
  std::unique_ptr<SourceHost> host;
  {
    std::lock_guard<std::mutex> lock(registry_mu_);
    auto it = std::find_if(sources_.begin(), sources_.end(),
                           [id](const auto& s) { return s->id() == id; });
    if (it == sources_.end()) {
      throw Error(SH_ERROR_NOT_FOUND, "no source with id " + std::to_string(id));
    }
    host = std::move(*it);
    sources_.erase(it);
  }
  host->stop();
  std::lock_guard<std::mutex> lock(registry_mu_);
  for (int slot : host->slots()) {
    unbind_slot_locked(slot);
    slots_[slot].in_use.store(false, std::memory_order_release);
    slots_[slot].source_index.store(-1);
  }
  clock_used_[host->index()] = false;
}

void Tracker::start() {
  if (running()) throw Error(SH_ERROR_INVALID_STATE, "the tracker is already running");
  std::lock_guard<std::mutex> lock(registry_mu_);
  for (auto& s : sources_) s->start();
  running_.store(true, std::memory_order_release);
}

void Tracker::stop() {
  if (!running()) throw Error(SH_ERROR_INVALID_STATE, "the tracker is not running");
  std::vector<SourceHost*> hosts;
  {
    std::lock_guard<std::mutex> lock(registry_mu_);
    for (auto& s : sources_) hosts.push_back(s.get());
  }
  for (SourceHost* h : hosts) h->stop();  // joins; drivers may take the registry lock
  running_.store(false, std::memory_order_release);
}

uint32_t Tracker::step_source(sh_source_id id, uint32_t max_samples) {
  if (!running()) throw Error(SH_ERROR_INVALID_STATE, "the tracker is not running");
  SourceHost* host = nullptr;
  {
    std::lock_guard<std::mutex> lock(registry_mu_);
    host = find_source(id);
  }
  if (!host) throw Error(SH_ERROR_NOT_FOUND, "no source with id " + std::to_string(id));
  if (!host->stepped()) {
    throw Error(SH_ERROR_UNSUPPORTED, "source " + std::to_string(id) + " (" + host->uri() +
                                          ") is not stepped: only replay:FILE?speed=step is");
  }
  return host->step(max_samples);
}

int64_t Tracker::source_now_ns(int source_index) const {
  if (source_index < 0 || source_index >= SH_MAX_SOURCES) return monotonic_ns();
  const SourceClock& c = clocks_[static_cast<size_t>(source_index)];
  return c.own.load(std::memory_order_acquire) ? c.now_ns.load(std::memory_order_acquire)
                                               : monotonic_ns();
}

// --- channels ------------------------------------------------------------------------------

int Tracker::register_channel(int source_index, const ChannelDesc& desc) {
  int slot = -1;
  {
    std::lock_guard<std::mutex> lock(registry_mu_);
    for (int i = 0; i < SH_MAX_CHANNELS; ++i) {
      if (!slots_[i].in_use.load()) {
        slot = i;
        break;
      }
    }
    if (slot < 0) {
      throw Error(SH_ERROR_LIMIT, "too many channels (at most " + std::to_string(SH_MAX_CHANNELS) + ")");
    }
    ChannelSlot& s = slots_[slot];
    s.id = next_channel_id_++;
    s.desc = desc;
    s.hand = SH_HAND_COUNT;
    s.segment = SH_SEGMENT_NONE;
    s.has_last = false;
    s.snap = ChannelSnapshot{};
    s.value.store(s.snap);
    ChannelConfig cfg;
    v_to(desc.marker_to_wrist_m.cast<double>(), cfg.marker_to_wrist);
    s.config.store(cfg);
    if (desc.kind == SH_CHANNEL_IMU) {
      sh_filter_params p = desc.has_filter_params ? desc.filter_params : filter_params_;
      s.filter_abi = p;
      s.filter = std::make_unique<OrientationFilter>(filter_params_from_abi(p));
      p.mode = SH_FILTER_MODE_OFF;
      s.filter_off = std::make_unique<OrientationFilter>(filter_params_from_abi(p));
    } else {
      s.filter.reset();
      s.filter_off.reset();
    }
    s.source_index.store(source_index);
    s.in_use.store(true, std::memory_order_release);
  }
  if (desc.has_mounting) {
    ChannelConfig cfg;
    slots_[slot].config.load(cfg);
    std::copy(desc.mounting_xyzw, desc.mounting_xyzw + 4, cfg.mount);
    slots_[slot].config.store(cfg);
  }
  if (desc.hand != SH_HAND_COUNT && desc.segment != SH_SEGMENT_NONE) {
    bind_channel(slots_[slot].id, desc.hand, desc.segment);
  }
  apply_pending_calibration(slot);
  if (recorder_.active()) {
    std::lock_guard<std::mutex> lock(registry_mu_);
    record_channel_locked(slot);
  }
  sh_event e{};
  e.type = SH_EVENT_CHANNEL_ADDED;
  e.hand = desc.hand;
  e.channel = slots_[slot].id;
  e.timestamp_ns = monotonic_ns();
  {
    std::lock_guard<std::mutex> lock(registry_mu_);
    for (const auto& src : sources_) {
      if (src->index() == source_index) e.source = src->id();
    }
  }
  emit(e);
  return slot;
}

void Tracker::set_channel_serial(int slot, const std::string& serial) {
  {
    std::lock_guard<std::mutex> lock(registry_mu_);
    slots_[slot].desc.serial = serial;
  }
  apply_pending_calibration(slot);
  if (recorder_.active()) {
    std::lock_guard<std::mutex> lock(registry_mu_);
    record_channel_locked(slot);
  }
}

int Tracker::find_slot(sh_channel_id id) const {
  for (int i = 0; i < SH_MAX_CHANNELS; ++i) {
    if (slots_[i].in_use.load() && slots_[i].id == id) return i;
  }
  return -1;
}

void Tracker::unbind_slot_locked(int slot) {
  ChannelSlot& s = slots_[slot];
  if (s.hand == SH_HAND_COUNT) return;
  if (s.desc.kind == SH_CHANNEL_IMU) {
    int expected = slot;
    imu_binding_[s.hand][s.segment].compare_exchange_strong(expected, -1);
  } else {
    int expected = slot;
    position_binding_[s.hand].compare_exchange_strong(expected, -1);
  }
  s.hand = SH_HAND_COUNT;
  s.segment = SH_SEGMENT_NONE;
}

void Tracker::bind_channel(sh_channel_id channel, sh_hand hand, sh_segment segment) {
  std::lock_guard<std::mutex> lock(registry_mu_);
  int slot = find_slot(channel);
  if (slot < 0) throw Error(SH_ERROR_NOT_FOUND, "no channel with id " + std::to_string(channel));
  ChannelSlot& s = slots_[slot];
  if (segment == SH_SEGMENT_NONE) {
    unbind_slot_locked(slot);
    if (recorder_.active()) record_channel_locked(slot);
    return;
  }
  check_hand(hand);
  check_segment(segment);
  if (s.desc.kind != SH_CHANNEL_IMU && segment != SH_SEGMENT_WRIST) {
    throw Error(SH_ERROR_INVALID_ARGUMENT,
                "position and rigid-body channels bind to SH_SEGMENT_WRIST only");
  }
  unbind_slot_locked(slot);
  auto& target = s.desc.kind == SH_CHANNEL_IMU ? imu_binding_[hand][segment] : position_binding_[hand];
  int old = target.load();
  if (old >= 0 && old != slot) {
    slots_[old].hand = SH_HAND_COUNT;
    slots_[old].segment = SH_SEGMENT_NONE;
    if (recorder_.active()) record_channel_locked(old);
  }
  s.hand = hand;
  s.segment = segment;
  target.store(slot, std::memory_order_release);
  if (recorder_.active()) record_channel_locked(slot);
}

std::vector<sh_channel_info> Tracker::channels() const {
  std::lock_guard<std::mutex> lock(registry_mu_);
  std::vector<sh_channel_info> out;
  for (int i = 0; i < SH_MAX_CHANNELS; ++i) {
    const ChannelSlot& s = slots_[i];
    if (!s.in_use.load()) continue;
    sh_channel_info info{};
    info.struct_size = sizeof(info);
    info.id = s.id;
    info.kind = s.desc.kind;
    info.hand = s.hand;
    info.segment = s.segment;
    int si = s.source_index.load();
    info.source = SH_INVALID_ID;
    for (const auto& src : sources_) {
      if (src->index() == si) info.source = src->id();
    }
    std::snprintf(info.name, sizeof(info.name), "%s", s.desc.name.c_str());
    std::snprintf(info.serial, sizeof(info.serial), "%s", s.desc.serial.c_str());
    out.push_back(info);
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  return out;
}

void Tracker::source_status(sh_source_id source, sh_source_status& out) const {
  std::lock_guard<std::mutex> lock(registry_mu_);
  SourceHost* h = find_source(source);
  if (!h) throw Error(SH_ERROR_NOT_FOUND, "no source with id " + std::to_string(source));
  h->fill_status(out);
  out.channel_count = static_cast<uint32_t>(h->slots().size());
}

// --- the driver-thread side ----------------------------------------------------------------

void Tracker::publish_imu(int slot, const ImuSample& x, SourceCounters& counters) {
  ChannelSlot& s = slots_[slot];
  if (!s.filter) return;
  bool finite = x.gyro_rad_s.allFinite() && x.accel_m_s2.allFinite() &&
                (!x.has_mag || x.mag_uT.allFinite());
  if (!finite) {
    counters.malformed_packets.fetch_add(1, std::memory_order_relaxed);
    counters.errors.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  ChannelSnapshot& snap = s.snap;
  if (s.has_last) {
    double dt = ns_to_seconds(x.time_ns - s.last_time_ns);
    if (dt <= 0.0) {
      counters.errors.fetch_add(1, std::memory_order_relaxed);  // time went backwards
      return;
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

  const OrientationFilter& f = *s.filter;
  snap.flags = (f.initialised() ? uint32_t{SH_CHANNEL_VALID} : 0u) | (f.still() ? uint32_t{SH_CHANNEL_STILL} : 0u) |
               (x.has_truth ? uint32_t{SH_CHANNEL_HAS_TRUTH} : 0u);
  snap.timestamp_ns = x.time_ns;
  snap.samples += 1;
  q_to(f.orientation_enu(), snap.q);
  q_to(s.filter_off->orientation_enu(), snap.q_off);
  q_to(x.truth.cast<double>(), snap.q_truth);
  q_to(x.truth_segment.cast<double>(), snap.q_truth_seg);
  vd_to_f(f.bias(), snap.bias);
  vf_to(x.bias_truth_rad_s, snap.bias_truth);
  vf_to(x.gyro_rad_s, snap.gyro);
  vf_to(x.accel_m_s2, snap.accel);
  vf_to(x.mag_uT, snap.mag);
  snap.alpha = static_cast<float>(f.alpha());
  snap.corr_a = static_cast<float>(f.correction_gravity_rad());
  snap.corr_m = static_cast<float>(f.correction_mag_rad());
  s.value.store(snap);
  if (observer_) observer_(s.id, snap);

  // Flexion events for the hand this channel drives.
  sh_hand hand = SH_HAND_COUNT;
  sh_segment seg = SH_SEGMENT_NONE;
  for (int h = 0; h < SH_HAND_COUNT && hand == SH_HAND_COUNT; ++h) {
    for (sh_segment cand : {SH_SEGMENT_PALM, SH_SEGMENT_INDEX_PROXIMAL, SH_SEGMENT_INDEX_INTERMEDIATE}) {
      if (imu_binding_[h][cand].load(std::memory_order_acquire) == slot) {
        hand = static_cast<sh_hand>(h);
        seg = cand;
      }
    }
  }
  if (hand != SH_HAND_COUNT && seg != SH_SEGMENT_PALM) update_flexion(hand, x.time_ns);
}

void Tracker::publish_position(int slot, const PositionSample& x) {
  ChannelSlot& s = slots_[slot];
  ChannelSnapshot& snap = s.snap;
  snap.timestamp_ns = x.time_ns;
  snap.samples += 1;
  bool finite = x.position_m.allFinite() && (!x.has_orientation || x.orientation.coeffs().allFinite());
  if (x.tracked && finite) {
    if (snap.last_tracked_ns > 0 && x.time_ns > snap.last_tracked_ns) {
      std::copy(snap.position, snap.position + 3, snap.prev_position);
      snap.prev_tracked_ns = snap.last_tracked_ns;
    }
    v_to(x.position_m.cast<double>(), snap.position);
    if (x.has_orientation) q_to(x.orientation.cast<double>().normalized(), snap.rb_q);
    snap.last_tracked_ns = x.time_ns;
    snap.flags = SH_CHANNEL_VALID;
  } else {
    snap.flags = (snap.flags & SH_CHANNEL_VALID) | SH_CHANNEL_OCCLUDED;
  }
  if (x.has_truth) {
    snap.flags |= SH_CHANNEL_HAS_TRUTH;
    v_to(x.position_truth_m.cast<double>(), snap.position_truth);
  }
  s.value.store(snap);
  if (observer_) observer_(s.id, snap);
}

void Tracker::update_flexion(sh_hand hand, int64_t t_ns) {
  sh_hand_pose pose;
  hand_pose(hand, pose);
  std::lock_guard<std::mutex> lock(flex_mu_);
  auto change = flex_[hand].update(pose.index_flexion_rad, flex_begin_rad_.load(), flex_end_rad_.load());
  flexed_[hand].store(flex_[hand].flexed(), std::memory_order_release);
  if (change == skeleton::FlexDetector::Change::None) return;
  sh_event e{};
  e.type = change == skeleton::FlexDetector::Change::Begin ? SH_EVENT_FLEX_BEGIN : SH_EVENT_FLEX_END;
  e.hand = hand;
  e.source = SH_INVALID_ID;
  e.channel = SH_INVALID_ID;
  e.timestamp_ns = t_ns;
  e.value = pose.index_flexion_rad;
  emit(e);
}

// --- reads ---------------------------------------------------------------------------------

void Tracker::build_input(sh_hand hand, skeleton::HandInput& in, bool truth) const {
  in.hand = hand;
  GlobalConfig g;
  global_.load(g);
  HandConfig hc;
  hand_config_[hand].load(hc);
  for (int s = 0; s < SH_SEGMENT_COUNT; ++s) in.geometry.bone_length_m[s] = hc.bone_length_m[s];
  in.geometry.anchor_m = v_from(hc.anchor_yup);
  const Quaterniond align = yup_from_enu() * heading_rotation(g.heading_rad);

  Quaterniond palm_yup = Quaterniond::Identity();
  bool palm_valid = false;
  for (int seg = 0; seg < SH_SEGMENT_COUNT; ++seg) {
    skeleton::SegmentInput& si = in.segments[seg];
    si = skeleton::SegmentInput{};
    int slot = imu_binding_[hand][seg].load(std::memory_order_acquire);
    if (slot < 0) continue;
    const ChannelSlot& cs = slots_[slot];
    ChannelSnapshot snap;
    ChannelConfig cfg;
    if (!cs.value.load(snap) || !cs.config.load(cfg)) continue;
    bool valid = truth ? (snap.flags & SH_CHANNEL_HAS_TRUTH) != 0 : (snap.flags & SH_CHANNEL_VALID) != 0;
    if (!valid) continue;
    // The truth of a segment is known directly; measured ones go through the mounting.
    Quaterniond q = truth ? yup_from_enu() * q_from(snap.q_truth_seg)
                          : align * q_from(snap.q) * q_from(cfg.mount);
    si.valid = true;
    si.orientation = q.normalized();
    si.timestamp_ns = snap.timestamp_ns;
    si.sequence = snap.samples;
    int64_t now = source_now_ns(cs.source_index.load(std::memory_order_relaxed));
    si.stale = !truth && now - snap.timestamp_ns > g.stale_ns;
    if (seg == SH_SEGMENT_PALM) {
      palm_yup = si.orientation;
      palm_valid = true;
    }
  }
  in.position = skeleton::PositionInput{};
  int pslot = position_binding_[hand].load(std::memory_order_acquire);
  if (pslot >= 0) {
    const ChannelSlot& cs = slots_[pslot];
    ChannelSnapshot snap;
    ChannelConfig cfg;
    if (cs.value.load(snap) && cs.config.load(cfg)) {
      bool have = truth ? (snap.flags & SH_CHANNEL_HAS_TRUTH) != 0 : (snap.flags & SH_CHANNEL_VALID) != 0;
      if (have) {
        Vector3d marker = v_from(truth ? snap.position_truth : snap.position);
        // Match the optical position to the palm sample's time: interpolate between the last
        // two tracked frames, or extrapolate from them by at most two frame intervals (capped
        // at 30 ms: optical frames arrive a few ms after their exposure) when the palm sample
        // is newer than the last frame; beyond that the last position is held.
        bool matched = false;
        const int64_t t_palm = in.segments[SH_SEGMENT_PALM].timestamp_ns;
        if (!truth && palm_valid && snap.prev_tracked_ns > 0 && !(snap.flags & SH_CHANNEL_OCCLUDED)) {
          const int64_t frame_ns = snap.last_tracked_ns - snap.prev_tracked_ns;
          const int64_t ahead_ns = std::min<int64_t>(2 * frame_ns, 30'000'000);
          if (t_palm <= snap.prev_tracked_ns) {
            marker = v_from(snap.prev_position);
          } else if (t_palm <= snap.last_tracked_ns + ahead_ns) {
            double u = static_cast<double>(t_palm - snap.prev_tracked_ns) / static_cast<double>(frame_ns);
            marker = (1.0 - u) * v_from(snap.prev_position) + u * marker;
            matched = true;
          }
        }
        Vector3d offset = v_from(cfg.marker_to_wrist);
        in.position.valid = true;
        in.position.wrist_m = marker + (palm_valid ? palm_yup : Quaterniond::Identity()) * offset;
        int64_t now = source_now_ns(cs.source_index.load(std::memory_order_relaxed));
        int64_t age = now - snap.last_tracked_ns;
        in.position.tracked = truth || age <= g.lost_ns;
        in.position.stale = !truth && age > g.stale_ns;
        // A position matched to the palm sample describes the palm sample's instant.
        in.position.timestamp_ns = matched ? t_palm : snap.timestamp_ns;
        in.position.sequence = snap.samples;
      }
    }
  }
}

void Tracker::hand_pose(sh_hand hand, sh_hand_pose& out, bool truth) const {
  skeleton::HandInput in;
  build_input(hand, in, truth);
  skeleton::HandOutput solved;
  skeleton::solve_hand(in, solved);
  for (int s = 0; s < SH_SEGMENT_COUNT; ++s) out.segments[s] = to_pose(solved.joints[s], convention_);
  out.timestamp_ns = solved.timestamp_ns;
  out.index_flexion_rad = static_cast<float>(solved.index_flexion_rad);
  out.flags = (solved.active ? uint32_t{SH_HAND_ACTIVE} : 0u) |
              (flexed_[hand].load(std::memory_order_acquire) ? uint32_t{SH_HAND_INDEX_FLEXED} : 0u);
}

void Tracker::segment_pose(sh_hand hand, sh_segment segment, sh_pose& out, bool truth) const {
  sh_hand_pose hp;
  hand_pose(hand, hp, truth);
  out = hp.segments[segment];
}

void Tracker::channel_state(sh_channel_id channel, sh_channel_state& out) const {
  int slot;
  sh_channel_kind kind;
  {
    // The slot's registry data (desc) may be rewritten when a slot is reused: read it here.
    std::lock_guard<std::mutex> lock(registry_mu_);
    slot = find_slot(channel);
    kind = slot >= 0 ? slots_[slot].desc.kind : SH_CHANNEL_IMU;
  }
  if (slot < 0) throw Error(SH_ERROR_NOT_FOUND, "no channel with id " + std::to_string(channel));
  const ChannelSlot& cs = slots_[slot];
  ChannelSnapshot snap;
  if (!cs.value.load(snap)) throw Error(SH_ERROR_INTERNAL, "channel snapshot busy");
  GlobalConfig g;
  global_.load(g);
  sh_channel_state st{};
  st.struct_size = sizeof(st);
  st.id = channel;
  st.kind = kind;
  st.flags = snap.flags;
  int64_t now = source_now_ns(cs.source_index.load());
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

// --- calibration and geometry --------------------------------------------------------------

void Tracker::calibrate_flat_hand(sh_hand hand, bool set_heading) {
  check_hand(hand);
  if (!running()) throw Error(SH_ERROR_INVALID_STATE, "calibration needs a running tracker");
  std::lock_guard<std::mutex> lock(registry_mu_);
  int palm = imu_binding_[hand][SH_SEGMENT_PALM].load();
  auto sensor_q = [&](int slot, Quaterniond& q) {
    ChannelSnapshot snap;
    if (!slots_[slot].value.load(snap) || !(snap.flags & SH_CHANNEL_VALID)) return false;
    q = q_from(snap.q);
    return true;
  };
  Quaterniond q_palm;
  if (palm < 0 || !sensor_q(palm, q_palm)) {
    throw Error(SH_ERROR_NOT_READY, "the palm channel has no valid orientation yet");
  }
  std::unique_lock<std::mutex> glock(global_mu_);
  GlobalConfig g;
  global_.load(g);
  if (set_heading) {
    // Heading such that the palm sensor's forward axis (-z) points to -Z of the output
    // frame (north in the IMU earth frame) after alignment.
    Vector3d fwd = q_palm * Vector3d(0, 0, -1);
    double yaw = std::atan2(-fwd.x(), fwd.y());  // CCW angle from north to fwd
    g.heading_rad = -yaw;
    global_.store(g);
  }
  glock.unlock();
  const Quaterniond align = yup_from_enu() * heading_rotation(g.heading_rad);
  for (int seg = 0; seg < SH_SEGMENT_COUNT; ++seg) {
    int slot = imu_binding_[hand][seg].load();
    Quaterniond q;
    if (slot < 0 || !sensor_q(slot, q)) continue;
    // Rest pose of the segment in Y-up is the palm's rest (identity) times the rest offset.
    Quaterniond rest = skeleton::rest_relative_to_palm(hand, seg);
    Quaterniond mount = (align * q).conjugate() * rest;
    ChannelConfig cfg;
    slots_[slot].config.load(cfg);
    q_to(mount.normalized(), cfg.mount);
    slots_[slot].config.store(cfg);
  }
  emit_calibration_done(hand);
  if (recorder_.active()) record_calibration_locked();
}

void Tracker::emit_calibration_done(sh_hand hand) {
  sh_event e{};
  e.type = SH_EVENT_CALIBRATION_DONE;
  e.hand = hand;
  e.source = SH_INVALID_ID;
  e.channel = SH_INVALID_ID;
  e.timestamp_ns = monotonic_ns();
  emit(e);
}

namespace {
/// Heading of a Y-up orientation: the angle of its -Z axis about +Y, CCW seen from above,
/// 0 when it points to -Z.
double yup_heading(const Quaterniond& q) {
  Vector3d f = q * Vector3d(0, 0, -1);
  return std::atan2(-f.x(), -f.z());
}
}  // namespace

void Tracker::align_heading_to_rigid_body(sh_hand hand) {
  check_hand(hand);
  if (!running()) throw Error(SH_ERROR_INVALID_STATE, "heading alignment needs a running tracker");
  int pslot = position_binding_[hand].load();
  ChannelSnapshot rb;
  if (pslot < 0 || slots_[pslot].desc.kind != SH_CHANNEL_RIGID_BODY || !slots_[pslot].value.load(rb) ||
      !(rb.flags & SH_CHANNEL_VALID) || (rb.flags & SH_CHANNEL_OCCLUDED)) {
    throw Error(SH_ERROR_NOT_READY, "no tracked rigid body is bound to this hand's wrist");
  }
  int palm = imu_binding_[hand][SH_SEGMENT_PALM].load();
  ChannelSnapshot ps;
  ChannelConfig cfg;
  if (palm < 0 || !slots_[palm].value.load(ps) || !(ps.flags & SH_CHANNEL_VALID) ||
      !slots_[palm].config.load(cfg)) {
    throw Error(SH_ERROR_NOT_READY, "the palm channel has no valid orientation yet");
  }
  // Both headings are rotations about the vertical (ENU up = Y-up +Y), counter-clockwise.
  double rb_heading = yup_heading(q_from(rb.rb_q));
  double palm_heading = yup_heading(yup_from_enu() * q_from(ps.q) * q_from(cfg.mount));
  set_heading(rb_heading - palm_heading);
  emit_calibration_done(hand);
}

void Tracker::reset_calibration(sh_hand hand) {
  check_hand(hand);
  std::lock_guard<std::mutex> lock(registry_mu_);
  for (int seg = 0; seg < SH_SEGMENT_COUNT; ++seg) {
    int slot = imu_binding_[hand][seg].load();
    if (slot < 0) continue;
    ChannelConfig cfg;
    slots_[slot].config.load(cfg);
    q_to(Quaterniond::Identity(), cfg.mount);
    slots_[slot].config.store(cfg);
  }
  {
    std::lock_guard<std::mutex> glock(global_mu_);
    GlobalConfig g;
    global_.load(g);
    g.heading_rad = 0;
    global_.store(g);
  }
  if (recorder_.active()) record_calibration_locked();
}

void Tracker::set_mounting(sh_channel_id channel, const Quaterniond& q) {
  if (!is_unit_quaternion(q)) {
    throw Error(SH_ERROR_INVALID_ARGUMENT, "mounting must be a unit quaternion");
  }
  std::lock_guard<std::mutex> lock(registry_mu_);
  int slot = find_slot(channel);
  if (slot < 0) throw Error(SH_ERROR_NOT_FOUND, "no channel with id " + std::to_string(channel));
  ChannelConfig cfg;
  slots_[slot].config.load(cfg);
  q_to(q.normalized(), cfg.mount);
  slots_[slot].config.store(cfg);
  if (recorder_.active()) record_calibration_locked();
}

Quaterniond Tracker::mounting(sh_channel_id channel) const {
  std::lock_guard<std::mutex> lock(registry_mu_);
  int slot = find_slot(channel);
  if (slot < 0) throw Error(SH_ERROR_NOT_FOUND, "no channel with id " + std::to_string(channel));
  ChannelConfig cfg;
  slots_[slot].config.load(cfg);
  return q_from(cfg.mount);
}

void Tracker::set_heading(double yaw_rad) {
  if (!std::isfinite(yaw_rad)) throw Error(SH_ERROR_INVALID_ARGUMENT, "heading must be finite");
  {
    std::lock_guard<std::mutex> glock(global_mu_);
    GlobalConfig g;
    global_.load(g);
    g.heading_rad = std::remainder(yaw_rad, 2.0 * M_PI);
    global_.store(g);
  }
  if (recorder_.active()) record_calibration();
}

double Tracker::heading() const {
  GlobalConfig g;
  global_.load(g);
  return g.heading_rad;
}

void Tracker::set_bone_length(sh_hand hand, sh_segment segment, double length_m) {
  check_hand(hand);
  check_segment(segment);
  if (!std::isfinite(length_m) || length_m <= 0.0 || length_m >= 0.5) {
    throw Error(SH_ERROR_INVALID_ARGUMENT, "bone length must be in (0, 0.5) m");
  }
  HandConfig c;
  hand_config_[hand].load(c);
  c.bone_length_m[segment] = length_m;
  hand_config_[hand].store(c);
}

double Tracker::bone_length(sh_hand hand, sh_segment segment) const {
  check_hand(hand);
  check_segment(segment);
  HandConfig c;
  hand_config_[hand].load(c);
  return c.bone_length_m[segment];
}

void Tracker::set_anchor(sh_hand hand, const Vector3d& p) {
  check_hand(hand);
  if (!p.allFinite()) throw Error(SH_ERROR_INVALID_ARGUMENT, "anchor must be finite");
  HandConfig c;
  hand_config_[hand].load(c);
  v_to(position_to_yup(p, convention_), c.anchor_yup);
  hand_config_[hand].store(c);
}

void Tracker::set_flex_thresholds(double begin_rad, double end_rad) {
  if (!std::isfinite(begin_rad) || !std::isfinite(end_rad) || end_rad < 0.0 || end_rad >= begin_rad ||
      begin_rad > M_PI * 2.0) {
    throw Error(SH_ERROR_INVALID_ARGUMENT, "flex thresholds need 0 <= end_rad < begin_rad <= 2 pi");
  }
  flex_begin_rad_.store(begin_rad);
  flex_end_rad_.store(end_rad);
}

void Tracker::set_timeouts(double stale_s, double lost_s) {
  if (!std::isfinite(stale_s) || !std::isfinite(lost_s) || stale_s <= 0.0 || lost_s < stale_s ||
      lost_s > 3600.0) {
    throw Error(SH_ERROR_INVALID_ARGUMENT, "timeouts need 0 < stale_s <= lost_s <= 3600");
  }
  std::lock_guard<std::mutex> glock(global_mu_);
  GlobalConfig g;
  global_.load(g);
  g.stale_ns = seconds_to_ns(stale_s);
  g.lost_ns = seconds_to_ns(lost_s);
  global_.store(g);
}

}  // namespace steadyhand
