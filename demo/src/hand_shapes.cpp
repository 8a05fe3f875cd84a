#include "hand_shapes.hpp"

#include <algorithm>
#include <cmath>

namespace demo {

namespace {

constexpr float kPi = 3.14159265f;

/// Joint radii of the index finger from its metacarpal base to its tip (metres); the other
/// fingers scale them, the thumb has its own.
constexpr float kIndexRadii_m[5] = {0.0100f, 0.0098f, 0.0085f, 0.0075f, 0.0068f};
constexpr float kThumbRadii_m[4] = {0.0125f, 0.0108f, 0.0095f, 0.0085f};
constexpr float kFingerScale[4] = {1.0f, 1.03f, 0.96f, 0.88f};  // index, middle, ring, little
/// The palm plate's outline: knuckles set back toward their metacarpal bases, and the point of
/// the thumb's metacarpal (this fraction of the way to its far end) that the thenar web reaches.
constexpr float kKnuckleSetBack_m = 0.006f;
constexpr float kThenarFraction = 0.45f;

/// (x, z) of a point in the palm's frame, flattened onto its xz plane.
void to_palm_plane(const M4& palm_to_world, V3 p, float* x, float* z) {
  V3 d = p - V3{palm_to_world.at(0, 3), palm_to_world.at(1, 3), palm_to_world.at(2, 3)};
  // The rotation's transpose: its columns are the palm's axes in the world.
  *x = d.x * palm_to_world.at(0, 0) + d.y * palm_to_world.at(1, 0) + d.z * palm_to_world.at(2, 0);
  *z = d.x * palm_to_world.at(0, 2) + d.y * palm_to_world.at(1, 2) + d.z * palm_to_world.at(2, 2);
}

float cross2(float ox, float oz, float ax, float az, float bx, float bz) {
  return (ax - ox) * (bz - oz) - (az - oz) * (bx - ox);
}

/// Outward normal angle of the hull edge from corner i to corner i + 1 (counter-clockwise).
float edge_normal_angle(const PalmOutline& o, int i) {
  int j = (i + 1) % o.count;
  float ex = o.x[j] - o.x[i], ez = o.z[j] - o.z[i];
  return std::atan2(-ex, ez);
}

void put(float*& w, V3 p, V3 n) {
  *w++ = p.x, *w++ = p.y, *w++ = p.z, *w++ = n.x, *w++ = n.y, *w++ = n.z;
}

}  // namespace

float joint_radius_m(int s) {
  if (s == SH_SEGMENT_PALM || s == SH_SEGMENT_WRIST) return kPalmHalfThickness_m;
  if (s >= SH_SEGMENT_THUMB_METACARPAL && s <= SH_SEGMENT_THUMB_TIP)
    return kThumbRadii_m[s - SH_SEGMENT_THUMB_METACARPAL];
  if (s >= SH_SEGMENT_INDEX_METACARPAL && s <= SH_SEGMENT_LITTLE_TIP) {
    int k = s - SH_SEGMENT_INDEX_METACARPAL;
    return kIndexRadii_m[k % 5] * kFingerScale[k / 5];
  }
  return 0.0f;
}

int bone_child(int s) {
  if (s >= SH_SEGMENT_THUMB_METACARPAL && s < SH_SEGMENT_THUMB_TIP) return s + 1;
  if (s >= SH_SEGMENT_INDEX_METACARPAL && s <= SH_SEGMENT_LITTLE_TIP) {
    int k = (s - SH_SEGMENT_INDEX_METACARPAL) % 5;
    return k < 4 ? s + 1 : -1;
  }
  return -1;
}

bool is_finger_metacarpal(int s) {
  return s == SH_SEGMENT_INDEX_METACARPAL || s == SH_SEGMENT_MIDDLE_METACARPAL ||
         s == SH_SEGMENT_RING_METACARPAL || s == SH_SEGMENT_LITTLE_METACARPAL;
}

bool joint_drawn(const sh_hand_pose& pose, int s) {
  return s >= 0 && s < SH_SEGMENT_COUNT && (pose.segments[s].flags & SH_POSE_POSITION_VALID);
}

V3 capsule_side_point(float r0, float r1, float len, float t, float cx, float cy) {
  float s = std::clamp((r0 - r1) / len, -0.99f, 0.99f), c = std::sqrt(1 - s * s);
  float r = r0 + (r1 - r0) * t;
  return {cx * r * c, cy * r * c, t * len + r * s};
}

bool palm_outline(const sh_hand_pose& pose, PalmOutline* out) {
  const sh_pose& palm = pose.segments[SH_SEGMENT_PALM];
  out->count = 0;
  if (!(palm.flags & SH_POSE_POSITION_VALID)) return false;
  // Without SH_POSE_ORIENTATION_VALID the library still places the joints with the palm's
  // (rest) orientation it hands out; a degenerate quaternion counts as the identity.
  sh_quat q = palm.orientation;
  float qn = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  if (qn > 0.5f) {
    q = {q.x / qn, q.y / qn, q.z / qn, q.w / qn};
  } else {
    q = {0, 0, 0, 1};
  }
  out->palm_to_world = translation({palm.position_m.x, palm.position_m.y, palm.position_m.z}) *
                       rotation(q.x, q.y, q.z, q.w);
  const int joints[] = {SH_SEGMENT_WRIST,
                        SH_SEGMENT_THUMB_METACARPAL,
                        SH_SEGMENT_INDEX_METACARPAL,
                        SH_SEGMENT_MIDDLE_METACARPAL,
                        SH_SEGMENT_RING_METACARPAL,
                        SH_SEGMENT_LITTLE_METACARPAL,
                        SH_SEGMENT_INDEX_PROXIMAL,
                        SH_SEGMENT_MIDDLE_PROXIMAL,
                        SH_SEGMENT_RING_PROXIMAL,
                        SH_SEGMENT_LITTLE_PROXIMAL};
  float px[PalmOutline::kMaxPoints], pz[PalmOutline::kMaxPoints];
  int n = 0;
  auto pos = [&](int j) {
    const sh_vec3& p = pose.segments[j].position_m;
    return V3{p.x, p.y, p.z};
  };
  for (int j : joints) {
    if (!joint_drawn(pose, j)) continue;
    V3 p = pos(j);
    int base = j - 1;  // a knuckle's metacarpal base
    if (j != SH_SEGMENT_WRIST && !is_finger_metacarpal(j) && j != SH_SEGMENT_THUMB_METACARPAL &&
        joint_drawn(pose, base)) {
      // The plate's edge near the knuckle's sphere rather than a half thickness beyond it.
      p = p - normalize(p - pos(base)) * kKnuckleSetBack_m;
    }
    to_palm_plane(out->palm_to_world, p, &px[n], &pz[n]);
    ++n;
  }
  // The thenar web: part of the thumb's metacarpal, bound to the palm.
  if (joint_drawn(pose, SH_SEGMENT_THUMB_METACARPAL) &&
      joint_drawn(pose, SH_SEGMENT_THUMB_PROXIMAL)) {
    V3 a = pos(SH_SEGMENT_THUMB_METACARPAL), b = pos(SH_SEGMENT_THUMB_PROXIMAL);
    to_palm_plane(out->palm_to_world, a + (b - a) * kThenarFraction, &px[n], &pz[n]);
    ++n;
  }
  if (n < 3) return false;
  // Andrew's monotone chain, counter-clockwise in (x, z).
  // An insertion sort of a dozen points (std::sort's inlined form of so small a fixed array
  // trips GCC 12's -Warray-bounds at -O2).
  int idx[PalmOutline::kMaxPoints];
  auto before = [&](int a, int b) { return px[a] < px[b] || (px[a] == px[b] && pz[a] < pz[b]); };
  for (int i = 0; i < n; ++i) {
    int k = i;
    for (; k > 0 && before(i, idx[k - 1]); --k) idx[k] = idx[k - 1];
    idx[k] = i;
  }
  int hull[2 * PalmOutline::kMaxPoints];
  int h = 0;
  for (int pass = 0; pass < 2; ++pass) {
    int start = h;
    for (int k = 0; k < n; ++k) {
      int i = pass == 0 ? idx[k] : idx[n - 1 - k];
      while (h >= start + 2 && cross2(px[hull[h - 2]], pz[hull[h - 2]], px[hull[h - 1]],
                                      pz[hull[h - 1]], px[i], pz[i]) <= 1e-9f)
        --h;
      hull[h++] = i;
    }
    --h;  // the last point starts the other chain
  }
  if (h < 3) return false;
  for (int i = 0; i < h; ++i) {
    out->x[i] = px[hull[i]];
    out->z[i] = pz[hull[i]];
  }
  out->count = h;
  return true;
}

int palm_ring_size(const PalmOutline& o) { return o.count * (kPalmArcSteps + 1); }

V3 palm_surface_point(const PalmOutline& o, int k, float lat_rad, V3* normal) {
  int i = k / (kPalmArcSteps + 1), step = k % (kPalmArcSteps + 1);
  float a_in = edge_normal_angle(o, (i + o.count - 1) % o.count), a_out = edge_normal_angle(o, i);
  float delta = a_out - a_in;
  while (delta > kPi) delta -= 2 * kPi;
  while (delta <= -kPi) delta += 2 * kPi;
  float a = a_in + delta * static_cast<float>(step) / kPalmArcSteps;
  float c = std::cos(lat_rad);
  V3 n{c * std::cos(a), std::sin(lat_rad), c * std::sin(a)};
  if (normal) *normal = n;
  return V3{o.x[i], 0, o.z[i]} + n * kPalmHalfThickness_m;
}

int palm_plate_mesh(const PalmOutline& o, float* out, int capacity_floats) {
  const int ring = palm_ring_size(o);
  const int vertices = kPalmLatitudes * ring * 6 + 2 * (o.count - 2) * 3;
  if (o.count < 3 || vertices * 6 > capacity_floats) return 0;
  float* w = out;
  for (int r = 0; r < kPalmLatitudes; ++r) {
    float lat0 = -kPi / 2 + kPi * static_cast<float>(r) / kPalmLatitudes;
    float lat1 = -kPi / 2 + kPi * static_cast<float>(r + 1) / kPalmLatitudes;
    for (int k = 0; k < ring; ++k) {
      int k2 = (k + 1) % ring;
      V3 n[4];
      V3 p[4] = {palm_surface_point(o, k, lat0, &n[0]), palm_surface_point(o, k2, lat0, &n[1]),
                 palm_surface_point(o, k2, lat1, &n[2]), palm_surface_point(o, k, lat1, &n[3])};
      for (int v : {0, 1, 2, 0, 2, 3}) put(w, p[v], n[v]);
    }
  }
  for (float side : {1.0f, -1.0f}) {  // the flat back and underside
    V3 n{0, side, 0};
    for (int i = 1; i + 1 < o.count; ++i) {
      put(w, {o.x[0], side * kPalmHalfThickness_m, o.z[0]}, n);
      put(w, {o.x[i], side * kPalmHalfThickness_m, o.z[i]}, n);
      put(w, {o.x[i + 1], side * kPalmHalfThickness_m, o.z[i + 1]}, n);
    }
  }
  return static_cast<int>((w - out) / 6);
}

std::vector<float> unit_sphere_mesh(int slices, int stacks) {
  std::vector<float> v;
  v.reserve(static_cast<size_t>(slices * stacks * 6 * 6));
  auto pt = [&](int i, int j) {
    float lat = -kPi / 2 + kPi * static_cast<float>(i) / static_cast<float>(stacks);
    float lon = 2 * kPi * static_cast<float>(j) / static_cast<float>(slices);
    return V3{std::cos(lat) * std::cos(lon), std::sin(lat), std::cos(lat) * std::sin(lon)};
  };
  for (int i = 0; i < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      V3 p[4] = {pt(i, j), pt(i, j + 1), pt(i + 1, j + 1), pt(i + 1, j)};
      for (int k : {0, 1, 2, 0, 2, 3})
        v.insert(v.end(), {p[k].x, p[k].y, p[k].z, p[k].x, p[k].y, p[k].z});
    }
  }
  return v;
}

std::vector<float> unit_capsule_side_mesh(int slices) {
  std::vector<float> v;
  v.reserve(static_cast<size_t>(slices * 6 * 6));
  for (int j = 0; j < slices; ++j) {
    float a0 = 2 * kPi * static_cast<float>(j) / static_cast<float>(slices);
    float a1 = 2 * kPi * static_cast<float>(j + 1) / static_cast<float>(slices);
    const float c[4][3] = {{std::cos(a0), std::sin(a0), 0},
                           {std::cos(a1), std::sin(a1), 0},
                           {std::cos(a1), std::sin(a1), 1},
                           {std::cos(a0), std::sin(a0), 1}};
    for (int k : {0, 1, 2, 0, 2, 3})
      v.insert(v.end(), {c[k][0], c[k][1], c[k][2], c[k][0], c[k][1], 0});
  }
  return v;
}

bool hand_bounds(const sh_hand_pose& pose, V3* lo, V3* hi) {
  bool any = false;
  V3 a{}, b{};
  auto grow = [&](V3 p, float r) {
    V3 l = p - V3{r, r, r}, h = p + V3{r, r, r};
    if (!any) {
      a = l, b = h, any = true;
      return;
    }
    a = {std::fmin(a.x, l.x), std::fmin(a.y, l.y), std::fmin(a.z, l.z)};
    b = {std::fmax(b.x, h.x), std::fmax(b.y, h.y), std::fmax(b.z, h.z)};
  };
  // Spheres at the joints (each capsule lies within the hull of its two end spheres).
  for (int s = 0; s < SH_SEGMENT_COUNT; ++s) {
    if (!joint_drawn(pose, s)) continue;
    const sh_vec3& p = pose.segments[s].position_m;
    grow({p.x, p.y, p.z}, joint_radius_m(s));
  }
  PalmOutline o;
  if (palm_outline(pose, &o)) {
    for (int i = 0; i < o.count; ++i)
      grow(transform_point(o.palm_to_world, {o.x[i], 0, o.z[i]}), kPalmHalfThickness_m);
  }
  if (any) *lo = a, *hi = b;
  return any;
}

}  // namespace demo
