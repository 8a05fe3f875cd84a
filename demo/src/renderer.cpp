#include "renderer.hpp"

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
out vec3 n_world;
void main() {
  n_world = mat3(model) * nrm;
  gl_Position = mvp * vec4(pos, 1.0);
})";
const char* kSolidFs = R"(#version 330 core
in vec3 n_world;
uniform vec4 colour;
out vec4 frag;
void main() {
  vec3 l = normalize(vec3(0.3, 1.0, 0.5));
  float d = max(dot(normalize(n_world), l), 0.0);
  float shade = 0.55 + 0.45 * d;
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

/// The child joint of each segment (the far end of its bone), -1 for none.
int child_of(int s) {
  switch (s) {
    case SH_SEGMENT_THUMB_METACARPAL: return SH_SEGMENT_THUMB_PROXIMAL;
    case SH_SEGMENT_THUMB_PROXIMAL: return SH_SEGMENT_THUMB_DISTAL;
    case SH_SEGMENT_THUMB_DISTAL: return SH_SEGMENT_THUMB_TIP;
    default: break;
  }
  if (s >= SH_SEGMENT_INDEX_METACARPAL && s <= SH_SEGMENT_LITTLE_TIP) {
    int k = (s - SH_SEGMENT_INDEX_METACARPAL) % 5;
    return k < 4 ? s + 1 : -1;
  }
  return -1;
}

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
  glGenVertexArrays(1, &box_vao_);
  glBindVertexArray(box_vao_);
  glGenBuffers(1, &box_vbo_);
  glBindBuffer(GL_ARRAY_BUFFER, box_vbo_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(v.size() * sizeof(float)), v.data(),
               GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 24, nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 24, reinterpret_cast<void*>(12));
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
  if (box_vbo_) glDeleteBuffers(1, &box_vbo_);
  if (line_vbo_) glDeleteBuffers(1, &line_vbo_);
  if (box_vao_) glDeleteVertexArrays(1, &box_vao_);
  if (line_vao_) glDeleteVertexArrays(1, &line_vao_);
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

void Renderer::draw_box_now(const M4& model, Rgba c) {
  glUseProgram(solid_prog_);
  M4 mvp = view_proj_ * model;
  glUniformMatrix4fv(glGetUniformLocation(solid_prog_, "mvp"), 1, GL_FALSE, mvp.m);
  glUniformMatrix4fv(glGetUniformLocation(solid_prog_, "model"), 1, GL_FALSE, model.m);
  glUniform4f(glGetUniformLocation(solid_prog_, "colour"), c.r, c.g, c.b, c.a);
  glBindVertexArray(box_vao_);
  glDrawArrays(GL_TRIANGLES, 0, 36);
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

void Renderer::hand(const sh_hand_pose& hp, bool flexed, bool ghost, const Rgba* flat) {
  for (int s = 0; s < SH_SEGMENT_COUNT; ++s) {
    const sh_pose& p = hp.segments[s];
    const uint32_t need = SH_POSE_ORIENTATION_VALID | SH_POSE_POSITION_VALID;
    if ((p.flags & need) != need) continue;
    V3 pos{p.position_m.x, p.position_m.y, p.position_m.z};
    M4 rot = rotation(p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w);
    M4 model;
    if (s == SH_SEGMENT_PALM) {
      model = translation(pos) * rot * scaling({0.082f, 0.024f, 0.085f});
    } else if (s == SH_SEGMENT_WRIST) {
      model = translation(pos) * rot * scaling({0.06f, 0.022f, 0.03f});
    } else {
      int c = child_of(s);
      if (c < 0) continue;  // tips: the distal bone reaches them
      const sh_pose& q = hp.segments[c];
      if (!(q.flags & SH_POSE_POSITION_VALID)) continue;
      V3 end{q.position_m.x, q.position_m.y, q.position_m.z};
      float len = length(end - pos);
      bool metacarpal = s == SH_SEGMENT_INDEX_METACARPAL || s == SH_SEGMENT_MIDDLE_METACARPAL ||
                        s == SH_SEGMENT_RING_METACARPAL || s == SH_SEGMENT_LITTLE_METACARPAL;
      if (metacarpal) continue;  // inside the palm solid
      float w = s <= SH_SEGMENT_THUMB_TIP ? 0.02f : 0.017f;
      model = translation((pos + end) * 0.5f) * rot * scaling({w, 0.015f, len});
    }
    if (ghost) {
      // Edges of the box, white and faint.
      const Rgba g{0.85f, 0.9f, 1.0f, 0.6f};
      V3 c[8];
      for (int i = 0; i < 8; ++i) {
        float x = (i & 1) ? 0.5f : -0.5f, y = (i & 2) ? 0.5f : -0.5f, z = (i & 4) ? 0.5f : -0.5f;
        c[i] = {model.at(0, 0) * x + model.at(0, 1) * y + model.at(0, 2) * z + model.at(0, 3),
                model.at(1, 0) * x + model.at(1, 1) * y + model.at(1, 2) * z + model.at(1, 3),
                model.at(2, 0) * x + model.at(2, 1) * y + model.at(2, 2) * z + model.at(2, 3)};
      }
      const int e[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                            {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
      for (const auto& ed : e) line(c[ed[0]], c[ed[1]], g);
      continue;
    }
    bool inferred = (p.flags & SH_POSE_INFERRED) || !(p.flags & SH_POSE_ORIENTATION_TRACKED);
    Rgba col = flexed ? kFlexed : inferred ? kInferred : kSkin;
    if (flexed && inferred) col = {0.45f, 0.75f, 0.50f, 1.0f};
    // Flat: above 1 / (the darkest shade, 0.55), so that the framebuffer clamps it to 1.
    if (flat) col = {flat->r * 1.9f, flat->g * 1.9f, flat->b * 1.9f, 1.0f};
    box(model, col);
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
