#include "core/calibration.hpp"

#include <cmath>

#include "base/clock.hpp"
#include "base/error.hpp"
#include "base/names.hpp"
#include "base/unit_quaternion.hpp"
#include "core/plain_arrays.hpp"
#include "filter/conventions.hpp"
#include "skeleton/hand_model.hpp"

namespace steadyhand {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

/// Heading of a Y-up orientation: the angle of its -Z axis about +Y, CCW seen from above,
/// 0 when it points to -Z.
double yup_heading(const Quaterniond& q) {
  Vector3d f = q * Vector3d(0, 0, -1);
  return std::atan2(-f.x(), -f.z());
}

}  // namespace

void Calibration::changed_locked() {
  poses_.refresh_all();
  if (!taps_.active()) return;
  TapCalibration c = registry_.tap_calibration_locked(heading());
  taps_.each_active([&](SampleTap& t) { t.calibration_changed(c); });
}

void Calibration::changed() {
  auto lock = registry_.lock();
  changed_locked();
}

void Calibration::emit_done(sh_hand hand) {
  events_.push(make_event(SH_EVENT_CALIBRATION_DONE, monotonic_ns(), hand));
}

void Calibration::calibrate_flat_hand(sh_hand hand, bool set_heading) {
  auto lock = registry_.lock();
  int palm = registry_.imu_slot(hand, SH_SEGMENT_PALM);
  auto sensor_q = [&](int slot, Quaterniond& q) {
    ChannelSnapshot snap;
    if (!registry_.slot(slot).value.load(snap) || !(snap.flags & SH_CHANNEL_VALID)) return false;
    q = q_from(snap.q);
    return true;
  };
  Quaterniond q_palm;
  if (palm < 0 || !sensor_q(palm, q_palm)) {
    throw Error(SH_ERROR_NOT_READY, "the palm channel has no valid orientation yet");
  }
  const GlobalConfig g = config_.update_global([&](GlobalConfig& c) {
    if (!set_heading) return;
    // Heading such that the palm sensor's forward axis (-z) points to -Z of the output
    // frame (north in the IMU earth frame) after alignment.
    Vector3d fwd = q_palm * Vector3d(0, 0, -1);
    double yaw = std::atan2(-fwd.x(), fwd.y());  // CCW angle from north to fwd
    c.heading_rad = -yaw;
  });
  const Quaterniond align = yup_from_enu() * heading_rotation(g.heading_rad);
  for (int seg = 0; seg < SH_SEGMENT_COUNT; ++seg) {
    int slot = registry_.imu_slot(hand, seg);
    Quaterniond q;
    if (slot < 0 || !sensor_q(slot, q)) continue;
    // Rest pose of the segment in Y-up is the palm's rest (identity) times the rest offset.
    Quaterniond rest = skeleton::rest_relative_to_palm(hand, seg);
    registry_.set_mount_locked(slot, ((align * q).conjugate() * rest).normalized());
  }
  emit_done(hand);
  changed_locked();
}

void Calibration::align_heading_to_rigid_body(sh_hand hand) {
  int pslot = registry_.position_slot(hand);
  ChannelSnapshot rb;
  if (pslot < 0 || registry_.slot(pslot).desc.kind != SH_CHANNEL_RIGID_BODY ||
      !registry_.slot(pslot).value.load(rb) || !(rb.flags & SH_CHANNEL_VALID) ||
      (rb.flags & SH_CHANNEL_OCCLUDED)) {
    throw Error(SH_ERROR_NOT_READY, "no tracked rigid body is bound to this hand's wrist");
  }
  int palm = registry_.imu_slot(hand, SH_SEGMENT_PALM);
  ChannelSnapshot ps;
  ChannelConfig cfg;
  if (palm < 0 || !registry_.slot(palm).value.load(ps) || !(ps.flags & SH_CHANNEL_VALID) ||
      !registry_.slot(palm).config.load(cfg)) {
    throw Error(SH_ERROR_NOT_READY, "the palm channel has no valid orientation yet");
  }
  // Both headings are rotations about the vertical (ENU up = Y-up +Y), counter-clockwise.
  double rb_heading = yup_heading(q_from(rb.rb_q));
  double palm_heading = yup_heading(yup_from_enu() * q_from(ps.q) * q_from(cfg.mount));
  set_heading(rb_heading - palm_heading);
  emit_done(hand);
}

void Calibration::reset(sh_hand hand) {
  auto lock = registry_.lock();
  for (int seg = 0; seg < SH_SEGMENT_COUNT; ++seg) {
    int slot = registry_.imu_slot(hand, seg);
    if (slot >= 0) registry_.set_mount_locked(slot, Quaterniond::Identity());
  }
  config_.update_global([](GlobalConfig& g) { g.heading_rad = 0; });
  changed_locked();
}

void Calibration::set_mounting(sh_channel_id channel, const Quaterniond& q) {
  if (!is_unit_quaternion(q)) {
    throw Error(SH_ERROR_INVALID_ARGUMENT, "mounting must be a unit quaternion");
  }
  auto lock = registry_.lock();
  registry_.set_mount_locked(registry_.slot_of_locked(channel), q.normalized());
  changed_locked();
}

Quaterniond Calibration::mounting(sh_channel_id channel) const {
  auto lock = registry_.lock();
  return q_from(registry_.config(registry_.slot_of_locked(channel)).mount);
}

void Calibration::set_heading(double yaw_rad) {
  if (!std::isfinite(yaw_rad)) throw Error(SH_ERROR_INVALID_ARGUMENT, "heading must be finite");
  config_.update_global(
      [&](GlobalConfig& g) { g.heading_rad = std::remainder(yaw_rad, 2.0 * M_PI); });
  changed();
}

void Calibration::apply_pending_locked(int slot) {
  const ChannelSlot& s = registry_.slot(slot);
  if (s.desc.serial.empty()) return;
  auto it = pending_mounts_.find(s.desc.serial);
  if (it != pending_mounts_.end()) registry_.set_mount_locked(slot, it->second);
}

void Calibration::apply_recorded_mounting(int slot, const double q[4]) {
  if (!is_unit_quaternion(q_from(q))) return;  // validated by replay
  auto lock = registry_.lock();
  ChannelConfig cfg = registry_.config(slot);
  std::copy(q, q + 4, cfg.mount);
  registry_.slot(slot).config.store(cfg);
  changed_locked();
}

void Calibration::apply_recorded_heading(double yaw_rad) {
  if (std::isfinite(yaw_rad)) set_heading(yaw_rad);
}

}  // namespace steadyhand
