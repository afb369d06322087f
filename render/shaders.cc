#include "render/shaders.h"

#include <GL/glext.h>

namespace furrow {

namespace {

// All positions reach the shaders in pixels (origin top-left, y down); u_viewport maps them
// to clip space. Pixel (i, j) covers [i, i+1] x [j, j+1].
constexpr const char* kClipFromPixels = R"(
uniform vec2 u_viewport;
vec4 ClipFromPixels(vec2 p) {
  return vec4(p.x / u_viewport.x * 2.0 - 1.0, 1.0 - p.y / u_viewport.y * 2.0, 0.0, 1.0);
}
)";

// Triangles with per-vertex colour; coverage falls off across a line's width (analytic AA).
// Filled shapes carry a huge half-width, so they cover fully.
constexpr const char* kTriVertex = R"(
layout(location = 0) in vec2 a_pos;
layout(location = 1) in vec4 a_color;
layout(location = 2) in vec2 a_edge;  // (signed distance across the line in px, half-width)
out vec4 v_color;
out vec2 v_edge;
void main() {
  v_color = a_color;
  v_edge = a_edge;
  gl_Position = ClipFromPixels(a_pos);
}
)";
constexpr const char* kTriFragment = R"(
in vec4 v_color;
in vec2 v_edge;
out vec4 o_color;
void main() {
  float coverage = clamp(v_edge.y + 0.5 - abs(v_edge.x), 0.0, 1.0);
  if (coverage <= 0.0) discard;
  o_color = vec4(v_color.rgb, v_color.a * coverage);
}
)";

// Instanced disks: coverage from the distance to the rim, a thin darker outline ring.
constexpr const char* kDiskVertex = R"(
layout(location = 0) in vec2 a_corner;  // (+-1, +-1)
layout(location = 1) in vec4 a_disk;    // centre x, y, radius, outline width (px)
layout(location = 2) in vec4 a_fill;
layout(location = 3) in vec4 a_line;
out vec2 v_local;
flat out vec2 v_shape;
flat out vec4 v_fill;
flat out vec4 v_line;
void main() {
  float extent = a_disk.z + 0.75;  // coverage is 0 beyond r + 0.5
  v_local = a_corner * extent;
  v_shape = a_disk.zw;
  v_fill = a_fill;
  v_line = a_line;
  gl_Position = ClipFromPixels(a_disk.xy + v_local);
}
)";
constexpr const char* kDiskFragment = R"(
in vec2 v_local;
flat in vec2 v_shape;
flat in vec4 v_fill;
flat in vec4 v_line;
out vec4 o_color;
void main() {
  float d = length(v_local);
  float coverage = clamp(v_shape.x + 0.5 - d, 0.0, 1.0);
  if (coverage <= 0.0) discard;
  float inside = clamp(v_shape.x - v_shape.y + 0.5 - d, 0.0, 1.0);
  vec4 c = mix(v_line, v_fill, inside);
  o_color = vec4(c.rgb, c.a * coverage);
}
)";

// Instanced arrows: signed distance to a shaft rectangle united with a triangular head.
constexpr const char* kArrowVertex = R"(
layout(location = 0) in vec2 a_corner;
layout(location = 1) in vec4 a_vec;    // origin x, y, vector x, y (px)
layout(location = 2) in vec4 a_shape;  // shaft half-width, head length, head half-width
layout(location = 3) in vec4 a_color;
out vec2 v_local;
flat out vec4 v_shape;
flat out vec4 v_color;
void main() {
  float len = length(a_vec.zw);
  vec2 dir = a_vec.zw / len;
  vec2 nrm = vec2(-dir.y, dir.x);
  float half_w = max(a_shape.x, a_shape.z) + 0.75;  // coverage is 0 beyond 0.5 px out
  float u = mix(-0.75, len + 0.75, 0.5 * (a_corner.x + 1.0));
  float v = a_corner.y * half_w;
  v_local = vec2(u, v);
  v_shape = vec4(a_shape.xyz, len);
  v_color = a_color;
  gl_Position = ClipFromPixels(a_vec.xy + dir * u + nrm * v);
}
)";
constexpr const char* kArrowFragment = R"(
in vec2 v_local;
flat in vec4 v_shape;
flat in vec4 v_color;
out vec4 o_color;
void main() {
  float shaft_hw = v_shape.x, head_len = v_shape.y, head_hw = v_shape.z, len = v_shape.w;
  float u = v_local.x, v = abs(v_local.y);
  float base = len - head_len;
  float shaft = max(max(v - shaft_hw, -u), u - (base + 0.5));
  float slope = (v * head_len - head_hw * (len - u)) / sqrt(head_len * head_len + head_hw * head_hw);
  float head = max(slope, base - u);
  float d = min(shaft, head);
  float coverage = clamp(0.5 - d, 0.0, 1.0);
  if (coverage <= 0.0) discard;
  o_color = vec4(v_color.rgb, v_color.a * coverage);
}
)";

// Textured quads: mode 0 = glyph coverage (R8) times the vertex colour, mode 1 = RGBA image,
// mode 2 = premultiplied RGBA image.
constexpr const char* kTexVertex = R"(
layout(location = 0) in vec2 a_pos;
layout(location = 1) in vec2 a_uv;
layout(location = 2) in vec4 a_color;
out vec2 v_uv;
out vec4 v_color;
void main() {
  v_uv = a_uv;
  v_color = a_color;
  gl_Position = ClipFromPixels(a_pos);
}
)";
constexpr const char* kTexFragment = R"(
uniform sampler2D u_tex;
uniform int u_mode;
in vec2 v_uv;
in vec4 v_color;
out vec4 o_color;
void main() {
  vec4 t = texture(u_tex, v_uv);
  if (u_mode == 0) {
    o_color = vec4(v_color.rgb, v_color.a * t.r);
  } else if (u_mode == 1) {
    o_color = vec4(t.rgb, t.a * v_color.a);
  } else {  // premultiplied texels (filtered without dark fringes), blended as such
    o_color = t * v_color.a;
  }
  if (o_color.a <= 0.0) discard;
}
)";

GLuint Compile(GLenum type, const std::string& body, std::string* error) {
  const std::string src = std::string("#version 330 core\n") + kClipFromPixels + body;
  GLuint s = glCreateShader(type);
  const char* p = src.c_str();
  glShaderSource(s, 1, &p, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    *error = std::string("shader compile failed: ") + log;
    glDeleteShader(s);
    return 0;
  }
  return s;
}

GLuint Link(const char* vs, const char* fs, std::string* error) {
  GLuint v = Compile(GL_VERTEX_SHADER, vs, error);
  if (!v) return 0;
  GLuint f = Compile(GL_FRAGMENT_SHADER, fs, error);
  if (!f) return 0;
  GLuint p = glCreateProgram();
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    *error = std::string("shader link failed: ") + log;
    return 0;
  }
  return p;
}

}  // namespace

GLuint BuildProgram(ShaderProgram which, std::string* error) {
  switch (which) {
    case ShaderProgram::kTriangles:
      return Link(kTriVertex, kTriFragment, error);
    case ShaderProgram::kDisks:
      return Link(kDiskVertex, kDiskFragment, error);
    case ShaderProgram::kArrows:
      return Link(kArrowVertex, kArrowFragment, error);
    case ShaderProgram::kTextured:
      return Link(kTexVertex, kTexFragment, error);
  }
  return 0;
}

}  // namespace furrow
