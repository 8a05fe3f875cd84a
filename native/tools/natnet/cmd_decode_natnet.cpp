// `steadyhand decode natnet FILE [--version X.Y]`: one captured NatNet datagram (UDP
// payload, starting with the 4-byte header) printed as JSON, decoded by the client's parser.
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_args.hpp"
#include "commands.hpp"
#include "drivers/natnet/natnet_parser.hpp"

namespace steadyhand::cli {
namespace {

using nlohmann::json;
using namespace steadyhand::natnet;

const char* kUsage =
    "usage: steadyhand decode natnet FILE [--version X.Y]\n"
    "Prints one captured NatNet datagram (the UDP payload, from the 4-byte message header\n"
    "on, e.g. exported from Wireshark as raw bytes) as JSON. Frames and model definitions\n"
    "are not self-describing: give the server's NatNet version (from its server info,\n"
    "e.g. 3.1 for Motive 2.2/2.3, 4.1 for Motive 3.1). Exit status 1 if it does not decode.\n";

json vec(const Vec3f& v) { return json::array({v.x, v.y, v.z}); }
json quat(const Quatf& q) { return json::array({q.x, q.y, q.z, q.w}); }

json rigid_body(const RigidBody& b) {
  return json{{"id", b.id},
              {"position_m", vec(b.position_m)},
              {"orientation_xyzw", quat(b.orientation)},
              {"mean_error_m", b.mean_error_m},
              {"params", b.params},
              {"tracking_valid", b.tracking_valid()}};
}

json frame_json(const Frame& f) {
  json j;
  j["frame_number"] = f.frame_number;
  json ms = json::array();
  for (const auto& m : f.marker_sets) {
    json pts = json::array();
    for (const auto& p : m.markers) pts.push_back(vec(p));
    ms.push_back(json{{"name", m.name}, {"markers", pts}});
  }
  j["marker_sets"] = ms;
  json other = json::array();
  for (const auto& p : f.other_markers) other.push_back(vec(p));
  j["other_markers"] = other;
  json rbs = json::array();
  for (const auto& b : f.rigid_bodies) rbs.push_back(rigid_body(b));
  j["rigid_bodies"] = rbs;
  json sk = json::array();
  for (const auto& s : f.skeletons) {
    json bones = json::array();
    for (const auto& b : s.bones) bones.push_back(rigid_body(b));
    sk.push_back(json{{"id", s.id}, {"bones", bones}});
  }
  j["skeletons"] = sk;
  j["asset_count"] = f.asset_count;
  json lm = json::array();
  for (const auto& m : f.labeled_markers) {
    char id[16];
    std::snprintf(id, sizeof id, "0x%08x", static_cast<unsigned>(m.id));
    lm.push_back(json{{"id", m.id},
                      {"id_hex", id},
                      {"model_id", static_cast<uint32_t>(m.id) >> 16},
                      {"member_id", static_cast<uint32_t>(m.id) & 0xffff},
                      {"position_m", vec(m.position_m)},
                      {"size_m", m.size_m},
                      {"params", m.params},
                      {"occluded", m.occluded()},
                      {"residual_m", m.residual_m}});
  }
  j["labeled_markers"] = lm;
  j["force_plate_count"] = f.force_plate_count;
  j["device_count"] = f.device_count;
  j["timecode"] = f.timecode;
  j["timecode_subframe"] = f.timecode_subframe;
  j["timestamp_s"] = f.timestamp_s;
  j["mid_exposure_ticks"] = f.mid_exposure_ticks;
  j["data_received_ticks"] = f.data_received_ticks;
  j["transmit_ticks"] = f.transmit_ticks;
  j["has_precision_timestamp"] = f.has_precision_timestamp;
  j["precision_s"] = f.precision_s;
  j["precision_fraction"] = f.precision_fraction;
  j["params"] = f.params;
  j["recording"] = f.recording();
  j["models_changed"] = f.models_changed();
  j["has_eod"] = f.has_eod;
  return j;
}

json defs_json(const ModelDefinitions& d) {
  json j;
  j["dataset_count"] = d.dataset_count;
  json rbs = json::array();
  for (const auto& r : d.rigid_bodies) {
    json markers = json::array();
    for (const auto& m : r.markers) {
      markers.push_back(
          json{{"offset_m", vec(m.offset_m)}, {"active_label", m.active_label}, {"name", m.name}});
    }
    json rb{{"name", r.name},
            {"id", r.id},
            {"parent_id", r.parent_id},
            {"offset_m", vec(r.offset_m)},
            {"markers", markers}};
    if (r.has_rotation_offset) rb["rotation_offset_xyzw"] = quat(r.rotation_offset);
    rbs.push_back(rb);
  }
  j["rigid_bodies"] = rbs;
  json sets = json::array();
  for (const auto& s : d.marker_sets)
    sets.push_back(json{{"name", s.name}, {"marker_names", s.marker_names}});
  j["marker_sets"] = sets;
  j["skipped_types"] = d.skipped_types;
  j["incomplete"] = d.incomplete;
  return j;
}

std::string group_string(const std::array<uint8_t, 4>& g) {
  return std::to_string(g[0]) + "." + std::to_string(g[1]) + "." + std::to_string(g[2]) + "." +
         std::to_string(g[3]);
}

}  // namespace

int cmd_decode(int argc, char** argv) {
  Args a = parse_args(argc, argv, {"version"}, {"help"});
  if (a.has("help")) {
    std::printf("%s", kUsage);
    return 0;
  }
  if (!a.ok || a.positional.size() != 2 || a.positional[0] != "natnet") {
    std::fprintf(stderr, "steadyhand decode: %s\n%s",
                 a.ok ? "expected 'natnet FILE'" : a.error.c_str(), kUsage);
    return 2;
  }
  const std::string path = a.positional[1];
  Version version(4, 1, 0, 0);
  const bool has_version = a.has("version");
  if (has_version && !Version::parse(a.get("version", ""), version)) {
    std::fprintf(stderr, "steadyhand decode: --version needs X.Y (e.g. 4.1), got '%s'\n",
                 a.get("version", "").c_str());
    return 2;
  }
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    std::fprintf(stderr, "steadyhand decode: cannot open '%s'\n", path.c_str());
    return 1;
  }
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (bytes.size() >= 2) {
    uint16_t id = static_cast<uint16_t>(bytes[0] | (bytes[1] << 8));
    if (!has_version && (id == kFrameOfData || id == kModelDef)) {
      std::fprintf(stderr,
                   "steadyhand decode: %s depends on the server's NatNet version: pass "
                   "--version X.Y (the version in the server info, e.g. 4.1)\n",
                   message_name(id));
      return 2;
    }
  }
  Message m;
  ParseResult r = parse_message(bytes.data(), bytes.size(), version, m);
  json j;
  j["file"] = path;
  j["bytes"] = bytes.size();
  j["id"] = m.id;
  j["message"] = message_name(m.id);
  if (has_version) j["natnet_version"] = version.to_string();
  if (!r.ok) {
    j["error"] = r.error;
    j["error_offset"] = r.offset;
    std::printf("%s\n", j.dump(2).c_str());
    return 1;
  }
  j["payload_bytes"] = m.payload_size;
  switch (m.id) {
    case kServerInfo: {
      const ServerInfo& s = m.server_info;
      json si{{"app_name", s.app_name},
              {"app_version", s.app_version.to_string()},
              {"natnet_version", s.natnet_version.to_string()},
              {"has_connection_info", s.has_connection_info}};
      if (s.has_connection_info) {
        si["clock_hz"] = s.clock_hz;
        si["data_port"] = s.data_port;
        si["multicast"] = s.multicast;
        si["multicast_group"] = group_string(s.multicast_group);
      }
      j["server_info"] = si;
      break;
    }
    case kModelDef: j["model_definitions"] = defs_json(m.model_defs); break;
    case kFrameOfData: j["frame"] = frame_json(m.frame); break;
    case kResponse:
      if (m.response.is_raw4) {
        j["response"] = json{{"int32", m.response.as_int()}, {"float32", m.response.as_float()}};
      } else {
        j["response"] = json{{"text", m.response.text}};
      }
      break;
    case kEchoResponse:
      j["echo"] =
          json{{"request_stamp", m.echo.request_stamp}, {"server_ticks", m.echo.server_ticks}};
      break;
    case kMessageString:
    case kRequest: j["text"] = m.text; break;
    default: break;
  }
  std::printf("%s\n", j.dump(2).c_str());
  return 0;
}

}  // namespace steadyhand::cli
