// The static-test plot's layout (layout_static_plot, what StaticTest::write_png draws): at the
// sizes the demo and the command write, and at small ones, nothing leaves the image, no two
// texts overlap, the legend has its own row and every title fits its cell.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "raster.hpp"
#include "steadyhand_experiments/static_plot_layout.hpp"

using namespace steadyhand::experiments;

namespace {

bool is_text(PlotPart p) {
  return p == PlotPart::Heading || p == PlotPart::LegendText || p == PlotPart::CellTitle ||
         p == PlotPart::YTick || p == PlotPart::XTick || p == PlotPart::YAxisLabel ||
         p == PlotPart::XAxisLabel;
}

bool overlap(const PlotBox& a, const PlotBox& b) {
  return a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h;
}

std::string describe(const PlotBox& b) {
  return "part " + std::to_string(static_cast<int>(b.part)) + " '" + b.text + "' at (" +
         std::to_string(b.x) + "," + std::to_string(b.y) + ") " + std::to_string(b.w) + "x" +
         std::to_string(b.h) + " cell " + std::to_string(b.row) + "," + std::to_string(b.col);
}

StaticPlotInput input(int w, int h, int rows, int cols, double duration_s) {
  const char* names[] = {"palm", "index_proximal", "index_intermediate (yost_ch7)", "thumb_distal"};
  const char* modes[] = {"OFF", "PAPER", "IMPROVED"};
  StaticPlotInput in;
  in.width = w;
  in.height = h;
  for (int r = 0; r < rows; ++r) in.segments.push_back(names[r % 4]);
  for (int c = 0; c < cols; ++c) in.modes.emplace_back(modes[c]);
  for (int i = 0; i < rows * cols; ++i)
    in.drift_deg.push_back(i % 5 == 4 ? std::numeric_limits<double>::quiet_NaN() : 123.4 * i);
  in.duration_s = duration_s;
  return in;
}

/// Everything inside the image; no text over another text, a swatch or a plot area.
void expect_clean(const StaticPlotInput& in, const std::vector<PlotBox>& boxes) {
  SCOPED_TRACE(std::to_string(in.width) + "x" + std::to_string(in.height) + ", " +
               std::to_string(in.segments.size()) + " rows, " + std::to_string(in.modes.size()) +
               " columns, " + std::to_string(in.duration_s) + " s");
  for (const PlotBox& b : boxes) {
    EXPECT_GE(b.x, 0) << describe(b);
    EXPECT_GE(b.y, 0) << describe(b);
    EXPECT_LE(b.x + b.w, in.width) << describe(b);
    EXPECT_LE(b.y + b.h, in.height) << describe(b);
    EXPECT_GT(b.w, 0) << describe(b);
    EXPECT_GT(b.h, 0) << describe(b);
    if (is_text(b.part)) {
      EXPECT_FALSE(b.text.empty()) << describe(b);
    }
  }
  for (size_t i = 0; i < boxes.size(); ++i) {
    for (size_t j = i + 1; j < boxes.size(); ++j) {
      const PlotBox &a = boxes[i], &b = boxes[j];
      if (!is_text(a.part) && !is_text(b.part)) continue;  // plot areas and swatches may touch
      EXPECT_FALSE(overlap(a, b)) << describe(a) << " overlaps " << describe(b);
    }
  }
  // The legend has its own row: below the heading, above every cell.
  int heading_bottom = 0, legend_top = in.height, legend_bottom = 0, cells_top = in.height;
  for (const PlotBox& b : boxes) {
    if (b.part == PlotPart::Heading) heading_bottom = std::max(heading_bottom, b.y + b.h);
    if (b.part == PlotPart::LegendText || b.part == PlotPart::LegendSwatch) {
      legend_top = std::min(legend_top, b.y);
      legend_bottom = std::max(legend_bottom, b.y + b.h);
    }
    if (b.row >= 0) cells_top = std::min(cells_top, b.y);
  }
  EXPECT_LE(heading_bottom, legend_top);
  EXPECT_LE(legend_bottom, cells_top);
}

std::vector<PlotBox> of(const std::vector<PlotBox>& boxes, PlotPart part, int row = -2,
                        int col = -2) {
  std::vector<PlotBox> out;
  for (const PlotBox& b : boxes) {
    if (b.part == part && (row == -2 || b.row == row) && (col == -2 || b.col == col))
      out.push_back(b);
  }
  return out;
}

}  // namespace

TEST(StaticPlotLayout, AtTheDemosSizeEverythingFitsAtFullSizeAndSaysWhatItShows) {
  // The demo and `steadyhand static-test` write 1500 x 900; the simulated glove has 3 IMUs.
  StaticPlotInput in = input(1500, 900, 3, 3, 30.0);
  std::vector<PlotBox> boxes = layout_static_plot(in);
  expect_clean(in, boxes);
  ASSERT_EQ(of(boxes, PlotPart::Heading).size(), 1u);
  EXPECT_NE(of(boxes, PlotPart::Heading)[0].text.find("static test"), std::string::npos);
  EXPECT_EQ(of(boxes, PlotPart::LegendText).size(), 4u);
  EXPECT_EQ(of(boxes, PlotPart::LegendSwatch).size(), 4u);
  ASSERT_EQ(of(boxes, PlotPart::YAxisLabel).size(), 1u);
  EXPECT_EQ(of(boxes, PlotPart::YAxisLabel)[0].text, "quaternion component");
  EXPECT_EQ(of(boxes, PlotPart::XAxisLabel).size(), 3u) << "a time label under each column";
  for (const PlotBox& b : boxes) {
    if (is_text(b.part)) {
      EXPECT_EQ(b.scale, 2) << "readable at full size: " << describe(b);
    }
  }
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      SCOPED_TRACE("cell " + std::to_string(r) + "," + std::to_string(c));
      ASSERT_EQ(of(boxes, PlotPart::PlotArea, r, c).size(), 1u);
      const PlotBox plot = of(boxes, PlotPart::PlotArea, r, c)[0];
      EXPECT_GT(plot.h, 150) << "a third of the height, less titles";
      EXPECT_GT(plot.w, 350);
      // The title names the segment, the mode and the drift, whole (wrapped, not cut).
      std::string title;
      for (const PlotBox& t : of(boxes, PlotPart::CellTitle, r, c)) {
        title += t.text + " ";
        EXPECT_LE(t.y + t.h, plot.y) << "the title is above its plot";
        EXPECT_GE(t.x, plot.x - 60) << "the title starts at its own cell";
      }
      EXPECT_NE(title.find(in.segments[static_cast<size_t>(r)]), std::string::npos) << title;
      EXPECT_NE(title.find(in.modes[static_cast<size_t>(c)]), std::string::npos) << title;
      bool has_drift = std::isfinite(in.drift_deg[static_cast<size_t>(r * 3 + c)]);
      EXPECT_EQ(title.find("drift") != std::string::npos, has_drift) << title;
      EXPECT_EQ(title.find(".."), std::string::npos) << "not shortened: " << title;
      // Five value ticks beside the plot, at their values' height.
      std::vector<PlotBox> yt = of(boxes, PlotPart::YTick, r, c);
      ASSERT_EQ(yt.size(), 5u);
      for (const PlotBox& t : yt) {
        EXPECT_LE(t.x + t.w, plot.x);
        double centre = t.y + t.h / 2.0;
        EXPECT_NEAR(centre, plot_value_y(t.value, plot.y, plot.h), 1.0) << describe(t);
      }
      // Time ticks under the bottom row only, 0 first, increasing, within the duration.
      std::vector<PlotBox> xt = of(boxes, PlotPart::XTick, r, c);
      if (r != 2) {
        EXPECT_TRUE(xt.empty());
        continue;
      }
      ASSERT_GE(xt.size(), 4u);
      EXPECT_EQ(xt[0].value, 0.0);
      EXPECT_EQ(xt[0].text, "0");
      for (size_t k = 1; k < xt.size(); ++k) {
        EXPECT_GT(xt[k].value, xt[k - 1].value);
        EXPECT_GT(xt[k].x, xt[k - 1].x + xt[k - 1].w);
      }
      EXPECT_LE(xt.back().value, in.duration_s);
      EXPECT_GE(xt.back().value, in.duration_s * 0.6) << "the ticks span the axis";
      for (const PlotBox& t : xt) EXPECT_GE(t.y, plot.y + plot.h);
    }
  }
}

TEST(StaticPlotLayout, NoOverlapAndNothingOutsideAtAnySize) {
  const int sizes[][2] = {{1500, 900}, {1280, 720}, {800, 600},  {640, 480},
                          {400, 300},  {200, 150},  {3000, 400}, {300, 1200}};
  for (const auto& wh : sizes) {
    for (int rows : {1, 3, 6, 16}) {
      for (int cols : {1, 2, 3}) {
        for (double d : {4.0, 30.0, 300.0, 3600.0}) {
          StaticPlotInput in = input(wh[0], wh[1], rows, cols, d);
          expect_clean(in, layout_static_plot(in));
          if (HasFailure()) return;  // one failing layout is enough to read
        }
      }
    }
  }
}

TEST(StaticPlotLayout, AColumnTooNarrowForATitleWrapsItThenShrinksIt) {
  // 800 px for three columns: "index_intermediate (yost_ch7) IMPROVED  drift 864.0 deg" does
  // not fit in a line at full size.
  StaticPlotInput in = input(800, 600, 3, 3, 30.0);
  std::vector<PlotBox> boxes = layout_static_plot(in);
  expect_clean(in, boxes);
  std::vector<PlotBox> t = of(boxes, PlotPart::CellTitle, 2, 2);
  ASSERT_EQ(t.size(), 2u) << "wrapped on two lines";
  EXPECT_EQ(t[0].text, "index_intermediate (yost_ch7)");
  EXPECT_LT(t[0].y + t[0].h, t[1].y);
}

TEST(StaticPlotLayout, TextBoxesAreTheInkTheRasterDraws) {
  // The layout measures text with the font the raster draws: every drawn pixel of a box's text
  // lies inside the box, and the ink reaches (nearly) all four sides, horizontal or vertical.
  for (const char* s : {"quaternion component", "palm IMPROVED  drift 0.0 deg", "-0.5", "qy"}) {
    for (int scale : {1, 2}) {
      for (bool vertical : {false, true}) {
        SCOPED_TRACE(std::string(s) + " scale " + std::to_string(scale) +
                     (vertical ? " vertical" : ""));
        const int bw = vertical ? kPlotGlyphUnits * scale : plot_text_width(s, scale);
        const int bh = vertical ? plot_text_width(s, scale) : kPlotGlyphUnits * scale;
        const int ox = 20, oy = 30;
        Raster img(bw + 40, bh + 60, {255, 255, 255});
        if (vertical)
          img.text_vertical(ox, oy, s, {0, 0, 0}, scale);
        else
          img.text(ox, oy, s, {0, 0, 0}, scale);
        int x0 = img.width(), y0 = img.height(), x1 = -1, y1 = -1;
        for (int y = 0; y < img.height(); ++y) {
          for (int x = 0; x < img.width(); ++x) {
            if (img.pixel(x, y).r != 0) continue;
            x0 = std::min(x0, x);
            y0 = std::min(y0, y);
            x1 = std::max(x1, x);
            y1 = std::max(y1, y);
          }
        }
        ASSERT_GE(x1, 0) << "nothing drawn";
        EXPECT_GE(x0, ox);
        EXPECT_GE(y0, oy);
        EXPECT_LT(x1, ox + bw);
        EXPECT_LT(y1, oy + bh);
        // Tight: at most two font units (the advance after the last glyph, a glyph without a
        // descender) of empty box on any side.
        EXPECT_LE(x0 - ox, 2 * scale);
        EXPECT_LE(y0 - oy, 2 * scale);
        EXPECT_LE(ox + bw - 1 - x1, 2 * scale);
        EXPECT_LE(oy + bh - 1 - y1, 2 * scale);
      }
    }
  }
}
