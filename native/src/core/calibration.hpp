// Calibration: the mounting of each sensor on its segment and the heading alignment of the IMU
// earth frame to the tracking frame — set from a flat hand, from a rigid body, by hand, from a
// calibration file (docs/calibration.md) or from a recording being replayed. Every change is
// described to the taps, and the hands are solved again with it.
#pragma once

#include <map>
#include <string>

#include <Eigen/Geometry>

#include "core/channel_registry.hpp"
#include "core/events.hpp"
#include "core/pose_reader.hpp"
#include "core/tap_set.hpp"
#include "core/tracker_config.hpp"

namespace steadyhand {

class Calibration {
 public:
  Calibration(ChannelRegistry& registry, TrackerConfig& config, PoseReader& poses,
              EventQueue& events, const TapSet& taps)
      : registry_(registry), config_(config), poses_(poses), events_(events), taps_(taps) {}

  // Configuration calls (one configuring thread at a time); the tracker checks it runs where
  // a call needs live samples. Errors: docs of the matching sh_tracker_* function.
  void calibrate_flat_hand(sh_hand hand, bool set_heading);
  void align_heading_to_rigid_body(sh_hand hand);
  void reset(sh_hand hand);
  void set_mounting(sh_channel_id channel, const Eigen::Quaterniond& segment_to_sensor);
  Eigen::Quaterniond mounting(sh_channel_id channel) const;
  void set_heading(double yaw_rad);
  double heading() const { return config_.global().heading_rad; }
  /// The calibration file (core/calibration_file.cpp): written atomically; a file is read
  /// whole and validated before anything is applied. Mountings of sensors not present yet are
  /// kept and applied when a channel with that serial appears.
  void save(const std::string& path) const;
  void load(const std::string& path);

  /// A channel appeared or got its serial: apply a loaded mounting for it, if any.
  void apply_pending_locked(int slot);
  /// Replay (its driver thread): a recorded mounting / heading change. Invalid values are
  /// ignored (the replay driver validates them).
  void apply_recorded_mounting(int slot, const double q_xyzw[4]);
  void apply_recorded_heading(double yaw_rad);

  /// Solves both hands again and describes the calibration to the taps that want it
  /// (registry lock held).
  void changed_locked();

 private:
  void changed();
  void emit_done(sh_hand hand);

  ChannelRegistry& registry_;
  TrackerConfig& config_;
  PoseReader& poses_;
  EventQueue& events_;
  const TapSet& taps_;
  std::map<std::string, Eigen::Quaterniond> pending_mounts_;  // serial -> mount; registry lock
};

}  // namespace steadyhand
