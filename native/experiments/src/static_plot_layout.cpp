#include "steadyhand_experiments/static_plot_layout.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "raster.hpp"

namespace steadyhand::experiments {

namespace {

constexpr int kMargin = 8;    // image edge to anything
constexpr int kGap = 6;       // between neighbouring items
constexpr int kMinPlot = 12;  // a plot area smaller than this (either way) is left out

const char* const kComponentNames[4] = {"qx", "qy", "qz", "qw"};

int text_h(int scale) { return kPlotGlyphUnits * scale; }

/// `text` shortened with ".." until it fits `max_w` at `scale` ("" if not even ".." fits).
std::string shorten(const std::string& text, int max_w, int scale) {
  if (plot_text_width(text, scale) <= max_w) return text;
  for (size_t n = text.size(); n-- > 0;) {
    std::string s = text.substr(0, n) + "..";
    if (plot_text_width(s, scale) <= max_w) return s;
  }
  return "";
}

/// The first (text, scale) of `candidates` that fits `max_w`, else the last text shortened at
/// scale 1.
std::string fit_one_line(const std::vector<std::pair<std::string, int>>& candidates, int max_w,
                         int* scale) {
  for (const auto& [text, s] : candidates) {
    if (plot_text_width(text, s) <= max_w) {
      *scale = s;
      return text;
    }
  }
  *scale = 1;
  return shorten(candidates.back().first, max_w, 1);
}

PlotBox text_box(PlotPart part, int x, int y, const std::string& text, int scale) {
  PlotBox b;
  b.part = part;
  b.x = x;
  b.y = y;
  b.w = plot_text_width(text, scale);
  b.h = text_h(scale);
  b.text = text;
  b.scale = scale;
  return b;
}

std::string tick_text(double v, double step) {
  char b[32];
  if (step >= 1)
    std::snprintf(b, sizeof b, "%.0f", v);
  else if (step >= 0.1)
    std::snprintf(b, sizeof b, "%.1f", v);
  else
    std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

/// A 1-2-5 step giving at most `max_ticks` ticks from 0 to `t_max`.
double nice_step(double t_max, int max_ticks) {
  double raw = t_max / std::max(1, max_ticks - 1);
  double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw - 1e-12) return m * p;
  }
  return 10 * p;
}

/// Cell title lines for a title band `lines` high at `scale`, or empty if it does not fit.
std::vector<std::string> title_lines(const std::string& segment, const std::string& mode,
                                     const std::string& drift, int max_w, int scale, int lines) {
  std::string one = segment + " " + mode + (drift.empty() ? "" : "  " + drift);
  if (plot_text_width(one, scale) <= max_w) return {one};
  if (lines < 2) return {};
  std::string second = mode + (drift.empty() ? "" : "  " + drift);
  if (plot_text_width(segment, scale) <= max_w && plot_text_width(second, scale) <= max_w)
    return {segment, second};
  return {};
}

}  // namespace

int plot_text_width(const std::string& text, int scale) { return Raster::text_width(text, scale); }

std::vector<PlotBox> layout_static_plot(const StaticPlotInput& in) {
  std::vector<PlotBox> out;
  const int W = std::max(1, in.width), H = std::max(1, in.height);
  const int rows = static_cast<int>(in.segments.size()), cols = static_cast<int>(in.modes.size());
  const int inner_w = W - 2 * kMargin;
  if (inner_w <= 0 || H - 2 * kMargin <= 0) return out;

  // Scale of the body text: 2 unless the image is small.
  const int s = (cols > 0 && W / cols >= 220 && H >= 300) ? 2 : 1;
  const int th = text_h(s);

  // Heading: the whole sentence if it fits, in the body's size or smaller, else shorter ones.
  const std::string full =
      "steadyhand static test: quaternion components, correction off vs on (cf. paper Figs. "
      "11/12)";
  const std::string medium = "static test: quaternion components, correction off vs on";
  int hs = 2;
  std::string heading = fit_one_line(
      {{full, s}, {medium, s}, {full, 1}, {medium, 1}, {"static test", 1}}, inner_w, &hs);
  int y = kMargin;
  if (!heading.empty()) {
    out.push_back(text_box(PlotPart::Heading, kMargin, y, heading, hs));
    y += text_h(hs) + kGap;
  }

  // Legend: its own row under the heading.
  {
    int ls = s, sw = 9 * ls;  // swatch width
    int x = kMargin;
    int row_h = text_h(ls);
    for (int c = 0; c < 4; ++c) {
      int tw = plot_text_width(kComponentNames[c], ls);
      if (x + sw + 4 + tw > W - kMargin) break;
      PlotBox swatch;
      swatch.part = PlotPart::LegendSwatch;
      swatch.x = x;
      swatch.y = y + row_h / 2 - ls;
      swatch.w = sw;
      swatch.h = 2 * ls;
      swatch.index = c;
      out.push_back(swatch);
      PlotBox t = text_box(PlotPart::LegendText, x + sw + 4, y, kComponentNames[c], ls);
      t.index = c;
      out.push_back(t);
      x += sw + 4 + tw + 3 * kGap;
    }
    y += row_h + 2 * kGap;
  }
  if (rows == 0 || cols == 0) return out;

  // Columns: the vertical axis label, then per cell its tick labels and plot area.
  const std::string y_label_full = "quaternion component";
  const int y_label_w = th;
  const int grid_x = kMargin + y_label_w + kGap;
  const int cell_w = (W - kMargin - grid_x) / cols;
  const int ytick_w = plot_text_width("-0.5", s);

  // Time axis ticks: their count follows the plot width.
  const double t_max = in.duration_s > 0 ? in.duration_s : 1.0;
  const int right_pad = plot_text_width(tick_text(t_max, t_max >= 5 ? 1 : 0.1), s) / 2 + 2;
  const int plot_w = cell_w - ytick_w - kGap - right_pad - kGap;

  // Rows: title band, plot area; below the last row the time ticks and the time label.
  const int bottom = (th / 2 + 4) + th + kGap + th + kMargin;  // tick labels, "time (s)"
  const int grid_top = y, grid_h = H - bottom - grid_top;
  const int row_h = rows > 0 ? grid_h / rows : 0;

  // Title band: the largest title scale, then one or two lines, such that every title fits.
  const int title_w = cell_w - ytick_w - kGap - kGap;
  int ts = 0, tlines = 0;
  std::vector<std::string> drift(static_cast<size_t>(rows * cols));
  for (size_t i = 0; i < drift.size(); ++i) {
    if (i < in.drift_deg.size() && std::isfinite(in.drift_deg[i])) {
      char b[48];
      std::snprintf(b, sizeof b, "drift %.1f deg", in.drift_deg[i]);
      drift[i] = b;
    }
  }
  for (int scale : {s, 1}) {
    for (int lines : {1, 2}) {
      if (ts) break;
      // The plot must keep at least half the row.
      if (lines * (text_h(scale) + 3) > row_h / 2) continue;
      bool all = true;
      for (int r = 0; r < rows && all; ++r) {
        for (int c = 0; c < cols && all; ++c) {
          all = !title_lines(in.segments[static_cast<size_t>(r)], in.modes[static_cast<size_t>(c)],
                             drift[static_cast<size_t>(r * cols + c)], title_w, scale, lines)
                     .empty();
        }
      }
      if (all) {
        ts = scale;
        tlines = lines;
      }
    }
    if (ts) break;
  }
  if (!ts && 2 * (text_h(1) + 3) <= row_h / 2) {  // shortened, two lines at scale 1
    ts = 1;
    tlines = 2;
  }
  const int band_h = ts ? tlines * (text_h(ts) + 3) : 0;
  const int plot_h = row_h - band_h - kGap - (th / 2 + kGap);

  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const int cx = grid_x + c * cell_w, cy = grid_top + r * row_h;
      const int px = cx + ytick_w + kGap, py = cy + band_h + kGap;
      // Title.
      if (ts) {
        const std::string& seg = in.segments[static_cast<size_t>(r)];
        const std::string& mode = in.modes[static_cast<size_t>(c)];
        const std::string& d = drift[static_cast<size_t>(r * cols + c)];
        std::vector<std::string> lines = title_lines(seg, mode, d, title_w, ts, tlines);
        if (lines.empty()) {
          lines = {shorten(seg, title_w, ts),
                   shorten(mode + (d.empty() ? "" : "  " + d), title_w, ts)};
        }
        for (size_t i = 0; i < lines.size(); ++i) {
          if (lines[i].empty()) continue;
          PlotBox t = text_box(PlotPart::CellTitle, px, cy + static_cast<int>(i) * (text_h(ts) + 3),
                               lines[i], ts);
          t.row = r;
          t.col = c;
          t.index = static_cast<int>(i);
          out.push_back(t);
        }
      }
      if (plot_w < kMinPlot || plot_h < kMinPlot) continue;
      PlotBox p;
      p.part = PlotPart::PlotArea;
      p.x = px;
      p.y = py;
      p.w = plot_w;
      p.h = plot_h;
      p.row = r;
      p.col = c;
      out.push_back(p);
      // Value ticks: five if they have room, else three, else the ends.
      std::vector<double> values;
      const double unit_px = plot_h / (2 * kPlotValueRange);  // pixels per component unit
      if (unit_px / 2 >= th + 2)
        values = {1.0, 0.5, 0.0, -0.5, -1.0};
      else if (unit_px >= th + 2)
        values = {1.0, 0.0, -1.0};
      else if (2 * unit_px >= th + 2)
        values = {1.0, -1.0};
      for (double v : values) {
        char b[16];
        std::snprintf(b, sizeof b, "%.1f", v);
        int ty = static_cast<int>(std::lround(plot_value_y(v, py, plot_h))) - th / 2;
        PlotBox t = text_box(PlotPart::YTick, 0, ty, b, s);
        t.x = px - kGap - t.w;  // right-aligned
        t.row = r;
        t.col = c;
        t.value = v;
        out.push_back(t);
      }
      if (r != rows - 1) continue;
      // Time ticks: as many as fit with a gap between their labels.
      const int label_w = plot_text_width(tick_text(t_max, 1), s) + 2 * kGap;
      int max_ticks = std::max(2, std::min(7, plot_w / std::max(1, label_w)));
      double step = nice_step(t_max, max_ticks);
      int ticks_y = py + plot_h + th / 2 + 4;
      for (int k = 0; k * step <= t_max * (1 + 1e-9); ++k) {
        double t = k * step;
        std::string txt = tick_text(t, step);
        int x = px + static_cast<int>(std::lround(t / t_max * (plot_w - 1)));
        PlotBox b = text_box(PlotPart::XTick, 0, ticks_y, txt, s);
        b.x = x - b.w / 2;
        b.row = r;
        b.col = c;
        b.value = t;
        out.push_back(b);
      }
      PlotBox xl = text_box(PlotPart::XAxisLabel, 0, ticks_y + th + kGap, "time (s)", s);
      xl.x = px + (plot_w - xl.w) / 2;
      xl.col = c;
      out.push_back(xl);
    }
  }

  // The vertical axis label, centred on the grid.
  std::string yl = y_label_full;
  int ys = s;
  if (plot_text_width(yl, ys) > grid_h) yl = shorten("quaternion", grid_h, ys = 1);
  if (!yl.empty()) {
    PlotBox b;
    b.part = PlotPart::YAxisLabel;
    b.text = yl;
    b.scale = ys;
    b.vertical = true;
    b.w = text_h(ys);
    b.h = plot_text_width(yl, ys);
    b.x = kMargin + (y_label_w - b.w) / 2;
    b.y = grid_top + (grid_h - b.h) / 2;
    out.push_back(b);
  }
  return out;
}

}  // namespace steadyhand::experiments
