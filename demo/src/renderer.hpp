// The demo's 3D scene: shaded boxes (hand segments, task cubes), lines (grid, axes, ghost).
#pragma once

#include <vector>

#include "math3d.hpp"
#include "steadyhand/steadyhand.h"

namespace demo {

struct Rgba {
  float r, g, b, a;
};

/// Colours of docs (demo/README.md): measured segments skin, inferred ones grey-blue, the
/// whole hand green while the index is flexed.
inline constexpr Rgba kSkin{0.92f, 0.66f, 0.50f, 1.0f};
inline constexpr Rgba kInferred{0.60f, 0.64f, 0.74f, 1.0f};
inline constexpr Rgba kFlexed{0.20f, 0.82f, 0.28f, 1.0f};

class Renderer {
 public:
  bool init();
  ~Renderer();
  void begin(int x, int y, int w, int h, const OrbitCamera& camera, bool clear);
  void box(const M4& model, Rgba colour);
  void line(V3 a, V3 b, Rgba colour);
  void grid_and_axes();
  /// One solid per segment of a hand pose; ghost: edges only; `flat` (may be null): every
  /// solid in that colour at full brightness (components 0 or 1: silhouettes).
  void hand(const sh_hand_pose& pose, bool flexed, bool ghost, const Rgba* flat = nullptr);
  /// A translucent cube (the task's cubes), centre and edge in metres.
  void cube(V3 centre, float edge, Rgba colour);
  /// Draws the queued lines and translucent boxes.
  void flush();

 private:
  void draw_box_now(const M4& model, Rgba c);
  unsigned solid_prog_ = 0, line_prog_ = 0, box_vao_ = 0, box_vbo_ = 0, line_vao_ = 0,
           line_vbo_ = 0;
  M4 view_proj_;
  struct Translucent {
    M4 model;
    Rgba c;
  };
  std::vector<Translucent> translucent_;
  std::vector<float> lines_;  // x y z r g b a
};

}  // namespace demo
