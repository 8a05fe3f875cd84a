#include "steadyhand_experiments/static_test.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include "raster.hpp"

namespace steadyhand::experiments {

namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

std::array<float, 4> to_array(const sh_quat& q) { return {q.x, q.y, q.z, q.w}; }

/// Angle between two orientations, degrees (0..180).
double angle_deg(const std::array<float, 4>& a, const std::array<float, 4>& b) {
  double dot = 0, na = 0, nb = 0;
  for (size_t i = 0; i < 4; ++i) {
    dot += static_cast<double>(a[i]) * static_cast<double>(b[i]);
    na += static_cast<double>(a[i]) * static_cast<double>(a[i]);
    nb += static_cast<double>(b[i]) * static_cast<double>(b[i]);
  }
  if (na <= 0 || nb <= 0) return std::numeric_limits<double>::quiet_NaN();
  double c = std::min(1.0, std::fabs(dot) / std::sqrt(na * nb));
  return 2.0 * std::acos(c) * kRadToDeg;
}

std::vector<sh_channel_info> imu_channels(const sh_tracker* t) {
  uint32_t n = 0;
  std::vector<sh_channel_info> all(SH_MAX_CHANNELS);
  for (auto& c : all) c.struct_size = sizeof(sh_channel_info);
  if (SH_FAILED(
          sh_tracker_enumerate_channels(t, static_cast<uint32_t>(all.size()), &n, all.data()))) {
    return {};
  }
  all.resize(std::min<size_t>(n, all.size()));
  std::vector<sh_channel_info> out;
  for (const auto& c : all) {
    if (c.kind == SH_CHANNEL_IMU) out.push_back(c);
  }
  return out;
}

sh_filter_mode mode_of(const std::string& name) {
  for (sh_filter_mode m : {SH_FILTER_MODE_OFF, SH_FILTER_MODE_PAPER, SH_FILTER_MODE_IMPROVED}) {
    if (name == mode_name(m)) return m;
  }
  return SH_FILTER_MODE_OFF;
}

}  // namespace

const char* mode_name(sh_filter_mode m) {
  switch (m) {
    case SH_FILTER_MODE_OFF: return "OFF";
    case SH_FILTER_MODE_PAPER: return "PAPER";
    case SH_FILTER_MODE_IMPROVED: return "IMPROVED";
    default: return "?";
  }
}

bool uri_is_reproducible(const std::string& uri) {
  auto starts = [&](const char* p) {
    size_t n = std::char_traits<char>::length(p);
    if (uri.size() < n) return false;
    for (size_t i = 0; i < n; ++i) {
      if (std::tolower(static_cast<unsigned char>(uri[i])) != p[i]) return false;
    }
    return true;
  };
  return starts("sim:") || starts("replay:");
}

StaticTest::StaticTest(const sh_tracker* primary, sh_filter_mode primary_mode,
                       const sh_tracker* second, sh_filter_mode second_mode,
                       const StaticTestOptions& options)
    : primary_(primary),
      second_(second),
      primary_mode_(primary_mode),
      second_mode_(second_mode),
      options_(options) {
  if (!(options_.record_period_s > 0)) options_.record_period_s = 1.0;
  if (!(options_.settle_s >= 0)) options_.settle_s = 0;
  discover();
}

int StaticTest::find(const std::string& segment, sh_filter_mode mode) const {
  for (size_t i = 0; i < series_.size(); ++i) {
    if (series_[i].segment == segment && series_[i].mode == mode) return static_cast<int>(i);
  }
  return -1;
}

void StaticTest::discover() {
  const sh_tracker* trackers[2] = {primary_, second_};
  for (int k = 0; k < 2; ++k) {
    if (!trackers[k]) continue;
    std::vector<sh_channel_info> imus = imu_channels(trackers[k]);
    if (imus.size() == known_channels_[k]) continue;
    for (size_t i = known_channels_[k]; i < imus.size(); ++i) {
      const sh_channel_info& c = imus[i];
      const char* seg = c.segment != SH_SEGMENT_NONE ? sh_segment_name(c.segment) : nullptr;
      std::string name = seg ? seg : c.name;
      Tracked tr{};
      tr.tracker = trackers[k];
      tr.channel = c.id;
      tr.series_mode[0] = tr.series_mode[1] = -1;
      auto add_series = [&](sh_filter_mode mode) {
        int idx = find(name, mode);
        if (idx >= 0) {  // two channels on one segment: keep them apart
          name += " (" + std::string(c.name) + ")";
        }
        StaticSeries s;
        s.segment = name;
        s.mode = mode;
        series_.push_back(s);
        return static_cast<int>(series_.size() - 1);
      };
      if (k == 0) {
        tr.series_mode[1] = add_series(SH_FILTER_MODE_OFF);
        tr.series_mode[0] = add_series(primary_mode_);
      } else {
        tr.series_mode[0] = add_series(second_mode_);
      }
      tracked_.push_back(tr);
      bool known = false;
      for (const auto& s : sources_)
        known = known || (s.first == trackers[k] && s.second == c.source);
      if (!known) sources_.emplace_back(trackers[k], c.source);
    }
    known_channels_[k] = static_cast<uint32_t>(imus.size());
  }
  // Keep the series in a stable order: segment by segment, OFF first.
  // (Indices in tracked_ refer to series_, so sorting is left to the consumers.)
}

bool StaticTest::poll() {
  if (done_) return false;
  ++polls_;
  if (tracked_.empty() || polls_ % 256 == 0) discover();
  for (Tracked& tr : tracked_) {
    sh_channel_state st{};
    st.struct_size = sizeof(st);
    if (SH_FAILED(sh_tracker_get_channel_state(tr.tracker, tr.channel, &st))) continue;
    if (!(st.flags & SH_CHANNEL_VALID)) continue;
    int k = tr.tracker == primary_ ? 0 : 1;
    if (!have_t0_[k]) {
      t0_ns_[k] = st.timestamp_ns;
      have_t0_[k] = true;
    }
    if (!tr.started) {
      tr.started = true;
      tr.first_ns = st.timestamp_ns;
      tr.next_t = static_cast<double>(st.timestamp_ns - tr.first_ns) * 1e-9 + options_.settle_s;
    }
    double since_first = static_cast<double>(st.timestamp_ns - tr.first_ns) * 1e-9;
    double t = static_cast<double>(st.timestamp_ns - t0_ns_[k]) * 1e-9;
    elapsed_k_[k] = std::max(elapsed_k_[k], t);
    tr.last_t = t;
    if (k == 0) elapsed_s_ = elapsed_k_[0];
    if (since_first + 1e-9 < tr.next_t || t > options_.duration_s + 1e-6) continue;
    tr.next_t = (std::floor(since_first / options_.record_period_s + 1e-9) + 1.0) *
                options_.record_period_s;
    bool truth = (st.flags & SH_CHANNEL_HAS_TRUTH) != 0;
    for (int m = 0; m < 2; ++m) {
      int idx = tr.series_mode[m];
      if (idx < 0) continue;
      std::array<float, 4> q = to_array(m == 0 ? st.orientation : st.orientation_uncorrected);
      if (!tr.have_ref[m]) {
        tr.ref[m] = q;
        tr.have_ref[m] = true;
      }
      StaticSeries& s = series_[static_cast<size_t>(idx)];
      s.t_s.push_back(t);
      s.q.push_back(q);
      s.drift_deg.push_back(angle_deg(q, tr.ref[m]));
      s.error_deg.push_back(truth ? angle_deg(q, to_array(st.orientation_truth))
                                  : std::numeric_limits<double>::quiet_NaN());
    }
  }
  // Done when each tracker has run the duration and each of its channels has too: channels
  // arrive one after another (a stepped replay gives one sample per poll), so the first to
  // reach the end must not end the test for the others. A channel more than a second behind
  // its tracker (stalled) does not hold the test.
  auto tracker_done = [&](int k) {
    if (!have_t0_[k] || elapsed_k_[k] < options_.duration_s) return false;
    for (const Tracked& tr : tracked_) {
      if ((tr.tracker == primary_ ? 0 : 1) != k || !tr.started) continue;
      if (tr.last_t + 1e-6 < options_.duration_s && tr.last_t + 1.0 > elapsed_k_[k]) return false;
    }
    return true;
  };
  if (tracker_done(0) && (!second_ || tracker_done(1))) done_ = true;
  if (!sources_.empty()) {
    bool all_over = true;
    for (const auto& [tracker, id] : sources_) {
      sh_source_status ss{};
      ss.struct_size = sizeof(ss);
      if (SH_FAILED(sh_tracker_get_source_status(tracker, id, &ss))) continue;
      if (ss.state != SH_SOURCE_FINISHED && ss.state != SH_SOURCE_FAILED) all_over = false;
    }
    if (all_over) {
      // One last read: the final samples are in the store now.
      if (!finishing_) {
        finishing_ = true;
        return true;
      }
      done_ = true;
    }
  }
  return !done_;
}

bool StaticTest::write_csv(const std::string& path, std::string* error) const {
  std::ofstream f(path);
  if (!f) {
    if (error) *error = "cannot write '" + path + "'";
    return false;
  }
  f << "t_s,segment,mode,qx,qy,qz,qw,drift_deg,error_deg\n";
  // Rows in time order across series.
  struct Row {
    double t;
    size_t s, i;
  };
  std::vector<Row> rows;
  for (size_t s = 0; s < series_.size(); ++s) {
    for (size_t i = 0; i < series_[s].t_s.size(); ++i) rows.push_back({series_[s].t_s[i], s, i});
  }
  std::stable_sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.t < b.t; });
  char buf[256];
  for (const Row& r : rows) {
    const StaticSeries& s = series_[r.s];
    const auto& q = s.q[r.i];
    std::snprintf(buf, sizeof buf, "%.3f,%s,%s,%.6f,%.6f,%.6f,%.6f,%.4f,", r.t, s.segment.c_str(),
                  mode_name(s.mode), static_cast<double>(q[0]), static_cast<double>(q[1]),
                  static_cast<double>(q[2]), static_cast<double>(q[3]), s.drift_deg[r.i]);
    f << buf;
    if (std::isfinite(s.error_deg[r.i])) {
      std::snprintf(buf, sizeof buf, "%.4f", s.error_deg[r.i]);
      f << buf;
    }
    f << "\n";
  }
  f.flush();
  if (!f) {
    if (error) *error = "error writing '" + path + "'";
    return false;
  }
  return true;
}

StaticPlotInput StaticTest::plot_input(int width, int height) const {
  // Segments in first-seen order, modes OFF, PAPER, IMPROVED.
  std::vector<sh_filter_mode> modes;
  StaticPlotInput in;
  in.width = width;
  in.height = height;
  for (const auto& s : series_) {
    if (std::find(in.segments.begin(), in.segments.end(), s.segment) == in.segments.end())
      in.segments.push_back(s.segment);
    if (std::find(modes.begin(), modes.end(), s.mode) == modes.end()) modes.push_back(s.mode);
  }
  std::sort(modes.begin(), modes.end());
  for (sh_filter_mode m : modes) in.modes.emplace_back(mode_name(m));
  for (const auto& seg : in.segments) {
    for (sh_filter_mode m : modes) {
      int idx = find(seg, m);
      bool have = idx >= 0 && !series_[static_cast<size_t>(idx)].drift_deg.empty();
      in.drift_deg.push_back(have ? series_[static_cast<size_t>(idx)].drift_deg.back()
                                  : std::numeric_limits<double>::quiet_NaN());
    }
  }
  in.duration_s = options_.duration_s;
  for (const auto& s : series_) {
    if (!s.t_s.empty()) in.duration_s = std::max(in.duration_s, s.t_s.back());
  }
  if (!(in.duration_s > 0)) in.duration_s = 1;
  return in;
}

bool StaticTest::write_png(const std::string& path, int width, int height,
                           std::string* error) const {
  const StaticPlotInput in = plot_input(width, height);
  if (in.segments.empty()) {
    if (error) *error = "no IMU data was recorded, nothing to plot";
    return false;
  }
  const Rgb white{255, 255, 255}, black{0, 0, 0}, grey{200, 200, 200}, dark{90, 90, 90};
  const Rgb comp[4] = {{214, 39, 40}, {44, 160, 44}, {31, 119, 180}, {30, 30, 30}};
  Raster img(width, height, white);
  for (const PlotBox& b : layout_static_plot(in)) {
    switch (b.part) {
      case PlotPart::LegendSwatch:
        img.fill_rect(b.x, b.y, b.x + b.w, b.y + b.h, comp[b.index]);
        break;
      case PlotPart::YAxisLabel: img.text_vertical(b.x, b.y, b.text, black, b.scale); break;
      case PlotPart::PlotArea: {
        const int x0 = b.x, y0 = b.y, x1 = b.x + b.w - 1, y1 = b.y + b.h - 1;
        auto ymap = [&](double v) { return plot_value_y(v, b.y, b.h); };
        auto xmap = [&](double t) { return x0 + t / in.duration_s * (x1 - x0); };
        for (double g : {-1.0, -0.5, 0.0, 0.5, 1.0}) {
          int y = static_cast<int>(std::lround(ymap(g)));
          img.fill_rect(x0, y, x1 + 1, y + 1, g == 0.0 ? dark : grey);
        }
        img.rect(x0, y0, x1 + 1, y1 + 1, black);
        int idx = find(in.segments[static_cast<size_t>(b.row)],
                       mode_of(in.modes[static_cast<size_t>(b.col)]));
        if (idx < 0) break;
        const StaticSeries& s = series_[static_cast<size_t>(idx)];
        for (int k = 0; k < 4; ++k) {
          for (size_t i = 1; i < s.t_s.size(); ++i) {
            img.line(xmap(s.t_s[i - 1]), ymap(s.q[i - 1][static_cast<size_t>(k)]), xmap(s.t_s[i]),
                     ymap(s.q[i][static_cast<size_t>(k)]), comp[k], 2);
          }
        }
        break;
      }
      case PlotPart::XTick: {
        // A short mark under the axis at the labelled time.
        int x = b.x + b.w / 2, axis = b.y - kPlotGlyphUnits * b.scale / 2 - 4;
        img.fill_rect(x, axis, x + 1, axis + 4, black);
        img.text(b.x, b.y, b.text, black, b.scale);
        break;
      }
      default: img.text(b.x, b.y, b.text, black, b.scale); break;
    }
  }
  if (!img.write_png(path)) {
    if (error) *error = "cannot write '" + path + "'";
    return false;
  }
  return true;
}

std::string StaticTest::summary() const {
  std::string out;
  char buf[256];
  for (const auto& s : series_) {
    if (s.t_s.empty()) {
      std::snprintf(buf, sizeof buf, "%-20s %-8s no data\n", s.segment.c_str(), mode_name(s.mode));
    } else if (std::isfinite(s.error_deg.back())) {
      std::snprintf(buf, sizeof buf,
                    "%-20s %-8s drift %8.3f deg after %6.1f s, error to truth %8.3f deg\n",
                    s.segment.c_str(), mode_name(s.mode), s.drift_deg.back(), s.t_s.back(),
                    s.error_deg.back());
    } else {
      std::snprintf(buf, sizeof buf, "%-20s %-8s drift %8.3f deg after %6.1f s\n",
                    s.segment.c_str(), mode_name(s.mode), s.drift_deg.back(), s.t_s.back());
    }
    out += buf;
  }
  return out;
}

StaticTestSession::~StaticTestSession() {
  test_.reset();
  for (auto*& t : trackers_) {
    sh_tracker_destroy(t);
    t = nullptr;
  }
}

bool StaticTestSession::open(const std::vector<std::string>& uris, bool with_improved,
                             const StaticTestOptions& options, std::string* error) {
  if (uris.empty()) {
    if (error) *error = "no source URI given";
    return false;
  }
  bool reproducible = true;
  for (const auto& u : uris) reproducible = reproducible && uri_is_reproducible(u);
  int count = with_improved && reproducible ? 2 : 1;
  const sh_filter_mode modes[2] = {SH_FILTER_MODE_PAPER, SH_FILTER_MODE_IMPROVED};
  for (int k = 0; k < count; ++k) {
    sh_tracker_desc desc;
    sh_tracker_desc_init(&desc);
    desc.filter_mode = modes[k];
    sh_result r = sh_tracker_create(&desc, &trackers_[k]);
    if (SH_FAILED(r)) {
      if (error) *error = std::string("cannot create a tracker: ") + sh_get_last_error_message();
      return false;
    }
    for (const auto& u : uris) {
      sh_source_id id = SH_INVALID_ID;
      r = sh_tracker_add_source(trackers_[k], u.c_str(), &id);
      if (SH_SUCCEEDED(r)) stepped_.emplace_back(trackers_[k], id);  // probed after start
      if (SH_FAILED(r)) {
        if (error)
          *error =
              "source '" + u + "': " + sh_result_string(r) + ": " + sh_get_last_error_message();
        return false;
      }
    }
  }
  for (int k = 0; k < count; ++k) {
    sh_result r = sh_tracker_start(trackers_[k]);
    if (SH_FAILED(r)) {
      if (error) *error = std::string("cannot start: ") + sh_get_last_error_message();
      return false;
    }
  }
  // Keep the stepped sources: stepping by 0 samples succeeds only on them.
  std::vector<std::pair<sh_tracker*, sh_source_id>> stepped;
  for (const auto& [t, id] : stepped_) {
    uint32_t n = 0;
    if (sh_tracker_step_source(t, id, 0, &n) == SH_OK) stepped.emplace_back(t, id);
  }
  stepped_ = stepped;
  test_ = std::make_unique<StaticTest>(trackers_[0], SH_FILTER_MODE_PAPER, trackers_[1],
                                       SH_FILTER_MODE_IMPROVED, options);
  return true;
}

bool StaticTestSession::step() {
  bool any = false;
  for (const auto& [t, id] : stepped_) {
    uint32_t n = 0;
    if (SH_SUCCEEDED(sh_tracker_step_source(t, id, 1, &n)) && n > 0) any = true;
  }
  return any;
}

}  // namespace steadyhand::experiments
