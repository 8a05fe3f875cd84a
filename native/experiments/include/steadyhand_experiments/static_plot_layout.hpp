// Where everything of the static-test plot goes (StaticTest::write_png): the heading, the
// legend in its own row, a cell per segment and mode with its title, plot area and tick labels,
// the axis labels. Computed apart from the drawing so that a test can check that every box
// lies inside the image and that no two overlap, at any size the plot is asked for.
#pragma once

#include <string>
#include <vector>

namespace steadyhand::experiments {

enum class PlotPart {
  Heading,       ///< the figure's title, top left
  LegendSwatch,  ///< the colour of quaternion component `index` (0..3: qx, qy, qz, qw)
  LegendText,    ///< its name
  CellTitle,     ///< one line of a cell's title ("palm OFF  drift 12.3 deg")
  PlotArea,      ///< a cell's frame, the lines are drawn inside it
  YTick,         ///< a component value (-1 .. 1) left of a plot area; `value`
  XTick,         ///< a time (s) below a bottom-row plot area; `value`
  YAxisLabel,    ///< "quaternion component", vertical (reads bottom to top), far left
  XAxisLabel,    ///< "time (s)", below each bottom-row plot area
};

/// One box of the plot, pixels, origin top-left, y down: [x, x + w) x [y, y + h). For text,
/// the box is the ink of `text` drawn at `scale` pixels per font unit (vertical text: w and h
/// swapped).
struct PlotBox {
  PlotPart part = PlotPart::Heading;
  int x = 0, y = 0, w = 0, h = 0;
  std::string text;  ///< empty for swatches and plot areas
  int scale = 2;
  bool vertical = false;
  int row = -1, col = -1;  ///< the cell (segment, mode), or -1
  int index = -1;          ///< legend component; line of a cell title
  double value = 0;        ///< tick value
};

struct StaticPlotInput {
  int width = 1500, height = 900;
  std::vector<std::string> segments;  ///< one row each
  std::vector<std::string> modes;     ///< one column each ("OFF", "PAPER", "IMPROVED")
  /// Final drift of each cell, row-major (segments x modes); NaN: no data (no drift shown).
  std::vector<double> drift_deg;
  double duration_s = 1;  ///< the time axis runs from 0 to this
};

/// Font height in font units (stb_easy_font's glyphs span 0..9 units, descenders included).
inline constexpr int kPlotGlyphUnits = 9;

/// A plot area's vertical axis spans -kPlotValueRange .. kPlotValueRange (a bit more than a
/// unit quaternion's components, so that a component at 1 is not hidden by the frame).
inline constexpr double kPlotValueRange = 1.1;

/// Pixel row of component value `v` in a plot area (top `y`, height `h`).
inline double plot_value_y(double v, int y, int h) {
  return y + (kPlotValueRange - v) / (2 * kPlotValueRange) * (h - 1);
}

/// The boxes of the plot. Text that cannot fit at scale 2 is wrapped (cell titles: segment on
/// one line, mode and drift on the next), then drawn at scale 1, then shortened with "..";
/// tick labels that would crowd each other are thinned; a cell too small for a plot area gets
/// none. Every box lies inside the image and no two text boxes overlap.
std::vector<PlotBox> layout_static_plot(const StaticPlotInput& input);

/// Width in pixels of `text` drawn at `scale` (the plot's font).
int plot_text_width(const std::string& text, int scale);

}  // namespace steadyhand::experiments
