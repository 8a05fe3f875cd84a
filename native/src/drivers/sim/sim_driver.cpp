#include "drivers/sim/sim_driver.hpp"

#include <cmath>
#include <string>
#include <vector>

#include "base/clock.hpp"
#include "base/error.hpp"
#include "base/names.hpp"

namespace steadyhand::sim {
namespace {

constexpr double kDegToRad = M_PI / 180.0;
constexpr int kMaxHands = 2;
static_assert(kMaxHands * (kMaxImus + 1) <= SH_MAX_CHANNELS,
              "two simulated hands with a marker each fit a tracker");

const char* hand_word(sh_hand hand) { return hand == SH_HAND_LEFT ? "left" : "right"; }

/// The other hand of sim:?hands=both: the same script on the other hand, its wrist at rest
/// mirrored in x, its noise an independent stream of the same seed.
GloveConfig other_hand(const GloveConfig& g) {
  GloveConfig o = g;
  o.hand = g.hand == SH_HAND_LEFT ? SH_HAND_RIGHT : SH_HAND_LEFT;
  o.wrist_rest_m.x() = -g.wrist_rest_m.x();
  o.noise_stream = g.noise_stream + 1;
  return o;
}

/// One simulated hand: its model and its channels.
struct SimHand {
  explicit SimHand(const GloveConfig& g) : model(g) {}
  GloveModel model;
  int imu[kMaxImus] = {};
  int marker = -1;
};

class SimDriver final : public Driver {
 public:
  explicit SimDriver(const SimOptions& o) : opt_(o) {
    hands_.emplace_back(o.glove);
    if (o.both_hands) hands_.emplace_back(other_hand(o.glove));
  }

  bool has_own_clock() const override { return !opt_.realtime; }

  void declare(SourceContext& ctx) override {
    for (size_t h = 0; h < hands_.size(); ++h) declare_hand(ctx, hands_[h], h == 0);
  }

  void run(SourceContext& ctx) override {
    ctx.set_identity("simulated glove (seed " + std::to_string(opt_.glove.seed) + ")",
                     std::string("motion ") + kMotionNames[static_cast<int>(opt_.glove.motion)]);
    ctx.set_state(SH_SOURCE_CONNECTED);
    const double period_s = 1.0 / opt_.rate_hz;
    const int64_t period_ns = seconds_to_ns(period_s);
    const int64_t start_ns = opt_.realtime ? monotonic_ns() : 1'000'000'000;  // sim time from 1 s
    const int64_t wall_start_ns = monotonic_ns();                             // pacing of speed=K
    SampleClock clock(opt_.timing);
    const bool regular = opt_.timing.jitter == 0.0 && !opt_.timing.gaps;
    for (uint64_t k = 0;; ++k) {
      if (ctx.stop_requested()) return;
      double t = regular ? static_cast<double>(k) * period_s : clock.next();
      if (opt_.duration_s > 0 && t > opt_.duration_s) break;
      int64_t stamp =
          regular ? start_ns + static_cast<int64_t>(k) * period_ns : start_ns + seconds_to_ns(t);
      if (opt_.realtime) {
        int64_t wait = stamp - monotonic_ns();
        if (wait > 0 && ctx.wait_for_stop(std::chrono::nanoseconds(wait))) return;
      } else if (opt_.speed > 0) {
        int64_t due = wall_start_ns + static_cast<int64_t>(t / opt_.speed * 1e9);
        int64_t wait = due - monotonic_ns();
        if (wait > 0 && ctx.wait_for_stop(std::chrono::nanoseconds(wait))) return;
      }
      // "Read" once due; every channel of both hands at one instant: one frame, whose hands
      // are solved once.
      const int64_t arrival_ns = opt_.realtime ? monotonic_ns() : 0;
      ctx.begin_frame();
      for (SimHand& hand : hands_) push_hand(ctx, hand, t, stamp, arrival_ns, k + 1);
      ctx.end_frame();
      ctx.counters().packets.fetch_add(1, std::memory_order_relaxed);
      if (!opt_.realtime) ctx.set_source_time(stamp);
    }
    ctx.set_state(SH_SOURCE_FINISHED);
  }

 private:
  /// The channels of one hand: its IMUs in kImuSegments order, then its wrist marker. The
  /// first hand keeps the one-hand names and serials; the other's say which hand it is.
  void declare_hand(SourceContext& ctx, SimHand& hand, bool first) {
    const GloveConfig& g = hand.model.config();
    const std::string hand_prefix = opt_.both_hands ? std::string(hand_word(g.hand)) + " " : "";
    const std::string serial_prefix = "SIM" + std::to_string(opt_.glove.seed) + "-" +
                                      (first                    ? ""
                                       : g.hand == SH_HAND_LEFT ? "L"
                                                                : "R");
    for (int i = 0; i < g.imu_count; ++i) {
      ChannelDesc d;
      d.kind = SH_CHANNEL_IMU;
      d.name =
          "sim imu" + std::to_string(i) + " (" + hand_prefix + segment_name(kImuSegments[i]) + ")";
      d.serial = serial_prefix + std::to_string(i);
      d.hand = g.hand;
      d.segment = kImuSegments[i];
      hand.imu[i] = ctx.add_channel(d);
    }
    if (opt_.marker) {
      ChannelDesc d;
      d.kind = SH_CHANNEL_POSITION;
      d.name = "sim " + hand_prefix + "wrist marker";
      d.hand = g.hand;
      d.segment = SH_SEGMENT_WRIST;
      hand.marker = ctx.add_channel(d);
    }
  }

  /// One sample of every IMU of a hand (with its truth), then its marker.
  void push_hand(SourceContext& ctx, SimHand& hand, double t, int64_t stamp, int64_t arrival_ns,
                 uint64_t sequence) {
    GloveTruth truth = hand.model.truth_at(t);
    GloveReadings readings = hand.model.measure_all(truth);
    for (int i = 0; i < hand.model.config().imu_count; ++i) {
      ImuSample s;
      s.time_ns = stamp;
      s.arrival_ns = arrival_ns;
      s.device_sequence = sequence;
      s.gyro_rad_s = readings[i].gyro_rad_s.cast<float>();
      s.accel_m_s2 = readings[i].accel_m_s2.cast<float>();
      s.mag_uT = readings[i].mag_uT.cast<float>();
      s.has_truth = true;
      s.truth = truth.sensor_to_enu[i].cast<float>();
      s.truth_segment = truth.segment_to_enu[i].cast<float>();
      s.bias_truth_rad_s = hand.model.gyro_bias_at(i, t).cast<float>();
      ctx.push_imu(hand.imu[i], s);
    }
    if (hand.marker >= 0) {
      PositionSample p;
      p.time_ns = stamp;
      p.arrival_ns = arrival_ns;
      p.device_sequence = sequence;
      p.tracked = true;
      p.position_m = truth.wrist_tracking_m.cast<float>();
      p.has_truth = true;
      p.position_truth_m = p.position_m;
      ctx.push_position(hand.marker, p);
    }
  }

  SimOptions opt_;
  std::vector<SimHand> hands_;
};

/// bias_dps: one magnitude for every IMU or one each (deg/s), along the default directions.
void parse_biases(const Uri& uri, UriOptions& o, GloveConfig* g) {
  if (!o.has("bias_dps")) return;
  std::vector<double> b =
      o.get_doubles("bias_dps", {}, static_cast<size_t>(g->imu_count));  // imu_count or 1
  for (int i = 0; i < g->imu_count; ++i) {
    double dps = b[static_cast<size_t>(i)];
    if (!(dps >= 0.0 && dps <= 100.0)) {
      throw_bad_uri(uri.text,
                    "key 'bias_dps': " + std::to_string(dps) + " deg/s is out of range [0, 100]");
    }
    Eigen::Vector3d dir = g->gyro_bias_rad_s[static_cast<size_t>(i)].normalized();
    g->gyro_bias_rad_s[static_cast<size_t>(i)] = dir * dps * kDegToRad;
  }
}

}  // namespace

SimOptions parse_sim_options(const Uri& uri) {
  if (!uri.path.empty() && uri.path != "glove") {
    throw_bad_uri(uri.text, "sim has one device, 'glove' (or nothing)");
  }
  UriOptions o(uri);
  SimOptions s;
  s.glove.hand = o.get_choice("hand", 1, {"left", "right"}) == 0 ? SH_HAND_LEFT : SH_HAND_RIGHT;
  s.both_hands = o.get_choice("hands", 0, {"one", "both"}) == 1;
  s.glove.imu_count = static_cast<int>(o.get_int("imus", kImuCount, 1, kMaxImus));
  if (s.both_hands) {
    // Side by side, each 0.15 m to its own side of the one-hand rest (x = 0).
    s.glove.wrist_rest_m.x() = s.glove.hand == SH_HAND_LEFT ? -0.15 : 0.15;
  }
  s.glove.motion = static_cast<Motion>(
      o.get_choice("motion", static_cast<int>(Motion::Demo),
                   {"static", "slow_rotation", "fast_rotation", "fast_motion", "flex", "reach",
                    "demo", "cube_task", "shake", "impacts", "spin", "fast_translation"}));
  s.rate_hz = o.get_double("rate_hz", 100.0, 1.0, 2000.0);
  s.glove.seed = static_cast<uint64_t>(o.get_int("seed", 1, 0, INT64_MAX));
  s.timing.rate_hz = s.rate_hz;
  s.timing.seed = s.glove.seed;
  s.realtime = o.get_bool("realtime", true);
  s.duration_s = o.get_double("duration_s", 0.0, 0.0, 7 * 24 * 3600.0);
  s.marker = o.get_bool("marker", true);
  double noise = o.get_double("noise", 1.0, 0.0, 100.0);
  s.glove.gyro_noise_rad_s *= noise;
  s.glove.accel_noise_m_s2 *= noise;
  s.glove.mag_noise_uT *= noise;
  parse_biases(uri, o, &s.glove);
  s.glove.heading_deg = o.get_double("heading_deg", 0.0, -360.0, 360.0);
  s.glove.mount_error_deg = o.get_double("mount_error_deg", 0.0, 0.0, 90.0);
  s.glove.mag_disturbance = o.get_bool("mag_disturbance", false);
  s.glove.disturbance_t0_s = o.get_double("disturbance_t0_s", s.glove.disturbance_t0_s, 0.0, 1e6);
  s.glove.disturbance_uT = o.get_double("disturbance_uT", s.glove.disturbance_uT, 0.0, 1000.0);
  s.glove.index_flexes = o.get_bool("flex", true);
  s.glove.gyro_bias_drift_rad_s = o.get_double("bias_drift_dps", 0.0, 0.0, 100.0) * kDegToRad;
  s.glove.gyro_bias_drift_period_s =
      o.get_double("bias_drift_period_s", s.glove.gyro_bias_drift_period_s, 1.0, 1e6);
  s.glove.gyro_scale_error = o.get_double("gyro_scale_error", 0.0, -0.5, 0.5);
  s.glove.accel_clip_m_s2 = o.get_double("accel_clip_g", 0.0, 0.0, 1000.0) * 9.81;
  s.glove.magnet_distance_m = o.get_double("magnet_cm", 0.0, 0.0, 100.0) / 100.0;
  if (o.has("desk_uT")) {
    std::vector<double> d = o.get_doubles("desk_uT", {}, 3);
    s.glove.desk_offset_uT = Eigen::Vector3d(d[0], d[1], d[2]);
  }
  s.timing.jitter = o.get_double("jitter", 0.0, 0.0, 0.9);
  s.timing.gaps = o.get_bool("gaps", false);
  bool has_speed = o.has("speed");
  s.speed = o.get_double("speed", 0.0, 0.0, 1e6);
  o.finish();
  if (has_speed && s.realtime) {
    throw_bad_uri(uri.text, "speed applies to realtime=0 (simulated time) only");
  }
  if (!s.realtime && s.duration_s <= 0.0) {
    throw_bad_uri(uri.text, "realtime=0 needs duration_s (it would never end)");
  }
  return s;
}

std::unique_ptr<Driver> make_sim_driver(const Uri& uri) {
  return std::make_unique<SimDriver>(parse_sim_options(uri));
}

}  // namespace steadyhand::sim
