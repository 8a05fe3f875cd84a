// A small RGB raster for the experiment plots (lines, rectangles, text from stb_easy_font),
// written to PNG with stb_image_write.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace steadyhand::experiments {

struct Rgb {
  uint8_t r, g, b;
};

class Raster {
 public:
  Raster(int width, int height, Rgb background);
  int width() const { return w_; }
  int height() const { return h_; }
  void fill_rect(int x0, int y0, int x1, int y1, Rgb c);  ///< inclusive-exclusive
  void rect(int x0, int y0, int x1, int y1, Rgb c);       ///< outline
  /// Anti-aliased-free line of the given thickness (pixels), clipped to the raster.
  void line(double x0, double y0, double x1, double y1, Rgb c, int thickness = 1);
  /// Text at (x, y) (top-left), `scale` pixels per font unit (stb_easy_font is ~7 units high).
  void text(int x, int y, const std::string& s, Rgb c, int scale = 2);
  /// The same text turned a quarter turn counter-clockwise (reads bottom to top, as a y-axis
  /// label): its ink spans x .. x + 9 * scale and y .. y + text_width(s, scale).
  void text_vertical(int x, int y, const std::string& s, Rgb c, int scale = 2);
  static int text_width(const std::string& s, int scale = 2);
  Rgb pixel(int x, int y) const;  ///< (x, y) inside the raster
  bool write_png(const std::string& path) const;

 private:
  void put(int x, int y, Rgb c);
  int w_, h_;
  std::vector<uint8_t> px_;
};

}  // namespace steadyhand::experiments
