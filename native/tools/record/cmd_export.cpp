// `steadyhand export FILE --csv DIR`: a recording as plain CSV files (columns:
// docs/recording.md). Damaged parts of the file are reported with their byte offset.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "base/error.hpp"
#include "base/os_file.hpp"
#include "cli_args.hpp"
#include "commands.hpp"
#include "record/reader.hpp"

namespace steadyhand::cli {
namespace {
const char* kUsage =
    "usage: steadyhand export FILE --csv DIR\n"
    "  Writes DIR/imu.csv, DIR/position.csv, DIR/channels.csv, DIR/calibration.csv and\n"
    "  DIR/session.json from a recording (DIR is created if needed; files are replaced).\n"
    "  Damaged records are skipped and reported on stderr with their byte offset.\n";

struct Csv {
  std::FILE* f = nullptr;
  std::string path;
  ~Csv() {
    if (f) std::fclose(f);
  }
  bool open(const std::string& dir, const char* name, const char* header) {
    path = dir + "/" + name;
    f = std::fopen(path.c_str(), "w");
    if (!f) return false;
    std::fputs(header, f);
    return true;
  }
};

std::string csv_text(const std::string& s) {
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}
std::string json_text(const nlohmann::json& j, const char* key) {
  if (!j.contains(key) || j[key].is_null()) return "";
  return j[key].is_string() ? j[key].get<std::string>() : j[key].dump();
}
void put3(std::FILE* f, const Eigen::Vector3f& v) {
  std::fprintf(f, ",%.9g,%.9g,%.9g", static_cast<double>(v.x()), static_cast<double>(v.y()),
               static_cast<double>(v.z()));
}
void put4(std::FILE* f, const Eigen::Quaternionf& q) {
  std::fprintf(f, ",%.9g,%.9g,%.9g,%.9g", static_cast<double>(q.x()), static_cast<double>(q.y()),
               static_cast<double>(q.z()), static_cast<double>(q.w()));
}
}  // namespace

int cmd_export(int argc, char** argv) {
  Args a = parse_args(argc, argv, {"csv"}, {"help"});
  if (a.has("help")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  std::string dir = a.get("csv", "");
  if (!a.ok || a.positional.size() != 1 || dir.empty()) {
    std::fprintf(stderr, "%s%s%s", a.ok ? "" : a.error.c_str(), a.ok ? "" : "\n", kUsage);
    return 2;
  }
  const std::string& file = a.positional[0];
  try {
    record::Reader reader(file);
    if (!os::make_directory(dir)) {
      std::fprintf(stderr, "steadyhand: cannot create directory '%s': %s\n", dir.c_str(),
                   std::strerror(errno));
      return 1;
    }
    Csv imu, pos, chan, cal;
    bool ok =
        imu.open(
            dir, "imu.csv",
            "channel,time_ns,arrival_ns,device_time_ns,gyro_x_rad_s,gyro_y_rad_s,gyro_z_rad_s,"
            "accel_x_m_s2,accel_y_m_s2,accel_z_m_s2,has_mag,mag_x_uT,mag_y_uT,mag_z_uT,has_truth,"
            "truth_qx,truth_qy,truth_qz,truth_qw\n") &&
        pos.open(dir, "position.csv",
                 "channel,time_ns,arrival_ns,device_time_ns,tracked,x_m,y_m,z_m,has_orientation,qx,"
                 "qy,qz,qw,"
                 "has_truth,truth_x_m,truth_y_m,truth_z_m\n") &&
        chan.open(dir, "channels.csv", "record_offset,id,source,kind,name,serial,hand,segment\n") &&
        cal.open(dir, "calibration.csv",
                 "record_offset,channel,qx,qy,qz,qw,heading_alignment_rad\n");
    if (!ok) {
      std::fprintf(stderr, "steadyhand: cannot write into '%s': %s\n", dir.c_str(),
                   std::strerror(errno));
      return 1;
    }
    std::map<uint16_t, uint64_t> counts;
    nlohmann::json session = nlohmann::json::object();
    nlohmann::json sources = nlohmann::json::array();
    record::Record rec;
    while (reader.next(rec)) {
      ++counts[rec.type];
      if (rec.type == record::kImu) {
        record::ImuRecord r;
        if (!record::decode_imu(rec.payload.data(), rec.payload.size(), r)) continue;
        const ImuSample& s = r.sample;
        std::fprintf(imu.f, "%u,%lld,%lld,%lld", r.channel, static_cast<long long>(s.time_ns),
                     static_cast<long long>(r.arrival_ns),
                     static_cast<long long>(s.device_time_ns));
        put3(imu.f, s.gyro_rad_s);
        put3(imu.f, s.accel_m_s2);
        std::fprintf(imu.f, ",%d", s.has_mag ? 1 : 0);
        put3(imu.f, s.mag_uT);
        std::fprintf(imu.f, ",%d", s.has_truth ? 1 : 0);
        if (s.has_truth)
          put4(imu.f, s.truth);
        else
          std::fputs(",,,,", imu.f);
        std::fputc('\n', imu.f);
      } else if (rec.type == record::kPosition) {
        record::PositionRecord r;
        if (!record::decode_position(rec.payload.data(), rec.payload.size(), r)) continue;
        const PositionSample& s = r.sample;
        std::fprintf(pos.f, "%u,%lld,%lld,%lld,%d", r.channel, static_cast<long long>(s.time_ns),
                     static_cast<long long>(r.arrival_ns), static_cast<long long>(s.device_time_ns),
                     s.tracked ? 1 : 0);
        put3(pos.f, s.position_m);
        std::fprintf(pos.f, ",%d", s.has_orientation ? 1 : 0);
        put4(pos.f, s.orientation);
        std::fprintf(pos.f, ",%d", s.has_truth ? 1 : 0);
        if (s.has_truth)
          put3(pos.f, s.position_truth_m);
        else
          std::fputs(",,,", pos.f);
        std::fputc('\n', pos.f);
      } else {
        nlohmann::json j =
            nlohmann::json::parse(rec.payload.begin(), rec.payload.end(), nullptr, false);
        if (j.is_discarded() || !j.is_object()) continue;
        if (rec.type == record::kSession) session = j;
        if (rec.type == record::kSource) sources.push_back(j);
        if (rec.type == record::kChannel) {
          std::fprintf(chan.f, "%llu,%s,%s,%s,%s,%s,%s,%s\n",
                       static_cast<unsigned long long>(rec.offset), json_text(j, "id").c_str(),
                       json_text(j, "source").c_str(), json_text(j, "kind").c_str(),
                       csv_text(json_text(j, "name")).c_str(),
                       csv_text(json_text(j, "serial")).c_str(), json_text(j, "hand").c_str(),
                       json_text(j, "segment").c_str());
        }
        if (rec.type == record::kCalibration && j.contains("mounting_xyzw") &&
            j["mounting_xyzw"].is_object()) {
          std::string heading = json_text(j, "heading_alignment_rad");
          for (const auto& [id, q] : j["mounting_xyzw"].items()) {
            if (!q.is_array() || q.size() != 4) continue;
            std::fprintf(cal.f, "%llu,%s,%s,%s,%s,%s,%s\n",
                         static_cast<unsigned long long>(rec.offset), id.c_str(),
                         q[0].dump().c_str(), q[1].dump().c_str(), q[2].dump().c_str(),
                         q[3].dump().c_str(), heading.c_str());
          }
        }
      }
    }
    session["sources"] = sources;
    std::FILE* sj = std::fopen((dir + "/session.json").c_str(), "w");
    if (sj) {
      std::fprintf(sj, "%s\n", session.dump(2).c_str());
      std::fclose(sj);
    }
    for (const auto& issue : reader.issues()) {
      std::fprintf(stderr, "steadyhand: %s: %s\n", file.c_str(),
                   record::Reader::describe(issue).c_str());
    }
    std::printf(
        "%s: format %u, %llu IMU samples, %llu optical frames, %llu channel records, %zu damaged "
        "region(s) -> %s\n",
        file.c_str(), reader.version(), static_cast<unsigned long long>(counts[record::kImu]),
        static_cast<unsigned long long>(counts[record::kPosition]),
        static_cast<unsigned long long>(counts[record::kChannel]), reader.issues().size(),
        dir.c_str());
    return 0;
  } catch (const Error& e) {
    std::fprintf(stderr, "steadyhand: %s\n", e.what());
    return 1;
  }
}

}  // namespace steadyhand::cli
