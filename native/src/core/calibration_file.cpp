// Calibration files (docs/calibration.md): JSON with the heading alignment and, per sensor
// serial number, the mounting offset. Written and read only at the caller's path.
#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "base/error.hpp"
#include "base/names.hpp"
#include "base/os_file.hpp"
#include "base/unit_quaternion.hpp"
#include "core/calibration.hpp"

namespace steadyhand {
namespace {
constexpr const char* kFormat = "steadyhand-calibration";
constexpr int kVersion = 1;
}  // namespace

void Calibration::save(const std::string& path) const {
  nlohmann::json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["heading_alignment_rad"] = heading();
  nlohmann::json sensors = nlohmann::json::object();
  {
    auto lock = registry_.lock();
    for (const auto& [serial, q] : pending_mounts_) {
      sensors[serial] = {{"mounting_xyzw", {q.x(), q.y(), q.z(), q.w()}}};
    }
    for (int i = 0; i < SH_MAX_CHANNELS; ++i) {
      const ChannelSlot& s = registry_.slot(i);
      if (!s.in_use.load() || s.desc.serial.empty() || s.desc.kind != SH_CHANNEL_IMU) continue;
      const ChannelConfig cfg = registry_.config(i);
      nlohmann::json e;
      e["mounting_xyzw"] = {cfg.mount[0], cfg.mount[1], cfg.mount[2], cfg.mount[3]};
      if (s.hand != SH_HAND_COUNT) {
        e["hand"] = s.hand == SH_HAND_LEFT ? "left" : "right";
        e["segment"] = segment_name(s.segment);
      }
      sensors[s.desc.serial] = e;
    }
  }
  j["sensors"] = sensors;
  std::string text = j.dump(2) + "\n";
  std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(SH_ERROR_IO, "cannot write calibration file '" + tmp + "'");
    out << text;
    out.flush();
    if (!out) throw Error(SH_ERROR_IO, "cannot write calibration file '" + tmp + "'");
  }
  if (!os::replace_file(tmp, path)) {
    std::remove(tmp.c_str());
    throw Error(SH_ERROR_IO, "cannot replace calibration file '" + path + "'");
  }
}

void Calibration::load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(SH_ERROR_IO, "cannot open calibration file '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  nlohmann::json j = nlohmann::json::parse(ss.str(), nullptr, false);
  auto bad = [&](const std::string& why) {
    throw Error(SH_ERROR_FORMAT, "calibration file '" + path + "': " + why);
  };
  if (j.is_discarded() || !j.is_object()) bad("not a JSON object");
  if (!j.contains("format") || j["format"] != kFormat)
    bad("missing \"format\": \"" + std::string(kFormat) + "\"");
  if (!j.contains("version") || !j["version"].is_number_integer())
    bad("missing integer \"version\"");
  if (j["version"].get<int>() > kVersion) {
    bad("version " + std::to_string(j["version"].get<int>()) +
        " is newer than this library reads (" + std::to_string(kVersion) + ")");
  }
  double heading_rad = 0;
  if (j.contains("heading_alignment_rad")) {
    if (!j["heading_alignment_rad"].is_number()) bad("\"heading_alignment_rad\" is not a number");
    heading_rad = j["heading_alignment_rad"].get<double>();
    if (!std::isfinite(heading_rad)) bad("\"heading_alignment_rad\" is not finite");
  }
  std::map<std::string, Eigen::Quaterniond> mounts;
  if (j.contains("sensors")) {
    if (!j["sensors"].is_object()) bad("\"sensors\" is not an object");
    for (const auto& [serial, e] : j["sensors"].items()) {
      if (!e.is_object() || !e.contains("mounting_xyzw") || !e["mounting_xyzw"].is_array() ||
          e["mounting_xyzw"].size() != 4) {
        bad("sensor '" + serial + "' needs \"mounting_xyzw\": [x, y, z, w]");
      }
      double v[4];
      for (size_t i = 0; i < 4; ++i) {
        if (!e["mounting_xyzw"][i].is_number())
          bad("sensor '" + serial + "': non-numeric mounting");
        v[i] = e["mounting_xyzw"][i].get<double>();
      }
      Eigen::Quaterniond q(v[3], v[0], v[1], v[2]);
      if (!is_unit_quaternion(q)) {
        bad("sensor '" + serial + "': mounting is not a unit quaternion");
      }
      mounts[serial] = q.normalized();
    }
  }
  // Everything validated: apply.
  set_heading(heading_rad);
  auto lock = registry_.lock();
  pending_mounts_ = mounts;
  for (int i = 0; i < SH_MAX_CHANNELS; ++i) {
    if (registry_.slot(i).in_use.load()) apply_pending_locked(i);
  }
  changed_locked();
}

}  // namespace steadyhand
