#include "raster.hpp"

#include <algorithm>
#include <cmath>

#include <stb_easy_font.h>
// stb_image_write compiled in (static functions), so no binary needs Debian's libstb.so.
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>

namespace steadyhand::experiments {

Raster::Raster(int width, int height, Rgb bg)
    : w_(std::max(1, width)),
      h_(std::max(1, height)),
      px_(static_cast<size_t>(w_) * static_cast<size_t>(h_) * 3) {
  fill_rect(0, 0, w_, h_, bg);
}

void Raster::put(int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= w_ || y >= h_) return;
  size_t i = (static_cast<size_t>(y) * static_cast<size_t>(w_) + static_cast<size_t>(x)) * 3;
  px_[i] = c.r;
  px_[i + 1] = c.g;
  px_[i + 2] = c.b;
}

void Raster::fill_rect(int x0, int y0, int x1, int y1, Rgb c) {
  x0 = std::max(0, x0);
  y0 = std::max(0, y0);
  x1 = std::min(w_, x1);
  y1 = std::min(h_, y1);
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) put(x, y, c);
  }
}

void Raster::rect(int x0, int y0, int x1, int y1, Rgb c) {
  fill_rect(x0, y0, x1, y0 + 1, c);
  fill_rect(x0, y1 - 1, x1, y1, c);
  fill_rect(x0, y0, x0 + 1, y1, c);
  fill_rect(x1 - 1, y0, x1, y1, c);
}

void Raster::line(double x0, double y0, double x1, double y1, Rgb c, int thickness) {
  if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1)) return;
  double dx = x1 - x0, dy = y1 - y0;
  double len = std::max(std::fabs(dx), std::fabs(dy));
  int steps = static_cast<int>(std::min(len, 1e5)) + 1;
  int r0 = -(thickness - 1) / 2, r1 = thickness / 2;
  for (int i = 0; i <= steps; ++i) {
    double u = static_cast<double>(i) / static_cast<double>(steps);
    int x = static_cast<int>(std::lround(x0 + u * dx));
    int y = static_cast<int>(std::lround(y0 + u * dy));
    for (int oy = r0; oy <= r1; ++oy) {
      for (int ox = r0; ox <= r1; ++ox) put(x + ox, y + oy, c);
    }
  }
}

namespace {

/// The quads of `s` in font units: x0, y0, x1, y1 each (x1 > x0, y1 > y0).
std::vector<float> glyph_quads(const std::string& s) {
  static thread_local std::vector<char> buf(1 << 16);
  std::string copy = s;
  int quads =
      stb_easy_font_print(0, 0, copy.data(), nullptr, buf.data(), static_cast<int>(buf.size()));
  // Each vertex: x, y, z floats + 4 colour bytes = 16 bytes; 4 vertices per quad.
  std::vector<float> out;
  out.reserve(static_cast<size_t>(quads) * 4);
  for (int q = 0; q < quads; ++q) {
    const float* v0 = reinterpret_cast<const float*>(buf.data() + q * 64);
    const float* v2 = reinterpret_cast<const float*>(buf.data() + q * 64 + 32);
    out.insert(out.end(), {std::min(v0[0], v2[0]), std::min(v0[1], v2[1]), std::max(v0[0], v2[0]),
                           std::max(v0[1], v2[1])});
  }
  return out;
}

int scaled(float v, int scale) {
  return static_cast<int>(std::lround(v * static_cast<float>(scale)));
}

}  // namespace

void Raster::text(int x, int y, const std::string& s, Rgb c, int scale) {
  std::vector<float> q = glyph_quads(s);
  for (size_t i = 0; i + 3 < q.size(); i += 4) {
    fill_rect(x + scaled(q[i], scale), y + scaled(q[i + 1], scale), x + scaled(q[i + 2], scale),
              y + scaled(q[i + 3], scale), c);
  }
}

void Raster::text_vertical(int x, int y, const std::string& s, Rgb c, int scale) {
  // Font (u, v) -> image (x + v, y + length - u): the glyphs' tops face left.
  const int length = text_width(s, scale);
  std::vector<float> q = glyph_quads(s);
  for (size_t i = 0; i + 3 < q.size(); i += 4) {
    fill_rect(x + scaled(q[i + 1], scale), y + length - scaled(q[i + 2], scale),
              x + scaled(q[i + 3], scale), y + length - scaled(q[i], scale), c);
  }
}

int Raster::text_width(const std::string& s, int scale) {
  std::string copy = s;
  return stb_easy_font_width(copy.data()) * scale;
}

Rgb Raster::pixel(int x, int y) const {
  size_t i = (static_cast<size_t>(y) * static_cast<size_t>(w_) + static_cast<size_t>(x)) * 3;
  return {px_[i], px_[i + 1], px_[i + 2]};
}

bool Raster::write_png(const std::string& path) const {
  return stbi_write_png(path.c_str(), w_, h_, 3, px_.data(), w_ * 3) != 0;
}

}  // namespace steadyhand::experiments
