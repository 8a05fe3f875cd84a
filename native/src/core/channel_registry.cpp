#include "core/channel_registry.hpp"

#include <algorithm>
#include <cstdio>
#include <string>

#include "base/clock.hpp"
#include "base/error.hpp"
#include "base/names.hpp"
#include "filter/filter_params_map.hpp"

namespace steadyhand {

ChannelRegistry::ChannelRegistry() {
  for (auto& hand : imu_binding_) {
    for (auto& b : hand) b.store(-1);
  }
  for (auto& b : position_binding_) b.store(-1);
  source_ids_.fill(SH_INVALID_ID);
}

// --- sources -------------------------------------------------------------------------------

int ChannelRegistry::add_source_locked(sh_source_id id, bool own_clock) {
  for (int i = 0; i < SH_MAX_SOURCES; ++i) {
    if (source_ids_[i] != SH_INVALID_ID) continue;
    source_ids_[i] = id;
    clocks_[i].own.store(own_clock);
    clocks_[i].now_ns.store(0);
    return i;
  }
  throw Error(SH_ERROR_LIMIT, "too many sources (at most " + std::to_string(SH_MAX_SOURCES) + ")");
}

void ChannelRegistry::remove_source_locked(int index, const std::vector<int>& slots) {
  for (int s : slots) {
    unbind_locked(s);
    slots_[s].in_use.store(false, std::memory_order_release);
    slots_[s].source_index.store(-1);
  }
  source_ids_[index] = SH_INVALID_ID;
}

sh_source_id ChannelRegistry::source_id_locked(int index) const {
  if (index < 0 || index >= SH_MAX_SOURCES) return SH_INVALID_ID;
  return source_ids_[index];
}

int64_t ChannelRegistry::source_now_ns(int index) const {
  if (index < 0 || index >= SH_MAX_SOURCES) return monotonic_ns();
  const SourceClock& c = clocks_[static_cast<size_t>(index)];
  return c.own.load(std::memory_order_acquire) ? c.now_ns.load(std::memory_order_acquire)
                                               : monotonic_ns();
}

int64_t ChannelRegistry::source_now_coarse_ns(int index, int64_t& host_now) const {
  if (index >= 0 && index < SH_MAX_SOURCES) {
    const SourceClock& c = clocks_[static_cast<size_t>(index)];
    if (c.own.load(std::memory_order_acquire)) return c.now_ns.load(std::memory_order_acquire);
  }
  if (host_now == 0) host_now = monotonic_coarse_ns();
  return host_now;
}

bool ChannelRegistry::has_own_clock(int index) const {
  if (index < 0 || index >= SH_MAX_SOURCES) return false;
  return clocks_[static_cast<size_t>(index)].own.load(std::memory_order_acquire);
}

void ChannelRegistry::set_source_time(int index, int64_t now_ns) {
  SourceClock& c = clocks_[static_cast<size_t>(index)];
  c.now_ns.store(now_ns, std::memory_order_release);
  c.own.store(true, std::memory_order_release);
}

// --- channels ------------------------------------------------------------------------------

int ChannelRegistry::add_channel_locked(int source_index, const ChannelDesc& desc,
                                        const sh_filter_params& defaults) {
  int slot = -1;
  for (int i = 0; i < SH_MAX_CHANNELS; ++i) {
    if (!slots_[i].in_use.load()) {
      slot = i;
      break;
    }
  }
  if (slot < 0) {
    throw Error(SH_ERROR_LIMIT,
                "too many channels (at most " + std::to_string(SH_MAX_CHANNELS) + ")");
  }
  ChannelSlot& s = slots_[slot];
  s.id = next_channel_id_++;
  s.desc = desc;
  s.hand = SH_HAND_COUNT;
  s.segment = SH_SEGMENT_NONE;
  s.has_last = false;
  s.snap = ChannelSnapshot{};
  s.value.store(s.snap);
  s.latency.clear();
  ChannelConfig cfg;
  for (int k = 0; k < 3; ++k) cfg.marker_to_wrist[k] = desc.marker_to_wrist_m[k];
  if (desc.has_mounting) std::copy(desc.mounting_xyzw, desc.mounting_xyzw + 4, cfg.mount);
  s.config.store(cfg);
  if (desc.kind == SH_CHANNEL_IMU) {
    sh_filter_params p = desc.has_filter_params ? desc.filter_params : defaults;
    s.filter_abi = p;
    s.filter = std::make_unique<OrientationFilter>(filter_params_from_abi(p));
    for (auto& f : s.filter_compare) f.reset();
    if (compare_modes_) make_compare_filters(s, p);
    p.mode = SH_FILTER_MODE_OFF;
    s.filter_off = std::make_unique<OrientationFilter>(filter_params_from_abi(p));
  } else {
    s.filter.reset();
    s.filter_off.reset();
    for (auto& f : s.filter_compare) f.reset();
  }
  s.source_index.store(source_index);
  s.in_use.store(true, std::memory_order_release);
  return slot;
}

int ChannelRegistry::find_locked(sh_channel_id id) const {
  for (int i = 0; i < SH_MAX_CHANNELS; ++i) {
    if (slots_[i].in_use.load() && slots_[i].id == id) return i;
  }
  return -1;
}

int ChannelRegistry::slot_of_locked(sh_channel_id id) const {
  int slot = find_locked(id);
  if (slot < 0) throw Error(SH_ERROR_NOT_FOUND, "no channel with id " + std::to_string(id));
  return slot;
}

void ChannelRegistry::unbind_locked(int slot) {
  ChannelSlot& s = slots_[slot];
  if (s.hand == SH_HAND_COUNT) return;
  int expected = slot;
  if (s.desc.kind == SH_CHANNEL_IMU) {
    imu_binding_[s.hand][s.segment].compare_exchange_strong(expected, -1);
  } else {
    position_binding_[s.hand].compare_exchange_strong(expected, -1);
  }
  s.hand = SH_HAND_COUNT;
  s.segment = SH_SEGMENT_NONE;
}

int ChannelRegistry::bind_locked(int slot, sh_hand hand, sh_segment segment) {
  ChannelSlot& s = slots_[slot];
  if (segment == SH_SEGMENT_NONE) {
    unbind_locked(slot);
    return -1;
  }
  check_hand(hand);
  check_segment(segment);
  if (s.desc.kind != SH_CHANNEL_IMU && segment != SH_SEGMENT_WRIST) {
    throw Error(SH_ERROR_INVALID_ARGUMENT,
                "position and rigid-body channels bind to SH_SEGMENT_WRIST only");
  }
  unbind_locked(slot);
  auto& target =
      s.desc.kind == SH_CHANNEL_IMU ? imu_binding_[hand][segment] : position_binding_[hand];
  int old = target.load();
  int displaced = -1;
  if (old >= 0 && old != slot) {
    slots_[old].hand = SH_HAND_COUNT;
    slots_[old].segment = SH_SEGMENT_NONE;
    displaced = old;
  }
  s.hand = hand;
  s.segment = segment;
  target.store(slot, std::memory_order_release);
  return displaced;
}

void ChannelRegistry::make_compare_filters(ChannelSlot& s, sh_filter_params p) {
  const sh_filter_mode modes[2] = {SH_FILTER_MODE_PAPER, SH_FILTER_MODE_IMPROVED};
  for (int k = 0; k < 2; ++k) {
    p.mode = modes[k];
    s.filter_compare[k] = std::make_unique<OrientationFilter>(filter_params_from_abi(p));
  }
}

void ChannelRegistry::set_filter_defaults_locked(const sh_filter_params& params) {
  const FilterParams mapped = filter_params_from_abi(params);
  const sh_filter_mode modes[2] = {SH_FILTER_MODE_PAPER, SH_FILTER_MODE_IMPROVED};
  for (ChannelSlot& s : slots_) {
    if (s.in_use.load() && s.filter && !s.desc.has_filter_params) {
      s.filter->set_params(mapped);
      s.filter_abi = params;
      for (int k = 0; k < 2; ++k) {
        if (!s.filter_compare[k]) continue;
        sh_filter_params p = params;
        p.mode = modes[k];
        s.filter_compare[k]->set_params(filter_params_from_abi(p));
      }
    }
  }
}

ChannelConfig ChannelRegistry::config(int slot) const {
  ChannelConfig cfg;
  slots_[static_cast<size_t>(slot)].config.load(cfg);
  return cfg;
}

void ChannelRegistry::set_mount_locked(int slot, const Eigen::Quaterniond& q) {
  ChannelConfig cfg = config(slot);
  cfg.mount[0] = q.x();
  cfg.mount[1] = q.y();
  cfg.mount[2] = q.z();
  cfg.mount[3] = q.w();
  slots_[static_cast<size_t>(slot)].config.store(cfg);
}

// --- views ---------------------------------------------------------------------------------

std::vector<sh_channel_info> ChannelRegistry::infos_locked() const {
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
    info.source = source_id_locked(s.source_index.load());
    std::snprintf(info.name, sizeof(info.name), "%s", s.desc.name.c_str());
    std::snprintf(info.serial, sizeof(info.serial), "%s", s.desc.serial.c_str());
    out.push_back(info);
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  return out;
}

TapChannel ChannelRegistry::tap_channel_locked(int slot) const {
  const ChannelSlot& s = slots_[slot];
  TapChannel c;
  c.id = s.id;
  c.source = source_id_locked(s.source_index.load());
  c.kind = s.desc.kind;
  c.name = s.desc.name;
  c.serial = s.desc.serial;
  c.hand = s.hand;
  c.segment = s.segment;
  ChannelConfig cfg = config(slot);
  std::copy(cfg.mount, cfg.mount + 4, c.mount_xyzw);
  std::copy(cfg.marker_to_wrist, cfg.marker_to_wrist + 3, c.marker_to_wrist_m);
  c.has_filter = s.filter != nullptr;
  c.filter = s.filter_abi;
  return c;
}

TapCalibration ChannelRegistry::tap_calibration_locked(double heading_rad) const {
  TapCalibration c;
  c.heading_rad = heading_rad;
  for (int i = 0; i < SH_MAX_CHANNELS; ++i) {
    const ChannelSlot& s = slots_[i];
    if (!s.in_use.load() || s.desc.kind != SH_CHANNEL_IMU) continue;
    ChannelConfig cfg = config(i);
    c.mounts_xyzw.push_back({s.id, {cfg.mount[0], cfg.mount[1], cfg.mount[2], cfg.mount[3]}});
  }
  return c;
}

}  // namespace steadyhand
