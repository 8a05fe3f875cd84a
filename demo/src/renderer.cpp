#include "renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "gl.hpp"

namespace demo {

namespace {

const char* kSolidVs = R"(#version 330 core
layout(location = 0) in vec3 pos;
layout(location = 1) in vec3 nrm;
uniform mat4 mvp;
uniform mat4 model;
// capsule = 1: pos is on the unit capsule side (xy on the unit circle, z = 0 or 1); the cone
// tangent to spheres of radius r0 at z = 0 and r1 at z = len (radii_len = r0, r1, len).
uniform int capsule;
uniform vec3 radii_len;
out vec3 n_world;
void main() {
  vec3 p = pos;
  vec3 n = nrm;
  if (capsule == 1) {
    float r0 = radii_len.x, r1 = radii_len.y, len = radii_len.z;
    float s = clamp((r0 - r1) / len, -0.99, 0.99), c = sqrt(1.0 - s * s);
    float r = mix(r0, r1, pos.z);
    p = vec3(pos.xy * (r * c), pos.z * len + r * s);
    n = vec3(pos.xy * c, s);
  }
  n_world = mat3(model) * n;
  gl_Position = mvp * vec4(p, 1.0);
})";
// Lit: ambient + a key light + a faint fill, one factor on the colour (hues stay the same).
const char* kSolidFs = R"(#version 330 core
in vec3 n_world;
uniform vec4 colour;
uniform int lit;
out vec4 frag;
void main() {
  if (lit == 0) {
    frag = colour;
    return;
  }
  vec3 n = normalize(n_world);
  float key = max(dot(n, normalize(vec3(0.3, 1.0, 0.5))), 0.0);
  float fill = max(dot(n, normalize(vec3(-0.6, -0.2, 0.8))), 0.0);
  float shade = min(0.52 + 0.40 * key + 0.12 * fill, 1.0);
  frag = vec4(colour.rgb * shade, colour.a);
})";
const char* kLineVs = R"(#version 330 core
layout(location = 0) in vec3 pos;
layout(location = 1) in vec4 col;
uniform mat4 vp;
out vec4 c;
void main() { c = col; gl_Position = vp * vec4(pos, 1.0); })";
const char* kLineFs = R"(#version 330 core
in vec4 c;
out vec4 frag;
void main() { frag = c; })";

unsigned compile(const char* vs, const char* fs) {
  auto stage = [](GLenum type, const char* src) {
    GLuint s = glCreateShader(type);
    glShaderSource(s, 1, &src, nullptr);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[1024];
      glGetShaderInfoLog(s, sizeof log, nullptr, log);
      std::fprintf(stderr, "demo: shader: %s\n", log);
    }
    return s;
  };
  GLuint p = glCreateProgram();
  GLuint a = stage(GL_VERTEX_SHADER, vs), b = stage(GL_FRAGMENT_SHADER, fs);
  glAttachShader(p, a);
  glAttachShader(p, b);
  glLinkProgram(p);
  glDeleteShader(a);
  glDeleteShader(b);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  return ok ? p : 0;
}

/// A VAO of a static pos + normal triangle mesh.
void static_mesh(const std::vector<float>& v, unsigned* vao, unsigned* vbo) {
  glGenVertexArrays(1, vao);
  glBindVertexArray(*vao);
  glGenBuffers(1, vbo);
  glBindBuffer(GL_ARRAY_BUFFER, *vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(v.size() * sizeof(float)),
               v.empty() ? nullptr : v.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 24, nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 24, reinterpret_cast<void*>(12));
}

V3 at(const sh_pose& p) { return {p.position_m.x, p.position_m.y, p.position_m.z}; }

}  // namespace

bool Renderer::init() {
  solid_prog_ = compile(kSolidVs, kSolidFs);
  line_prog_ = compile(kLineVs, kLineFs);
  if (!solid_prog_ || !line_prog_) return false;
  // Unit cube [-0.5, 0.5]^3 with face normals, 36 vertices.
  std::vector<float> v;
  const float n[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const auto& f : n) {
    V3 nn{f[0], f[1], f[2]};
    V3 u = std::fabs(nn.x) > 0.5f ? V3{0, 1, 0} : V3{1, 0, 0};
    V3 w = cross(nn, u);
    V3 c = nn * 0.5f;
    V3 corners[4] = {c - u * 0.5f - w * 0.5f, c + u * 0.5f - w * 0.5f, c + u * 0.5f + w * 0.5f,
                     c - u * 0.5f + w * 0.5f};
    int order[6] = {0, 1, 2, 0, 2, 3};
    for (int i : order) {
      V3 p = corners[i];
      v.insert(v.end(), {p.x, p.y, p.z, nn.x, nn.y, nn.z});
    }
  }
  static_mesh(v, &box_vao_, &box_vbo_);
  // The hand's unit meshes, once; the palm plate's buffer, sized for the largest plate.
  std::vector<float> sphere = unit_sphere_mesh(20, 12), side = unit_capsule_side_mesh(20);
  sphere_count_ = static_cast<int>(sphere.size() / 6);
  capsule_count_ = static_cast<int>(side.size() / 6);
  static_mesh(sphere, &sphere_vao_, &sphere_vbo_);
  static_mesh(side, &capsule_vao_, &capsule_vbo_);
  palm_scratch_.assign(static_cast<size_t>(kPalmMaxVertices) * 6, 0.0f);
  static_mesh(palm_scratch_, &palm_vao_, &palm_vbo_);
  u_.mvp = glGetUniformLocation(solid_prog_, "mvp");
  u_.model = glGetUniformLocation(solid_prog_, "model");
  u_.colour = glGetUniformLocation(solid_prog_, "colour");
  u_.lit = glGetUniformLocation(solid_prog_, "lit");
  u_.capsule = glGetUniformLocation(solid_prog_, "capsule");
  u_.radii_len = glGetUniformLocation(solid_prog_, "radii_len");
  glGenVertexArrays(1, &line_vao_);
  glBindVertexArray(line_vao_);
  glGenBuffers(1, &line_vbo_);
  glBindBuffer(GL_ARRAY_BUFFER, line_vbo_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 28, nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, 28, reinterpret_cast<void*>(12));
  glBindVertexArray(0);
  return true;
}

Renderer::~Renderer() {
  for (unsigned* b : {&box_vbo_, &line_vbo_, &sphere_vbo_, &capsule_vbo_, &palm_vbo_})
    if (*b) glDeleteBuffers(1, b);
  for (unsigned* a : {&box_vao_, &line_vao_, &sphere_vao_, &capsule_vao_, &palm_vao_})
    if (*a) glDeleteVertexArrays(1, a);
  if (solid_prog_) glDeleteProgram(solid_prog_);
  if (line_prog_) glDeleteProgram(line_prog_);
}

void Renderer::begin(int x, int y, int w, int h, const OrbitCamera& camera, bool clear) {
  glViewport(x, y, w, h);
  glEnable(GL_SCISSOR_TEST);
  glScissor(x, y, w, h);
  if (clear) {
    glClearColor(0.11f, 0.12f, 0.15f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  }
  glDisable(GL_SCISSOR_TEST);
  glEnable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  view_proj_ =
      camera.projection(static_cast<float>(w) / static_cast<float>(h > 0 ? h : 1)) * camera.view();
}

void Renderer::draw_solid(unsigned vao, int count, const M4& model, Rgba c, bool lit, bool capsule,
                          V3 radii_len) {
  glUseProgram(solid_prog_);
  M4 mvp = view_proj_ * model;
  glUniformMatrix4fv(u_.mvp, 1, GL_FALSE, mvp.m);
  glUniformMatrix4fv(u_.model, 1, GL_FALSE, model.m);
  glUniform4f(u_.colour, c.r, c.g, c.b, c.a);
  glUniform1i(u_.lit, lit ? 1 : 0);
  glUniform1i(u_.capsule, capsule ? 1 : 0);
  glUniform3f(u_.radii_len, radii_len.x, radii_len.y, radii_len.z);
  glBindVertexArray(vao);
  glDrawArrays(GL_TRIANGLES, 0, count);
}

void Renderer::draw_box_now(const M4& model, Rgba c) {
  draw_solid(box_vao_, 36, model, c, true, false);
}

void Renderer::box(const M4& model, Rgba c) {
  if (c.a < 1.0f) {
    translucent_.push_back({model, c});
  } else {
    draw_box_now(model, c);
  }
}

void Renderer::line(V3 a, V3 b, Rgba c) {
  lines_.insert(lines_.end(),
                {a.x, a.y, a.z, c.r, c.g, c.b, c.a, b.x, b.y, b.z, c.r, c.g, c.b, c.a});
}

void Renderer::grid_and_axes() {
  const Rgba g{0.32f, 0.34f, 0.38f, 1.0f};
  for (int i = -10; i <= 10; ++i) {  // 2 m x 2 m floor grid, 0.1 m spacing, at y = 0
    float s = static_cast<float>(i) * 0.1f;
    line({s, 0, -1}, {s, 0, 1}, g);
    line({-1, 0, s}, {1, 0, s}, g);
  }
  line({0, 0, 0}, {0.3f, 0, 0}, {0.9f, 0.2f, 0.2f, 1});
  line({0, 0, 0}, {0, 0.3f, 0}, {0.2f, 0.9f, 0.2f, 1});
  line({0, 0, 0}, {0, 0, 0.3f}, {0.3f, 0.4f, 1.0f, 1});
}

void Renderer::cube(V3 centre, float edge, Rgba c) {
  box(translation(centre) * scaling({edge, edge, edge}), c);
}

Rgba segment_colour(uint32_t flags, bool flexed) {
  if (flags & SH_POSE_STALE) return kStale;
  bool inferred = (flags & SH_POSE_INFERRED) || !(flags & SH_POSE_ORIENTATION_TRACKED);
  if (flexed) return inferred ? kFlexedInferred : kFlexed;
  return inferred ? kInferred : kSkin;
}

void Renderer::hand(const sh_hand_pose& hp, HandLook look, bool flexed, Rgba mask_colour) {
  if (look == HandLook::Ghost) {
    hand_wire(hp);
    return;
  }
  const bool lit = look == HandLook::Solid;
  auto colour_of = [&](int s) {
    return lit ? segment_colour(hp.segments[s].flags, flexed) : mask_colour;
  };
  glDisable(GL_BLEND);
  PalmOutline palm;
  bool plate = false;
  if (palm_outline(hp, &palm)) {
    int n = palm_plate_mesh(palm, palm_scratch_.data(), static_cast<int>(palm_scratch_.size()));
    if (n > 0) {
      plate = true;
      glBindBuffer(GL_ARRAY_BUFFER, palm_vbo_);
      glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(n) * 6 * sizeof(float),
                      palm_scratch_.data());
      draw_solid(palm_vao_, n, palm.palm_to_world, colour_of(SH_SEGMENT_PALM), lit, false);
    }
  }
  for (int s = 0; s < SH_SEGMENT_COUNT; ++s) {
    if (!joint_drawn(hp, s)) continue;
    V3 a = at(hp.segments[s]);
    float r0 = joint_radius_m(s);
    if (!plate || (s != SH_SEGMENT_PALM && s != SH_SEGMENT_WRIST))  // else inside the plate
      draw_solid(sphere_vao_, sphere_count_, translation(a) * scaling({r0, r0, r0}), colour_of(s),
                 lit, false);
    int c = bone_child(s);
    if (c < 0 || !joint_drawn(hp, c)) continue;
    V3 d = at(hp.segments[c]) - a;
    float len = length(d);
    if (len < 1e-5f) continue;
    draw_solid(capsule_vao_, capsule_count_, frame_along_z(a, d * (1.0f / len)), colour_of(s), lit,
               true, {r0, joint_radius_m(c), len});
  }
}

void Renderer::capsule_wire(V3 a, V3 b, float r0, float r1, bool round_tip) {
  constexpr int kRing = 14;
  constexpr float kPi = 3.14159265f;
  V3 d = b - a;
  float len = length(d);
  if (len < 1e-5f) return;
  M4 f = frame_along_z(a, d * (1.0f / len));
  auto side = [&](float t, int k) {
    float ang = 2 * kPi * static_cast<float>(k) / kRing;
    return transform_point(f, capsule_side_point(r0, r1, len, t, std::cos(ang), std::sin(ang)));
  };
  for (float t : {0.0f, 0.5f, 1.0f}) {
    for (int k = 0; k < kRing; ++k) line(side(t, k), side(t, k + 1), kGhost);
  }
  for (int k = 0; k < kRing; k += kRing / 4) line(side(0, k), side(1, k), kGhost);
  if (!round_tip) return;
  // Two half circles over the fingertip's sphere.
  float s = std::clamp((r0 - r1) / len, -0.99f, 0.99f), tilt = std::asin(s);
  for (int plane = 0; plane < 2; ++plane) {
    V3 prev{};
    for (int k = 0; k <= 8; ++k) {
      float beta = tilt + (kPi - 2 * tilt) * static_cast<float>(k) / 8;  // from +radial over +z
      float radial = std::cos(beta) * r1, axial = std::sin(beta) * r1;
      V3 local = plane == 0 ? V3{radial, 0, len + axial} : V3{0, radial, len + axial};
      V3 p = transform_point(f, local);
      if (k > 0) line(prev, p, kGhost);
      prev = p;
    }
  }
}

void Renderer::hand_wire(const sh_hand_pose& hp) {
  for (int s = 0; s < SH_SEGMENT_COUNT; ++s) {
    int c = bone_child(s);
    if (c < 0 || is_finger_metacarpal(s) || !joint_drawn(hp, s) || !joint_drawn(hp, c)) continue;
    capsule_wire(at(hp.segments[s]), at(hp.segments[c]), joint_radius_m(s), joint_radius_m(c),
                 bone_child(c) < 0);
  }
  PalmOutline palm;
  if (!palm_outline(hp, &palm)) return;
  const int ring = palm_ring_size(palm);
  constexpr float kLat[3] = {-1.0f, 0.0f, 1.0f};  // radians: under the edge, round it, over it
  for (float lat : kLat) {
    for (int k = 0; k < ring; ++k) {
      V3 p = palm_surface_point(palm, k, lat, nullptr),
         q = palm_surface_point(palm, (k + 1) % ring, lat, nullptr);
      line(transform_point(palm.palm_to_world, p), transform_point(palm.palm_to_world, q), kGhost);
    }
  }
}

void Renderer::flush() {
  if (!lines_.empty()) {
    glUseProgram(line_prog_);
    glUniformMatrix4fv(glGetUniformLocation(line_prog_, "vp"), 1, GL_FALSE, view_proj_.m);
    glBindVertexArray(line_vao_);
    glBindBuffer(GL_ARRAY_BUFFER, line_vbo_);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(lines_.size() * sizeof(float)),
                 lines_.data(), GL_STREAM_DRAW);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(lines_.size() / 7));
    lines_.clear();
  }
  if (!translucent_.empty()) {
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    for (const auto& t : translucent_) draw_box_now(t.model, t.c);
    glDepthMask(GL_TRUE);
    translucent_.clear();
  }
  glDisable(GL_BLEND);
  glBindVertexArray(0);
}

}  // namespace demo
