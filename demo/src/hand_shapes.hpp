// The hand's shapes, without OpenGL: joint radii, bones, the palm plate's outline and mesh, the
// unit meshes the renderer scales per bone and joint, and the hand's bounding box.
#pragma once

#include <vector>

#include "math3d.hpp"
#include "steadyhand/steadyhand.h"

namespace demo {

/// Half the palm plate's thickness (the plate is 25 mm thick), metres.
inline constexpr float kPalmHalfThickness_m = 0.0125f;

/// Radius of the sphere drawn at a joint (metres); a bone's tapered capsule runs from its
/// joint's radius to its child joint's radius.
float joint_radius_m(int segment);
/// The joint at the far end of a segment's bone (metacarpal -> proximal -> ... -> tip), -1 for
/// the palm, the wrist and the tips.
int bone_child(int segment);
/// The finger metacarpals: their bones lie inside the palm plate.
bool is_finger_metacarpal(int segment);
/// Whether hand() draws a sphere at this joint (its position is valid).
bool joint_drawn(const sh_hand_pose& pose, int segment);

/// The tapered capsule between a sphere of radius r0 at the origin and one of radius r1 at
/// z = len: the cone tangent to both. A point of its side, on the ring `t` (0 at the base,
/// 1 at the tip) in the direction (cx, cy) (a unit vector in the xy plane), in the bone's
/// frame; the same formula the vertex shader uses.
V3 capsule_side_point(float r0, float r1, float len, float t, float cx, float cy);

/// The palm plate: the rounded slab swept by a sphere of radius kPalmHalfThickness_m over a
/// convex polygon in the palm's xz plane (palm frame: +Y out of the back of the hand), the hull
/// of the wrist, the metacarpal bases and the four knuckles (the metacarpals' far ends)
/// flattened onto that plane.
struct PalmOutline {
  static constexpr int kMaxPoints = 12;
  M4 palm_to_world;                              // the palm pose
  float x[kMaxPoints] = {}, z[kMaxPoints] = {};  // convex hull, counter-clockwise seen from +Y
  int count = 0;
};
/// False when the palm's position or too few of the joints are valid (no plate then).
bool palm_outline(const sh_hand_pose& pose, PalmOutline* out);
/// Vertex `k` (of palm_ring_size) of the plate's surface ring at latitude `lat_rad` (-pi/2
/// under the palm, 0 round its edge, +pi/2 on the back), in the palm frame; its unit normal.
int palm_ring_size(const PalmOutline& o);
V3 palm_surface_point(const PalmOutline& o, int k, float lat_rad, V3* normal);
/// The plate as triangles (x y z nx ny nz per vertex, palm frame) into `out` (capacity in
/// floats); returns the vertex count (0 if it does not fit).
inline constexpr int kPalmLatitudes = 8;  // bands from the underside to the back
inline constexpr int kPalmArcSteps = 4;   // per hull corner
inline constexpr int kPalmMaxVertices =
    kPalmLatitudes * PalmOutline::kMaxPoints * (kPalmArcSteps + 1) * 6 +
    2 * (PalmOutline::kMaxPoints - 2) * 3;
int palm_plate_mesh(const PalmOutline& o, float* out, int capacity_floats);

/// Unit meshes (x y z nx ny nz per vertex, triangles): a sphere of radius 1; the side of the
/// unit capsule (x, y on the unit circle, z = 0 or 1: the shader places it with the radii).
std::vector<float> unit_sphere_mesh(int slices, int stacks);
std::vector<float> unit_capsule_side_mesh(int slices);

/// Bounding box (metres, the pose's frame) of what Renderer::hand() draws; false if nothing.
bool hand_bounds(const sh_hand_pose& pose, V3* lo, V3* hi);

}  // namespace demo
