// The demo's 3D scene: the hand (tapered capsules, joint spheres, a palm plate), the task's
// translucent cubes, lines (grid, axes, the truth ghost).
#pragma once

#include <vector>

#include "hand_shapes.hpp"
#include "math3d.hpp"
#include "steadyhand/steadyhand.h"

namespace demo {

struct Rgba {
  float r, g, b, a;
};

/// Colours of docs (demo/README.md), before shading: measured segments skin; inferred ones the
/// same hue, much paler (60 % of the way to white); stale ones grey; green while the index is
/// flexed (pale green where inferred); the truth ghost faint white lines.
inline constexpr Rgba kSkin{0.92f, 0.66f, 0.50f, 1.0f};
inline constexpr Rgba kInferred{0.968f, 0.864f, 0.800f, 1.0f};
inline constexpr Rgba kStale{0.50f, 0.50f, 0.52f, 1.0f};
inline constexpr Rgba kFlexed{0.20f, 0.82f, 0.28f, 1.0f};
inline constexpr Rgba kFlexedInferred{0.68f, 0.928f, 0.712f, 1.0f};
inline constexpr Rgba kGhost{0.85f, 0.90f, 1.0f, 0.6f};
/// Solids are shaded by one factor on the colour (hues stay): 0.52 + 0.40 key + 0.12 fill,
/// at most 1 (renderer.cpp's fragment shader).

/// The colour of a segment of Solid look: SH_POSE_STALE grey, else SH_POSE_INFERRED (or not
/// orientation-tracked) pale, else skin; `flexed` turns skin green and pale pale-green.
Rgba segment_colour(uint32_t pose_flags, bool flexed);

enum class HandLook {
  Solid,  // tapered capsules per bone, spheres at joints, a palm plate, coloured by segment
  Ghost,  // the same shapes as a wireframe, faint white (the truth)
  Mask,   // the same solid shapes in one flat colour, unlit, unblended (silhouettes)
};

class Renderer {
 public:
  bool init();
  ~Renderer();
  void begin(int x, int y, int w, int h, const OrbitCamera& camera, bool clear);
  void box(const M4& model, Rgba colour);
  void line(V3 a, V3 b, Rgba colour);
  void grid_and_axes();
  /// A hand pose: a tapered capsule per bone (joint -> child joint, the bone's segment's
  /// colour), a sphere at every joint (its segment's colour), a palm plate (the palm's colour).
  /// Solid is drawn at once, Ghost lines at flush(); Mask uses `mask_colour`, unlit.
  void hand(const sh_hand_pose& pose, HandLook look, bool flexed = false,
            Rgba mask_colour = {1, 1, 1, 1});
  /// A translucent cube (the task's cubes), centre and edge in metres.
  void cube(V3 centre, float edge, Rgba colour);
  /// Draws the queued lines and translucent boxes.
  void flush();

 private:
  void draw_box_now(const M4& model, Rgba c);
  /// One solid draw of `count` vertices of `vao` with the solid program's uniforms.
  void draw_solid(unsigned vao, int count, const M4& model, Rgba c, bool lit, bool capsule,
                  V3 radii_len = {});
  void hand_wire(const sh_hand_pose& pose);
  void capsule_wire(V3 a, V3 b, float r0, float r1, bool round_tip);
  struct Uniforms {
    int mvp = -1, model = -1, colour = -1, lit = -1, capsule = -1, radii_len = -1;
  } u_;
  unsigned solid_prog_ = 0, line_prog_ = 0, box_vao_ = 0, box_vbo_ = 0, line_vao_ = 0,
           line_vbo_ = 0, sphere_vao_ = 0, sphere_vbo_ = 0, capsule_vao_ = 0, capsule_vbo_ = 0,
           palm_vao_ = 0, palm_vbo_ = 0;
  int sphere_count_ = 0, capsule_count_ = 0;
  std::vector<float> palm_scratch_;  // sized once in init()
  M4 view_proj_;
  struct Translucent {
    M4 model;
    Rgba c;
  };
  std::vector<Translucent> translucent_;
  std::vector<float> lines_;  // x y z r g b a
};

}  // namespace demo
