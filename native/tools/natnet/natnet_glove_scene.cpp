#include "natnet/natnet_glove_scene.hpp"

#include <memory>

#include <Eigen/Geometry>

namespace steadyhand::natnet_emu {

PoseFn make_glove_pose(const sim::GloveConfig& config) {
  auto model = std::make_shared<const sim::GloveModel>(config);
  // ENU (x east, y north, z up) -> tracking (x east, y up, z south): -90 deg about +X.
  const Eigen::Quaterniond tracking_from_enu(
      Eigen::AngleAxisd(-0.5 * 3.14159265358979323846, Eigen::Vector3d::UnitX()));
  return [model, tracking_from_enu](double t_s) {
    sim::GloveTruth truth = model->truth_at(t_s);
    ScenePose p;
    p.position_m = {truth.wrist_tracking_m.x(), truth.wrist_tracking_m.y(),
                    truth.wrist_tracking_m.z()};
    Eigen::Quaterniond q = (tracking_from_enu * truth.sensor_to_enu[0]).normalized();
    p.orientation = {q.x(), q.y(), q.z(), q.w()};
    return p;
  };
}

}  // namespace steadyhand::natnet_emu
