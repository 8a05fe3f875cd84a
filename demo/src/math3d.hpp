// Minimal 3D maths for the demo's renderer (column-major 4x4 matrices, as OpenGL takes them).
#pragma once

#include <cmath>

namespace demo {

struct V3 {
  float x = 0, y = 0, z = 0;
};
inline V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3 operator*(V3 a, float s) { return {a.x * s, a.y * s, a.z * s}; }
inline float dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline V3 cross(V3 a, V3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline float length(V3 a) { return std::sqrt(dot(a, a)); }
inline V3 normalize(V3 a) {
  float l = length(a);
  return l > 0 ? a * (1.0f / l) : a;
}

struct M4 {
  float m[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};  // column-major
  float& at(int row, int col) { return m[col * 4 + row]; }
  float at(int row, int col) const { return m[col * 4 + row]; }
};

inline M4 operator*(const M4& a, const M4& b) {
  M4 r;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      float s = 0;
      for (int k = 0; k < 4; ++k) s += a.at(i, k) * b.at(k, j);
      r.at(i, j) = s;
    }
  }
  return r;
}

/// Rotation matrix of a unit quaternion (x, y, z, w), Hamilton.
inline M4 rotation(float x, float y, float z, float w) {
  M4 r;
  r.at(0, 0) = 1 - 2 * (y * y + z * z);
  r.at(0, 1) = 2 * (x * y - z * w);
  r.at(0, 2) = 2 * (x * z + y * w);
  r.at(1, 0) = 2 * (x * y + z * w);
  r.at(1, 1) = 1 - 2 * (x * x + z * z);
  r.at(1, 2) = 2 * (y * z - x * w);
  r.at(2, 0) = 2 * (x * z - y * w);
  r.at(2, 1) = 2 * (y * z + x * w);
  r.at(2, 2) = 1 - 2 * (x * x + y * y);
  return r;
}
inline M4 translation(V3 t) {
  M4 r;
  r.at(0, 3) = t.x;
  r.at(1, 3) = t.y;
  r.at(2, 3) = t.z;
  return r;
}
inline M4 scaling(V3 s) {
  M4 r;
  r.at(0, 0) = s.x;
  r.at(1, 1) = s.y;
  r.at(2, 2) = s.z;
  return r;
}
/// A point / a direction through a matrix (no perspective divide).
inline V3 transform_point(const M4& m, V3 p) {
  return {m.at(0, 0) * p.x + m.at(0, 1) * p.y + m.at(0, 2) * p.z + m.at(0, 3),
          m.at(1, 0) * p.x + m.at(1, 1) * p.y + m.at(1, 2) * p.z + m.at(1, 3),
          m.at(2, 0) * p.x + m.at(2, 1) * p.y + m.at(2, 2) * p.z + m.at(2, 3)};
}
inline V3 transform_dir(const M4& m, V3 d) {
  return {m.at(0, 0) * d.x + m.at(0, 1) * d.y + m.at(0, 2) * d.z,
          m.at(1, 0) * d.x + m.at(1, 1) * d.y + m.at(1, 2) * d.z,
          m.at(2, 0) * d.x + m.at(2, 1) * d.y + m.at(2, 2) * d.z};
}
/// Two unit vectors x, y completing a unit z into a right-handed orthonormal basis.
inline void complete_basis(V3 z, V3* x, V3* y) {
  V3 hint = std::fabs(z.y) < 0.9f ? V3{0, 1, 0} : V3{1, 0, 0};
  *x = normalize(cross(hint, z));
  *y = cross(z, *x);
}
/// Rigid transform whose +Z is the unit vector `z_dir`, origin at `origin`.
inline M4 frame_along_z(V3 origin, V3 z_dir) {
  V3 x, y;
  complete_basis(z_dir, &x, &y);
  M4 r;
  const V3 cols[4] = {x, y, z_dir, origin};
  for (int c = 0; c < 4; ++c) {
    r.at(0, c) = cols[c].x;
    r.at(1, c) = cols[c].y;
    r.at(2, c) = cols[c].z;
  }
  return r;
}
inline M4 look_at(V3 eye, V3 target, V3 up) {
  V3 f = normalize(target - eye), s = normalize(cross(f, up)), u = cross(s, f);
  M4 r;
  r.at(0, 0) = s.x, r.at(0, 1) = s.y, r.at(0, 2) = s.z, r.at(0, 3) = -dot(s, eye);
  r.at(1, 0) = u.x, r.at(1, 1) = u.y, r.at(1, 2) = u.z, r.at(1, 3) = -dot(u, eye);
  r.at(2, 0) = -f.x, r.at(2, 1) = -f.y, r.at(2, 2) = -f.z, r.at(2, 3) = dot(f, eye);
  return r;
}
inline M4 perspective(float fovy_rad, float aspect, float znear, float zfar) {
  M4 r;
  float f = 1.0f / std::tan(fovy_rad / 2);
  r.at(0, 0) = f / aspect;
  r.at(1, 1) = f;
  r.at(2, 2) = (zfar + znear) / (znear - zfar);
  r.at(2, 3) = 2 * zfar * znear / (znear - zfar);
  r.at(3, 2) = -1;
  r.at(3, 3) = 0;
  return r;
}

inline constexpr float kCameraFovY_deg = 45.0f;

/// The demo's orbit camera (documented in demo/README.md so tests can project points
/// themselves): eye = target + distance * (cos(pitch) sin(yaw), sin(pitch), cos(pitch) cos(yaw)),
/// looking at target with +Y up; vertical field of view 45 degrees, near 0.01 m, far 50 m.
struct OrbitCamera {
  float yaw_deg = 25, pitch_deg = 18, distance_m = 1.5f;
  V3 target{0.0f, 1.0f, -0.45f};
  /// Unit vector from the target toward the eye.
  V3 back() const {
    float y = yaw_deg * 3.14159265f / 180, p = pitch_deg * 3.14159265f / 180;
    return {std::cos(p) * std::sin(y), std::sin(p), std::cos(p) * std::cos(y)};
  }
  V3 eye() const { return target + back() * distance_m; }
  M4 view() const { return look_at(eye(), target, {0, 1, 0}); }
  M4 projection(float aspect) const {
    return perspective(kCameraFovY_deg * 3.14159265f / 180, aspect, 0.01f, 50.0f);
  }
  /// Aims at the centre of the box [lo, hi] (metres) and sets the distance (yaw and pitch
  /// kept) so that the box's projection spans `fraction` of the view's height, or of its width
  /// when that is the tighter limit (narrow views): every corner ends up inside that centred
  /// fraction of the view, and at least one on its edge. `aspect` = view width / height.
  void frame(V3 lo, V3 hi, float aspect, float fraction = 0.5f) {
    if (!(aspect > 0)) aspect = 1;
    if (!(fraction > 0.01f)) fraction = 0.01f;
    if (fraction > 1) fraction = 1;
    target = (lo + hi) * 0.5f;
    V3 f = back() * -1.0f;
    V3 s = cross(f, V3{0, 1, 0});
    s = length(s) > 1e-6f ? normalize(s) : V3{1, 0, 0};
    V3 u = cross(s, f);
    float ty = std::tan(kCameraFovY_deg * 3.14159265f / 360) * fraction, tx = ty * aspect;
    float d = 0.05f;
    for (int i = 0; i < 8; ++i) {
      V3 c{(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z};
      V3 v = c - target;
      float fc = dot(f, v);  // depth of the corner = distance + fc
      d = std::fmax(d, std::fabs(dot(u, v)) / ty - fc);
      d = std::fmax(d, std::fabs(dot(s, v)) / tx - fc);
      d = std::fmax(d, 0.05f - fc);  // the whole box well beyond the near plane
    }
    distance_m = d;
  }
};

}  // namespace demo
