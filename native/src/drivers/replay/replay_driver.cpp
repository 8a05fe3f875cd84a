#include "drivers/replay/replay_driver.hpp"

#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/clock.hpp"
#include "base/error.hpp"
#include "base/names.hpp"
#include "base/unit_quaternion.hpp"
#include "record/meta.hpp"
#include "record/reader.hpp"
#include "record/recording_index.hpp"

namespace steadyhand::replay {
namespace {

using nlohmann::json;

struct Options {
  std::string path;
  double speed = 1.0;    ///< 0 = as fast as possible
  bool stepped = false;  ///< speed=step: the consumer steps it (Driver::step)
  bool tracker_filter = false;
  int mode = -1;  ///< override of the recorded mode, -1 none
  bool calibration = true;
};

/// A recorded channel declaration (a CHANNEL record).
ChannelDesc channel_from_json(const json& j, const Options& o, uint32_t& id) {
  auto bad = [](const std::string& why) { throw Error(SH_ERROR_FORMAT, "channel record: " + why); };
  const record::ChannelIdentity c = record::channel_identity_from_json(j);
  id = c.id;
  ChannelDesc d;
  d.kind = c.kind;
  d.name = c.name;
  d.serial = c.serial;
  d.hand = c.hand;
  d.segment = c.segment;
  if (j.contains("marker_to_wrist_m")) {
    const json& m = j["marker_to_wrist_m"];
    if (!m.is_array() || m.size() != 3) bad("\"marker_to_wrist_m\" needs 3 numbers");
    for (size_t i = 0; i < 3; ++i) {
      if (!m[i].is_number()) bad("\"marker_to_wrist_m\" needs 3 numbers");
      d.marker_to_wrist_m[static_cast<int>(i)] = m[i].get<float>();
    }
  }
  if (o.calibration && j.contains("mounting_xyzw")) {
    const json& m = j["mounting_xyzw"];
    if (!m.is_array() || m.size() != 4) bad("\"mounting_xyzw\" needs 4 numbers");
    for (size_t i = 0; i < 4; ++i) {
      if (!m[i].is_number()) bad("\"mounting_xyzw\" needs 4 numbers");
      d.mounting_xyzw[i] = m[i].get<double>();
    }
    const double* q = d.mounting_xyzw;
    if (!is_unit_quaternion(Eigen::Quaterniond(q[3], q[0], q[1], q[2]))) {
      bad("\"mounting_xyzw\" is not a unit quaternion");
    }
    d.has_mounting = true;
  }
  if (d.kind == SH_CHANNEL_IMU && !o.tracker_filter) {
    d.filter_params =
        record::filter_params_from_json(j.contains("filter") ? j["filter"] : json::object());
    if (o.mode >= 0) d.filter_params.mode = static_cast<sh_filter_mode>(o.mode);
    d.has_filter_params = true;
  }
  return d;
}

json parse_json(const record::Record& r, const std::string& path) {
  json j = json::parse(r.payload.begin(), r.payload.end(), nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    throw Error(SH_ERROR_FORMAT, "recording '" + path + "': the " +
                                     record::record_type_name(r.type) + " record at byte " +
                                     std::to_string(r.offset) + " is not a JSON object");
  }
  return j;
}

class ReplayDriver final : public Driver {
 public:
  explicit ReplayDriver(const Options& o) : opt_(o) {
    // Validate the file now (SH_ERROR_IO / SH_ERROR_FORMAT at add_source) and read the
    // leading metadata up to the first sample.
    record::Reader r(opt_.path);
    record::Record rec;
    while (r.next(rec)) {
      if (rec.type == record::kImu || rec.type == record::kPosition) break;
      head_end_ = rec.offset;
      if (rec.type == record::kSession) {
        session_ = parse_json(rec, opt_.path);
      } else if (rec.type == record::kChannel) {
        json j = parse_json(rec, opt_.path);
        uint32_t id = 0;
        ChannelDesc d;
        try {
          d = channel_from_json(j, opt_, id);
        } catch (const Error& e) {
          throw Error(SH_ERROR_FORMAT, "recording '" + opt_.path + "', byte " +
                                           std::to_string(rec.offset) + ": " + e.what());
        }
        if (!head_index_.count(id)) {
          head_index_[id] = head_channels_.size();
          head_channels_.push_back({id, d});
        } else {
          head_channels_[head_index_[id]].second = d;  // a later update of the same channel
        }
      } else if (rec.type == record::kCalibration) {
        json j = parse_json(rec, opt_.path);
        if (j.contains("heading_alignment_rad") && j["heading_alignment_rad"].is_number()) {
          heading_ = j["heading_alignment_rad"].get<double>();
          has_heading_ = true;
        }
      }
    }
    if (session_.is_null()) {
      throw Error(SH_ERROR_FORMAT,
                  "recording '" + opt_.path + "' has no intact session record at its start");
    }
  }

  bool has_own_clock() const override { return true; }

  void declare(SourceContext& ctx) override {
    for (const auto& [id, d] : head_channels_) channel_[id] = ctx.add_channel(d);
    if (opt_.calibration && has_heading_) ctx.set_heading_alignment(heading_);
  }

  bool stepped() const override { return opt_.stepped; }

  void run(SourceContext& ctx) override {
    open(ctx);
    bool first = true;
    int64_t t0 = 0, wall0 = 0;
    while (!ctx.stop_requested()) {
      int64_t t = 0;
      Next n = next(ctx, t);
      if (n == Next::End) break;
      if (n != Next::Sample) continue;
      if (frame_open_ && pending_time_ns() != frame_time_ns_) close_frame(ctx);  // before waiting
      if (!pace(ctx, t, first, t0, wall0)) return;
      deliver(ctx);
    }
    close_frame(ctx);
    if (ctx.stop_requested()) return;
    finish(ctx);
  }

  uint32_t step(SourceContext& ctx, uint32_t max_samples) override {
    if (!opened_) open(ctx);
    uint32_t pushed = 0;
    while (pushed < max_samples && !ended_) {
      int64_t t = 0;
      Next n = next(ctx, t);
      if (n == Next::End) {
        finish(ctx);
        break;
      }
      if (n == Next::Sample) {
        deliver(ctx);
        ++pushed;
      }
    }
    close_frame(ctx);  // a step ends its frame: what it pushed is solved and readable
    return pushed;
  }

 private:
  enum class Next { Sample, Other, End };

  void open(SourceContext& ctx) {
    std::string lib =
        session_.contains("library_version") && session_["library_version"].is_string()
            ? session_["library_version"].get<std::string>()
            : "?";
    ctx.set_identity("replay of " + opt_.path, "recording format 1, recorded by steadyhand " + lib);
    reader_ = std::make_unique<record::Reader>(opt_.path);
    opened_ = true;
    ctx.set_state(SH_SOURCE_CONNECTED);
  }

  /// Reads the next record. A sample is decoded into pending_ (delivered by deliver(), after
  /// the pacing); other records take effect here. t: the sample's arrival time.
  Next next(SourceContext& ctx, int64_t& t) {
    record::Record rec;
    if (!reader_->next(rec)) return Next::End;
    report_issues(ctx, *reader_, issues_seen_);
    switch (rec.type) {
      case record::kImu: {
        record::ImuRecord s;
        bool ok = record::decode_imu(rec.payload.data(), rec.payload.size(), s);
        int ch = sample_channel(ctx, ok, s.channel, rec);
        if (ch < 0) return Next::Other;
        pending_ = Pending{true, ch, s.arrival_ns, s.sample, {}};
        t = s.arrival_ns;
        t_max_ = std::max({t_max_, s.arrival_ns, s.sample.time_ns});
        return Next::Sample;
      }
      case record::kPosition: {
        record::PositionRecord s;
        bool ok = record::decode_position(rec.payload.data(), rec.payload.size(), s);
        int ch = sample_channel(ctx, ok, s.channel, rec);
        if (ch < 0) return Next::Other;
        pending_ = Pending{false, ch, s.arrival_ns, {}, s.sample};
        t = s.arrival_ns;
        t_max_ = std::max({t_max_, s.arrival_ns, s.sample.time_ns});
        return Next::Sample;
      }
      case record::kChannel:
        close_frame(ctx);
        channel_record(ctx, rec);
        break;
      case record::kCalibration:
        close_frame(ctx);
        if (rec.offset > head_end_) calibration_record(ctx, rec);
        break;
      default: break;  // session, source, end, and types of later minor versions
    }
    return Next::Other;
  }

  int64_t pending_time_ns() const {
    return pending_.imu ? pending_.imu_sample.time_ns : pending_.position_sample.time_ns;
  }

  /// Frames as the live source had them: consecutive samples with one time stamp (the
  /// simulator pushes each instant's channels as a frame), so a replayed hand is solved at the
  /// same points as the live one.
  void close_frame(SourceContext& ctx) {
    if (!frame_open_) return;
    frame_open_ = false;
    ctx.end_frame();
  }

  void deliver(SourceContext& ctx) {
    if (frame_open_ && pending_time_ns() != frame_time_ns_) close_frame(ctx);
    if (!frame_open_) {
      ctx.begin_frame();
      frame_open_ = true;
      frame_time_ns_ = pending_time_ns();
    }
    ctx.set_source_time(pending_.arrival_ns);
    if (pending_.imu) {
      ctx.push_imu(pending_.channel, pending_.imu_sample);
    } else {
      ctx.push_position(pending_.channel, pending_.position_sample);
    }
    ctx.counters().packets.fetch_add(1, std::memory_order_relaxed);
  }

  void finish(SourceContext& ctx) {
    report_issues(ctx, *reader_, issues_seen_);
    if (t_max_ > 0) ctx.set_source_time(t_max_);
    ended_ = true;
    ctx.set_state(SH_SOURCE_FINISHED);
  }

  /// Waits until the sample's turn; false if stop was requested.
  bool pace(SourceContext& ctx, int64_t t, bool& first, int64_t& t0, int64_t& wall0) {
    if (opt_.speed <= 0) return true;
    if (first) {
      first = false;
      t0 = t;
      wall0 = monotonic_ns();
      return true;
    }
    int64_t due = wall0 + static_cast<int64_t>(static_cast<double>(t - t0) / opt_.speed);
    int64_t wait = due - monotonic_ns();
    if (wait > 0) return !ctx.wait_for_stop(std::chrono::nanoseconds(wait));
    return !ctx.stop_requested();
  }

  int sample_channel(SourceContext& ctx, bool decoded, uint32_t id, const record::Record& rec) {
    auto it = channel_.find(id);
    if (decoded && it != channel_.end()) return it->second;
    ctx.counters().malformed_packets.fetch_add(1, std::memory_order_relaxed);
    ctx.set_error(
        std::string(decoded ? "sample of an undeclared channel " + std::to_string(id)
                            : "malformed " + std::string(record::record_type_name(rec.type)) +
                                  " record") +
            " at byte " + std::to_string(rec.offset) + "; skipped",
        true);
    return -1;
  }

  void channel_record(SourceContext& ctx, const record::Record& rec) {
    try {
      json j = parse_json(rec, opt_.path);
      uint32_t id = 0;
      ChannelDesc d = channel_from_json(j, opt_, id);
      auto it = channel_.find(id);
      if (it == channel_.end()) {
        channel_[id] = ctx.add_channel(d);  // a channel that appeared during the recording
      } else if (!d.serial.empty() && d.serial != serials_[id]) {
        ctx.set_channel_serial(it->second, d.serial);
      }
      serials_[id] = d.serial;
    } catch (const Error& e) {
      ctx.counters().malformed_packets.fetch_add(1, std::memory_order_relaxed);
      ctx.set_error(e.what(), true);
    }
  }

  void calibration_record(SourceContext& ctx, const record::Record& rec) {
    if (!opt_.calibration) return;
    try {
      json j = parse_json(rec, opt_.path);
      if (j.contains("heading_alignment_rad") && j["heading_alignment_rad"].is_number()) {
        ctx.set_heading_alignment(j["heading_alignment_rad"].get<double>());
      }
      if (j.contains("mounting_xyzw") && j["mounting_xyzw"].is_object()) {
        for (const auto& [key, q] : j["mounting_xyzw"].items()) {
          auto it = channel_.find(static_cast<uint32_t>(std::strtoul(key.c_str(), nullptr, 10)));
          if (it == channel_.end() || !q.is_array() || q.size() != 4) continue;
          double v[4];
          bool ok = true;
          for (size_t i = 0; i < 4; ++i) {
            ok = ok && q[i].is_number();
            v[i] = ok ? q[i].get<double>() : 0.0;
          }
          if (ok) ctx.set_channel_mounting(it->second, v);
        }
      }
    } catch (const Error& e) {
      ctx.counters().malformed_packets.fetch_add(1, std::memory_order_relaxed);
      ctx.set_error(e.what(), true);
    }
  }

  void report_issues(SourceContext& ctx, const record::Reader& r, size_t& seen) {
    const auto& issues = r.issues();
    for (; seen < issues.size(); ++seen) {
      const record::ReadIssue& i = issues[seen];
      ctx.counters().checksum_errors.fetch_add(1, std::memory_order_relaxed);
      ctx.counters().resyncs.fetch_add(i.at_end ? 0 : 1, std::memory_order_relaxed);
      ctx.counters().dropped_bytes.fetch_add(i.length, std::memory_order_relaxed);
      ctx.set_error("recording '" + opt_.path + "': " + record::Reader::describe(i), true);
    }
  }

  Options opt_;
  json session_;
  uint64_t head_end_ = 0;
  std::vector<std::pair<uint32_t, ChannelDesc>> head_channels_;
  std::map<uint32_t, size_t> head_index_;
  std::map<uint32_t, int> channel_;  ///< recorded channel id -> this source's channel index
  std::map<uint32_t, std::string> serials_;
  double heading_ = 0;
  bool has_heading_ = false;
  // The stream (run() or step()).
  struct Pending {
    bool imu = true;
    int channel = -1;
    int64_t arrival_ns = 0;
    ImuSample imu_sample;
    PositionSample position_sample;
  };
  std::unique_ptr<record::Reader> reader_;
  bool opened_ = false, ended_ = false;
  bool frame_open_ = false;  ///< a frame begun (begin_frame) and not yet ended
  int64_t frame_time_ns_ = 0;
  size_t issues_seen_ = 0;
  int64_t t_max_ = 0;
  Pending pending_;
};

}  // namespace

std::unique_ptr<Driver> make_replay_driver(const Uri& uri) {
  Options o;
  o.path = uri.path;
  if (o.path.empty()) {
    throw_bad_uri(uri.text, "replay needs a file (replay:FILE)");
  }
  UriOptions q(uri);
  std::string speed = q.get_string("speed", "1");
  if (speed == "max") {
    o.speed = 0;
  } else if (speed == "step") {
    o.speed = 0;
    o.stepped = true;
  } else {
    char* end = nullptr;
    o.speed = std::strtod(speed.c_str(), &end);
    if (end == speed.c_str() || *end != '\0' || !std::isfinite(o.speed) || o.speed < 0.01 ||
        o.speed > 1000) {
      throw_bad_uri(uri.text, "speed must be 'max', 'step' or a number in [0.01, 1000]");
    }
  }
  o.tracker_filter = q.get_choice("filter", 0, {"recorded", "tracker"}) == 1;
  o.mode = q.has("mode") ? q.get_choice("mode", 1, {"off", "paper", "improved"}) : -1;
  o.calibration = q.get_choice("calibration", 0, {"recorded", "none"}) == 0;
  q.finish();
  if (o.tracker_filter && o.mode >= 0) {
    throw_bad_uri(uri.text,
                  "mode= changes the recorded parameters; with filter=tracker set the "
                  "tracker's (sh_tracker_set_filter_params)");
  }
  return std::make_unique<ReplayDriver>(o);
}

}  // namespace steadyhand::replay
