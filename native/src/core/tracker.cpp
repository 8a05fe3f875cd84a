#include "core/tracker.hpp"

#include <algorithm>
#include <cmath>

#include "base/clock.hpp"
#include "base/error.hpp"
#include "base/names.hpp"
#include "core/plain_arrays.hpp"
#include "drivers/driver_registry.hpp"
#include "filter/conventions.hpp"
#include "filter/filter_params_map.hpp"
#include "skeleton/hand_model.hpp"

namespace steadyhand {

Tracker::Tracker(const sh_tracker_desc& desc)
    : convention_(desc.convention),
      logger_(desc.log_callback, desc.log_user, desc.log_level),
      poses_(registry_, config_, flex_, desc.convention),
      pipeline_(registry_, poses_, flex_, events_, taps_),
      calibration_(registry_, config_, poses_, events_, taps_),
      filter_params_(default_abi_filter_params()) {
  filter_params_.mode = desc.filter_mode;
  own_mode_.store(desc.filter_mode, std::memory_order_relaxed);
  registry_.set_compare_modes((desc.flags & SH_TRACKER_COMPARE_MODES) != 0);
}

void Tracker::hand_pose_in_mode(sh_hand hand, sh_filter_mode mode, sh_hand_pose& out) const {
  // The tracker's own mode without the registry lock (a frame loop calls this every frame).
  const int own = own_mode_.load(std::memory_order_relaxed);
  if (mode == own) {
    poses_.hand_pose(hand, out);
    return;
  }
  if (mode == SH_FILTER_MODE_OFF) {
    poses_.hand_pose_from(hand, PoseSource::Off, out);
    return;
  }
  if (!registry_.compare_modes()) {
    throw Error(SH_ERROR_INVALID_STATE,
                std::string("the tracker runs ") + filter_mode_name(own) +
                    " and OFF only; create it with SH_TRACKER_COMPARE_MODES to read " +
                    filter_mode_name(mode));
  }
  poses_.hand_pose_from(
      hand, mode == SH_FILTER_MODE_PAPER ? PoseSource::Paper : PoseSource::Improved, out);
}

Tracker::~Tracker() {
  stop_sources();
  std::vector<std::unique_ptr<SourceHost>> sources;
  {
    auto lock = registry_.lock();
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
  sh_source_id id;
  SourceHost* host;
  {
    auto lock = registry_.lock();
    const int index = registry_.add_source_locked(next_source_id_, driver->has_own_clock());
    id = next_source_id_++;
    SourceParts parts{*this, registry_, pipeline_, calibration_, events_, logger_};
    sources_.push_back(std::make_unique<SourceHost>(parts, index, id, uri_text, std::move(driver)));
    host = sources_.back().get();
    if (taps_.active()) {
      TapSource s = tap_source(*host);
      taps_.each_active([&](SampleTap& t) { t.source_changed(s); });
    }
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

SourceHost* Tracker::find_source_locked(sh_source_id id) const {
  for (const auto& s : sources_) {
    if (s->id() == id) return s.get();
  }
  return nullptr;
}

SourceHost& Tracker::source_locked(sh_source_id id) const {
  SourceHost* h = find_source_locked(id);
  if (!h) throw Error(SH_ERROR_NOT_FOUND, "no source with id " + std::to_string(id));
  return *h;
}

void Tracker::remove_source(sh_source_id id) {
  std::unique_ptr<SourceHost> host;
  {
    auto lock = registry_.lock();
    auto it = std::find_if(sources_.begin(), sources_.end(),
                           [id](const auto& s) { return s->id() == id; });
    if (it == sources_.end()) {
      throw Error(SH_ERROR_NOT_FOUND, "no source with id " + std::to_string(id));
    }
    host = std::move(*it);
    sources_.erase(it);
  }
  host->stop();
  auto lock = registry_.lock();
  registry_.remove_source_locked(host->index(), host->slots());
  poses_.refresh_all();  // its channels no longer drive a hand
}

void Tracker::start() {
  if (running()) throw Error(SH_ERROR_INVALID_STATE, "the tracker is already running");
  auto lock = registry_.lock();
  for (auto& s : sources_) s->start();
  running_.store(true, std::memory_order_release);
}

void Tracker::stop() {
  if (!running()) throw Error(SH_ERROR_INVALID_STATE, "the tracker is not running");
  stop_sources();
}

void Tracker::stop_sources() {
  std::vector<SourceHost*> hosts;
  {
    auto lock = registry_.lock();
    for (auto& s : sources_) hosts.push_back(s.get());
  }
  for (SourceHost* h : hosts) h->stop();  // joins; drivers may take the registry lock
  running_.store(false, std::memory_order_release);
}

uint32_t Tracker::step_source(sh_source_id id, uint32_t max_samples) {
  if (!running()) throw Error(SH_ERROR_INVALID_STATE, "the tracker is not running");
  SourceHost* host = nullptr;
  {
    auto lock = registry_.lock();
    host = &source_locked(id);
  }
  if (!host->stepped()) {
    throw Error(SH_ERROR_UNSUPPORTED, "source " + std::to_string(id) + " (" + host->uri() +
                                          ") is not stepped: only replay:FILE?speed=step is");
  }
  return host->step(max_samples);
}

void Tracker::source_status(sh_source_id source, sh_source_status& out) const {
  auto lock = registry_.lock();
  const SourceHost& h = source_locked(source);
  h.fill_status(out);
  out.channel_count = static_cast<uint32_t>(h.slots().size());
}

int Tracker::source_index(sh_source_id source) const {
  auto lock = registry_.lock();
  return source_locked(source).index();
}

TapSource Tracker::tap_source(const SourceHost& host) const {
  TapSource s;
  s.id = host.id();
  s.uri = host.uri();
  s.own_clock = host.has_own_clock();
  host.identity(s.device, s.firmware);
  return s;
}

void Tracker::source_changed(const SourceHost& host) {
  if (!taps_.active()) return;
  TapSource s = tap_source(host);
  taps_.each_active([&](SampleTap& t) { t.source_changed(s); });
}

// --- channels ------------------------------------------------------------------------------

void Tracker::describe_channel_locked(int slot) const {
  if (!taps_.active()) return;
  TapChannel c = registry_.tap_channel_locked(slot);
  taps_.each_active([&](SampleTap& t) { t.channel_changed(c); });
}

int Tracker::add_channel(int source_index, const ChannelDesc& desc) {
  int slot;
  sh_channel_id id;
  {
    auto lock = registry_.lock();
    slot = registry_.add_channel_locked(source_index, desc, filter_params_);
    id = registry_.slot(slot).id;
  }
  if (desc.hand != SH_HAND_COUNT && desc.segment != SH_SEGMENT_NONE) {
    bind_channel(id, desc.hand, desc.segment);
  }
  sh_event e = make_event(SH_EVENT_CHANNEL_ADDED, monotonic_ns(), desc.hand);
  e.channel = id;
  {
    auto lock = registry_.lock();
    calibration_.apply_pending_locked(slot);
    describe_channel_locked(slot);
    e.source = registry_.source_id_locked(source_index);
    poses_.refresh_all();
  }
  events_.push(e);
  return slot;
}

void Tracker::set_channel_serial(int slot, const std::string& serial) {
  auto lock = registry_.lock();
  registry_.slot(slot).desc.serial = serial;
  calibration_.apply_pending_locked(slot);
  describe_channel_locked(slot);
  poses_.refresh_all();
}

void Tracker::bind_channel(sh_channel_id channel, sh_hand hand, sh_segment segment) {
  auto lock = registry_.lock();
  const int slot = registry_.slot_of_locked(channel);
  const int displaced = registry_.bind_locked(slot, hand, segment);
  if (displaced >= 0) describe_channel_locked(displaced);
  describe_channel_locked(slot);
  poses_.refresh_all();  // the hand it left and the hand it joined
}

std::vector<sh_channel_info> Tracker::channels() const {
  auto lock = registry_.lock();
  return registry_.infos_locked();
}

void Tracker::channel_state(sh_channel_id channel, sh_channel_state& out) const {
  int slot;
  sh_channel_kind kind;
  {
    // The slot's registry data (desc) may be rewritten when a slot is reused: read it here.
    auto lock = registry_.lock();
    slot = registry_.slot_of_locked(channel);
    kind = registry_.slot(slot).desc.kind;
  }
  poses_.channel_state(slot, channel, kind, out);
}

namespace {
sh_latency_stats to_abi(const LatencySummary& l) {
  sh_latency_stats out{};
  out.count = l.count;
  out.last_ns = l.last_ns;
  out.p50_ns = l.p50_ns;
  out.p99_ns = l.p99_ns;
  out.max_ns = l.max_ns;
  return out;
}
}  // namespace

void Tracker::channel_statistics(sh_channel_id channel, sh_channel_statistics& out) const {
  int slot;
  {
    auto lock = registry_.lock();
    slot = registry_.slot_of_locked(channel);
  }
  const ChannelSlot& s = registry_.slot(slot);
  ChannelSnapshot snap;
  if (!s.value.load(snap)) throw Error(SH_ERROR_INTERNAL, "channel snapshot busy");
  const ChannelLatency& l = s.latency;
  out = sh_channel_statistics{};
  out.struct_size = sizeof out;
  out.id = channel;
  out.samples = snap.samples;
  out.sequence_gaps = l.sequence_gaps();
  out.last_sample_ns = snap.timestamp_ns;
  out.last_published_ns = l.last_published_ns();
  out.transport_wait = to_abi(l.stage(LatencyStage::TransportWait).summary());
  out.decode = to_abi(l.stage(LatencyStage::Decode).summary());
  out.filter = to_abi(l.stage(LatencyStage::Filter).summary());
  out.solve = to_abi(l.stage(LatencyStage::Solve).summary());
  out.publish = to_abi(l.stage(LatencyStage::Publish).summary());
  out.total = to_abi(l.stage(LatencyStage::Total).summary());
}

void Tracker::reset_channel_statistics(sh_channel_id channel) {
  auto lock = registry_.lock();
  if (channel != SH_INVALID_ID) {
    registry_.slot(registry_.slot_of_locked(channel)).latency.reset();
    return;
  }
  for (int i = 0; i < SH_MAX_CHANNELS; ++i) {
    ChannelSlot& s = registry_.slot(i);
    if (s.in_use.load()) s.latency.reset();
  }
}

// --- calibration and geometry --------------------------------------------------------------

void Tracker::calibrate_flat_hand(sh_hand hand, bool set_heading) {
  check_hand(hand);
  if (!running()) throw Error(SH_ERROR_INVALID_STATE, "calibration needs a running tracker");
  calibration_.calibrate_flat_hand(hand, set_heading);
}

void Tracker::align_heading_to_rigid_body(sh_hand hand) {
  check_hand(hand);
  if (!running()) {
    throw Error(SH_ERROR_INVALID_STATE, "heading alignment needs a running tracker");
  }
  calibration_.align_heading_to_rigid_body(hand);
}

void Tracker::reset_calibration(sh_hand hand) {
  check_hand(hand);
  calibration_.reset(hand);
}

void Tracker::set_mounting(sh_channel_id channel, const Eigen::Quaterniond& q) {
  calibration_.set_mounting(channel, q);
}

Eigen::Quaterniond Tracker::mounting(sh_channel_id channel) const {
  return calibration_.mounting(channel);
}

void Tracker::set_bone_length(sh_hand hand, sh_segment segment, double length_m) {
  check_hand(hand);
  check_segment(segment);
  if (!std::isfinite(length_m) || length_m <= 0.0 || length_m >= 0.5) {
    throw Error(SH_ERROR_INVALID_ARGUMENT, "bone length must be in (0, 0.5) m");
  }
  HandConfig c = config_.hand(hand);
  c.bone_length_m[segment] = length_m;
  config_.set_hand(hand, c);
  poses_.refresh(hand);
}

double Tracker::bone_length(sh_hand hand, sh_segment segment) const {
  check_hand(hand);
  check_segment(segment);
  return config_.hand(hand).bone_length_m[segment];
}

void Tracker::set_anchor(sh_hand hand, const Eigen::Vector3d& p) {
  check_hand(hand);
  if (!p.allFinite()) throw Error(SH_ERROR_INVALID_ARGUMENT, "anchor must be finite");
  HandConfig c = config_.hand(hand);
  v_to(position_to_yup(p, convention_), c.anchor_yup);
  config_.set_hand(hand, c);
  poses_.refresh(hand);
}

void Tracker::set_timeouts(double stale_s, double lost_s) {
  if (!std::isfinite(stale_s) || !std::isfinite(lost_s) || stale_s <= 0.0 || lost_s < stale_s ||
      lost_s > 3600.0) {
    throw Error(SH_ERROR_INVALID_ARGUMENT, "timeouts need 0 < stale_s <= lost_s <= 3600");
  }
  config_.update_global([&](GlobalConfig& g) {
    g.stale_ns = seconds_to_ns(stale_s);
    g.lost_ns = seconds_to_ns(lost_s);
  });
  poses_.refresh_all();  // the snapshots carry the time-outs their reads judge by
}

void Tracker::set_filter_params(const sh_filter_params& params) {
  (void)filter_params_from_abi(params);  // validates
  if (running()) {
    throw Error(SH_ERROR_INVALID_STATE,
                "filter parameters can only be changed while the tracker is stopped");
  }
  auto lock = registry_.lock();
  filter_params_ = params;
  own_mode_.store(params.mode, std::memory_order_relaxed);
  registry_.set_filter_defaults_locked(params);
}

sh_filter_params Tracker::filter_params() const {
  auto lock = registry_.lock();
  return filter_params_;
}

// --- taps ----------------------------------------------------------------------------------

void Tracker::attach_tap(SampleTap& tap) {
  if (running()) throw Error(SH_ERROR_INVALID_STATE, "taps are attached to a stopped tracker");
  auto lock = registry_.lock();
  taps_.attach(tap);
}

void Tracker::detach_tap(SampleTap& tap) {
  if (running()) throw Error(SH_ERROR_INVALID_STATE, "taps are detached from a stopped tracker");
  auto lock = registry_.lock();
  taps_.detach(tap);
}

void Tracker::describe(const std::function<void(const TapState&)>& begin) const {
  TapState st;
  TapSession& s = st.session;
  s.convention = convention_;
  const GlobalConfig g = config_.global();
  s.stale_s = ns_to_seconds(g.stale_ns);
  s.lost_s = ns_to_seconds(g.lost_ns);
  s.flex_begin_rad = flex_.begin_rad();
  s.flex_end_rad = flex_.end_rad();
  for (int h = 0; h < SH_HAND_COUNT; ++h) {
    const HandConfig c = config_.hand(static_cast<sh_hand>(h));
    std::copy(c.bone_length_m, c.bone_length_m + SH_SEGMENT_COUNT, s.hands[h].bone_length_m);
    std::copy(c.anchor_yup, c.anchor_yup + 3, s.hands[h].anchor_yup_m);
  }
  auto lock = registry_.lock();
  s.filter = filter_params_;
  for (const auto& src : sources_) st.sources.push_back(tap_source(*src));
  for (int i = 0; i < SH_MAX_CHANNELS; ++i) {
    if (registry_.slot(i).in_use.load()) st.channels.push_back(registry_.tap_channel_locked(i));
  }
  st.calibration = registry_.tap_calibration_locked(calibration_.heading());
  begin(st);
}

}  // namespace steadyhand
