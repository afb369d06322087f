#include "render/renderer.h"

#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "render/colormap.h"
#include "render/ticks.h"

namespace furrow {

std::string DefaultFontPath() {
  if (const char* env = std::getenv("FURROW_FONT"); env && *env) return env;
  return FURROW_FONT_PATH;
}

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

bool Finite(double a) { return std::isfinite(a); }

Rgba Darker(Rgba c, float f) { return {c.r * f, c.g * f, c.b * f, c.a}; }

constexpr Rgba kInk = {0.1f, 0.1f, 0.12f, 1.0f};
constexpr Rgba kGridLine = {0.88f, 0.88f, 0.88f, 1.0f};
constexpr Rgba kWhite = {1.0f, 1.0f, 1.0f, 1.0f};
// Chart series colours when the frame gives none (Okabe-Ito: blue, vermillion, green, ...).
constexpr Rgba kPalette[] = {{0.0f, 0.447f, 0.698f, 1.0f},   {0.835f, 0.369f, 0.0f, 1.0f},
                             {0.0f, 0.62f, 0.451f, 1.0f},    {0.8f, 0.475f, 0.655f, 1.0f},
                             {0.337f, 0.706f, 0.914f, 1.0f}, {0.902f, 0.624f, 0.0f, 1.0f}};

// "100 mm", "0.5 m", "2 mm": a length for the scale bar, in mm below a metre.
std::string LengthLabel(double metres) {
  char buf[64];
  if (metres < 1.0) {
    const double mm = metres * 1e3;
    std::snprintf(buf, sizeof buf, "%g mm", std::round(mm * 1000.0) / 1000.0);
  } else {
    std::snprintf(buf, sizeof buf, "%g m", metres);
  }
  return buf;
}

// Iso-line of a cell-centred field by marching squares; segments in world metres.
void ContourSegments(const ScalarGrid& g, double level, bool log_space,
                     std::vector<std::array<double, 4>>* out) {
  auto value = [&](int i, int j) {
    double v = g.values[static_cast<size_t>(j) * g.nx + i];
    if (log_space) v = v > 0.0 ? std::log10(v) : NAN;
    return v;
  };
  if (log_space) level = level > 0.0 ? std::log10(level) : NAN;
  if (!std::isfinite(level)) return;
  auto cx = [&](double i) { return g.x0 + (i + 0.5) * g.cell_w; };
  auto cy = [&](double j) { return g.y0 + (j + 0.5) * g.cell_h; };
  for (int j = 0; j + 1 < g.ny; ++j) {
    for (int i = 0; i + 1 < g.nx; ++i) {
      // Corners counter-clockwise from the lower left.
      const double v[4] = {value(i, j), value(i + 1, j), value(i + 1, j + 1), value(i, j + 1)};
      if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]) ||
          !std::isfinite(v[3])) {
        continue;
      }
      int code = 0;
      for (int k = 0; k < 4; ++k) code |= (v[k] > level ? 1 : 0) << k;
      if (code == 0 || code == 15) continue;
      const double px[4] = {cx(i), cx(i + 1), cx(i + 1), cx(i)};
      const double py[4] = {cy(j), cy(j), cy(j + 1), cy(j + 1)};
      // Crossing on edge k (between corner k and k+1).
      auto cross = [&](int k, double* x, double* y) {
        const int a = k, b = (k + 1) % 4;
        const double t = (level - v[a]) / (v[b] - v[a]);
        *x = px[a] + t * (px[b] - px[a]);
        *y = py[a] + t * (py[b] - py[a]);
      };
      std::vector<int> edges;
      for (int k = 0; k < 4; ++k) {
        const bool a = (code >> k) & 1, b = (code >> ((k + 1) % 4)) & 1;
        if (a != b) edges.push_back(k);
      }
      if (edges.size() == 2) {
        double x0, y0, x1, y1;
        cross(edges[0], &x0, &y0);
        cross(edges[1], &x1, &y1);
        out->push_back({x0, y0, x1, y1});
      } else if (edges.size() == 4) {
        // Saddle: the centre's value decides which corners connect.
        const bool centre_above = (v[0] + v[1] + v[2] + v[3]) * 0.25 > level;
        const bool corner0_above = code & 1;
        double x[4], y[4];
        for (int k = 0; k < 4; ++k) cross(k, &x[k], &y[k]);
        if (centre_above == corner0_above) {
          out->push_back({x[0], y[0], x[1], y[1]});
          out->push_back({x[2], y[2], x[3], y[3]});
        } else {
          out->push_back({x[3], y[3], x[0], y[0]});
          out->push_back({x[1], y[1], x[2], y[2]});
        }
      }
    }
  }
}

std::string ValidateFrame(const Frame& f) {
  const WorldRect& w = f.world;
  if (!Finite(w.x0) || !Finite(w.y0) || !Finite(w.x1) || !Finite(w.y1)) {
    return "frame.world has a non-finite coordinate: give the world rectangle in metres";
  }
  if (!(w.Width() > 0.0) || !(w.Height() > 0.0)) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "frame.world is %g m x %g m: its width and height must be > 0 "
                  "(x1 > x0, y1 > y0, in metres)",
                  w.Width(), w.Height());
    return buf;
  }
  if (f.grid) {
    const ScalarGrid& g = *f.grid;
    if (g.nx <= 0 || g.ny <= 0 || g.nx > 8192 || g.ny > 8192) {
      return "frame.grid: nx and ny must be in [1, 8192] (got " + std::to_string(g.nx) + " x " +
             std::to_string(g.ny) + ")";
    }
    if (g.values.size() != static_cast<size_t>(g.nx) * g.ny) {
      return "frame.grid: values has " + std::to_string(g.values.size()) +
             " entries, nx * ny = " + std::to_string(static_cast<size_t>(g.nx) * g.ny);
    }
    if (!(g.cell_w > 0.0) || !(g.cell_h > 0.0) || !Finite(g.cell_w) || !Finite(g.cell_h) ||
        !Finite(g.x0) || !Finite(g.y0)) {
      return "frame.grid: cell_w and cell_h must be finite and > 0, x0 and y0 finite";
    }
  }
  if (f.chart) {
    for (const ChartSeries& s : f.chart->series) {
      if (s.x.size() != s.y.size()) {
        return "frame.chart: series '" + s.label + "' has " + std::to_string(s.x.size()) +
               " x values and " + std::to_string(s.y.size()) + " y values";
      }
    }
  }
  if (!Finite(f.arrows.scale) || f.arrows.scale < 0.0) {
    return "frame.arrows.scale must be finite and >= 0";
  }
  if (!Finite(f.arrows.legend_length) || !Finite(f.arrows.legend_unit_factor)) {
    return "frame.arrows.legend_length and legend_unit_factor must be finite";
  }
  if (!Finite(f.circle_alpha)) return "frame.circle_alpha must be finite (0..1)";
  if (f.grid && !Finite(f.grid->opacity)) return "frame.grid.opacity must be finite (0..1)";
  if (f.chart && (!Finite(f.chart->inset_width) || !Finite(f.chart->inset_height))) {
    return "frame.chart.inset_width and inset_height must be finite (fractions of the plot)";
  }
  for (const Polyline& p : f.polylines) {
    if (!Finite(p.width_px) || p.width_px < 0.0) {
      return "frame.polylines: width_px must be finite and >= 0 (line '" + p.label + "')";
    }
  }
  for (const TextItem& t : f.texts) {
    if (!Finite(t.size) || t.size <= 0.0) {
      return "frame.texts: size must be finite and > 0 (text '" + t.text + "')";
    }
  }
  return "";
}

}  // namespace

struct Renderer::Impl {
  OSMesaContext context = nullptr;
  std::vector<uint8_t> buffer;  // OSMesa's colour buffer, row 0 = top
  std::unique_ptr<Font> font;
  int width = 0, height = 0;

  GLuint prog_tri = 0, prog_disk = 0, prog_arrow = 0, prog_tex = 0;
  GLuint vao_tri = 0, vao_disk = 0, vao_arrow = 0, vao_tex = 0;
  GLuint vbo_tri = 0, vbo_corner = 0, vbo_disk = 0, vbo_arrow = 0, vbo_tex = 0;
  GLuint atlas_tex = 0, grid_tex = 0;
  uint64_t atlas_generation = ~uint64_t{0};

  std::vector<float> tri, disks, arrows, text;
  const Layout* L = nullptr;
  RenderStats* stats = nullptr;

  ~Impl() {
    if (context) OSMesaDestroyContext(context);
  }

  std::string Init() {
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0,
                           OSMESA_STENCIL_BITS, 0, OSMESA_ACCUM_BITS, 0,
                           OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
    context = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!context) return "OSMesa could not create a GL 3.3 core context (is libosmesa6 installed?)";
    buffer.assign(static_cast<size_t>(width) * height * 4, 0);
    if (!MakeCurrent()) return "OSMesaMakeCurrent failed";
    std::string error;
    if (!(prog_tri = Link(kTriVertex, kTriFragment, &error))) return error;
    if (!(prog_disk = Link(kDiskVertex, kDiskFragment, &error))) return error;
    if (!(prog_arrow = Link(kArrowVertex, kArrowFragment, &error))) return error;
    if (!(prog_tex = Link(kTexVertex, kTexFragment, &error))) return error;

    const float corners[12] = {-1, -1, 1, -1, 1, 1, -1, -1, 1, 1, -1, 1};
    glGenBuffers(1, &vbo_corner);
    glBindBuffer(GL_ARRAY_BUFFER, vbo_corner);
    glBufferData(GL_ARRAY_BUFFER, sizeof corners, corners, GL_STATIC_DRAW);

    auto attrib = [](GLuint loc, int n, int stride_floats, int offset_floats, bool instanced) {
      glEnableVertexAttribArray(loc);
      glVertexAttribPointer(loc, n, GL_FLOAT, GL_FALSE, stride_floats * sizeof(float),
                            reinterpret_cast<void*>(offset_floats * sizeof(float)));
      glVertexAttribDivisor(loc, instanced ? 1 : 0);
    };
    glGenVertexArrays(1, &vao_tri);
    glBindVertexArray(vao_tri);
    glGenBuffers(1, &vbo_tri);
    glBindBuffer(GL_ARRAY_BUFFER, vbo_tri);
    attrib(0, 2, 8, 0, false);
    attrib(1, 4, 8, 2, false);
    attrib(2, 2, 8, 6, false);

    for (auto [vao, vbo] : {std::pair{&vao_disk, &vbo_disk}, std::pair{&vao_arrow, &vbo_arrow}}) {
      glGenVertexArrays(1, vao);
      glBindVertexArray(*vao);
      glBindBuffer(GL_ARRAY_BUFFER, vbo_corner);
      attrib(0, 2, 2, 0, false);
      glGenBuffers(1, vbo);
      glBindBuffer(GL_ARRAY_BUFFER, *vbo);
      attrib(1, 4, 12, 0, true);
      attrib(2, 4, 12, 4, true);
      attrib(3, 4, 12, 8, true);
    }

    glGenVertexArrays(1, &vao_tex);
    glBindVertexArray(vao_tex);
    glGenBuffers(1, &vbo_tex);
    glBindBuffer(GL_ARRAY_BUFFER, vbo_tex);
    attrib(0, 2, 8, 0, false);
    attrib(1, 2, 8, 2, false);
    attrib(2, 4, 8, 4, false);

    for (GLuint* t : {&atlas_tex, &grid_tex}) {
      glGenTextures(1, t);
      glBindTexture(GL_TEXTURE_2D, *t);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    }
    glBindTexture(GL_TEXTURE_2D, atlas_tex);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, Font::kAtlasSize, Font::kAtlasSize, 0, GL_RED,
                 GL_UNSIGNED_BYTE, nullptr);
    if (glGetError() != GL_NO_ERROR) return "GL set-up failed";
    return "";
  }

  bool MakeCurrent() {
    if (!OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, width, height)) return false;
    OSMesaPixelStore(OSMESA_Y_UP, 0);  // row 0 of the buffer is the top of the picture
    return true;
  }

  // --- batches ---------------------------------------------------------------------------
  void Vertex(double x, double y, const Rgba& c, double across, double half_width) {
    tri.insert(tri.end(), {static_cast<float>(x), static_cast<float>(y), c.r, c.g, c.b, c.a,
                           static_cast<float>(across), static_cast<float>(half_width)});
  }
  void Rect(double x, double y, double w, double h, const Rgba& c) {
    Vertex(x, y, c, 0, 1e4);
    Vertex(x + w, y, c, 0, 1e4);
    Vertex(x + w, y + h, c, 0, 1e4);
    Vertex(x, y, c, 0, 1e4);
    Vertex(x + w, y + h, c, 0, 1e4);
    Vertex(x, y + h, c, 0, 1e4);
  }
  void Triangle(double x0, double y0, double x1, double y1, double x2, double y2, const Rgba& c) {
    Vertex(x0, y0, c, 0, 1e4);
    Vertex(x1, y1, c, 0, 1e4);
    Vertex(x2, y2, c, 0, 1e4);
  }
  // A line of the given width (px) with analytic AA across it; `cap` extends both ends.
  void Line(double x0, double y0, double x1, double y1, double width, const Rgba& c, double cap) {
    double dx = x1 - x0, dy = y1 - y0;
    const double len = std::hypot(dx, dy);
    if (!(len > 1e-9)) return;
    dx /= len;
    dy /= len;
    const double hw = 0.5 * width, e = hw + 1.0;
    const double nx = -dy * e, ny = dx * e;
    const double ax = x0 - dx * cap, ay = y0 - dy * cap, bx = x1 + dx * cap, by = y1 + dy * cap;
    Vertex(ax + nx, ay + ny, c, e, hw);
    Vertex(bx + nx, by + ny, c, e, hw);
    Vertex(bx - nx, by - ny, c, -e, hw);
    Vertex(ax + nx, ay + ny, c, e, hw);
    Vertex(bx - nx, by - ny, c, -e, hw);
    Vertex(ax - nx, ay - ny, c, -e, hw);
  }
  // A polyline (px), solid or dashed (dash and gap in px along the line).
  void Path(const std::vector<std::array<double, 2>>& p, double width, const Rgba& c,
            bool dashed) {
    if (!dashed) {
      for (size_t i = 0; i + 1 < p.size(); ++i) {
        Line(p[i][0], p[i][1], p[i + 1][0], p[i + 1][1], width, c, 0.5 * width);
      }
      return;
    }
    const double dash = std::max(4.0, 4.0 * width), gap = std::max(3.0, 2.5 * width);
    double phase = 0.0;  // distance into the current dash+gap period
    for (size_t i = 0; i + 1 < p.size(); ++i) {
      const double x0 = p[i][0], y0 = p[i][1], x1 = p[i + 1][0], y1 = p[i + 1][1];
      const double len = std::hypot(x1 - x0, y1 - y0);
      double s = 0.0;
      while (s < len) {
        const bool on = phase < dash;
        const double step = std::min(len - s, on ? dash - phase : dash + gap - phase);
        if (on) {
          const double a = s / len, b = (s + step) / len;
          Line(x0 + a * (x1 - x0), y0 + a * (y1 - y0), x0 + b * (x1 - x0), y0 + b * (y1 - y0),
               width, c, 0.0);
        }
        s += step;
        phase += step;
        if (phase >= dash + gap) phase = 0.0;
      }
    }
  }

  void TexVertex(double x, double y, double u, double v, const Rgba& c) {
    text.insert(text.end(), {static_cast<float>(x), static_cast<float>(y), static_cast<float>(u),
                             static_cast<float>(v), c.r, c.g, c.b, c.a});
  }

  // Text with its baseline starting at (x, y); rotated = reading upwards (for y-axis titles).
  // Returns the advance in px.
  double Text(const std::string& s, double x, double y, int px, const Rgba& c,
              bool rotated = false) {
    x = std::round(x);
    y = std::round(y);
    const double inv = 1.0 / Font::kAtlasSize;
    int pen = 0;
    uint32_t prev = 0;
    for (uint32_t cp : DecodeUtf8(s)) {
      pen += font->Kerning(prev, cp, px);
      prev = cp;
      const Font::Glyph* g = font->Get(cp, px);
      if (!g) continue;
      if (g->width > 0) {
        const double u0 = g->atlas_x * inv, v0 = g->atlas_y * inv;
        const double u1 = (g->atlas_x + g->width) * inv, v1 = (g->atlas_y + g->height) * inv;
        // Local glyph box: along the baseline [l0, l1], below it [t0, t1] (screen y down).
        const double l0 = pen + g->left, l1 = l0 + g->width;
        const double t0 = -g->top, t1 = t0 + g->height;
        auto put = [&](double l, double t, double u, double v) {
          if (rotated) TexVertex(x + t, y - l, u, v, c);
          else TexVertex(x + l, y + t, u, v, c);
        };
        put(l0, t0, u0, v0);
        put(l1, t0, u1, v0);
        put(l1, t1, u1, v1);
        put(l0, t0, u0, v0);
        put(l1, t1, u1, v1);
        put(l0, t1, u0, v1);
      }
      pen += g->advance;
    }
    return pen;
  }
  // Text with a light halo, legible on top of grains.
  void HaloText(const std::string& s, double x, double y, int px, const Rgba& c) {
    const Rgba halo = {1.0f, 1.0f, 1.0f, 0.75f};
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx || dy) Text(s, x + dx, y + dy, px, halo);
      }
    }
    Text(s, x, y, px, c);
  }

  void SetViewport(GLuint prog) {
    glUseProgram(prog);
    glUniform2f(glGetUniformLocation(prog, "u_viewport"), static_cast<float>(width),
                static_cast<float>(height));
  }

  void FlushTri() {
    if (tri.empty()) return;
    SetViewport(prog_tri);
    glBindVertexArray(vao_tri);
    glBindBuffer(GL_ARRAY_BUFFER, vbo_tri);
    glBufferData(GL_ARRAY_BUFFER, tri.size() * sizeof(float), tri.data(), GL_STREAM_DRAW);
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(tri.size() / 8));
    tri.clear();
  }
  void FlushInstanced(std::vector<float>* data, GLuint prog, GLuint vao, GLuint vbo) {
    if (data->empty()) return;
    SetViewport(prog);
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBufferData(GL_ARRAY_BUFFER, data->size() * sizeof(float), data->data(), GL_STREAM_DRAW);
    glDrawArraysInstanced(GL_TRIANGLES, 0, 6, static_cast<GLsizei>(data->size() / 12));
    data->clear();
  }
  void FlushText() {
    if (text.empty()) return;
    if (atlas_generation != font->generation()) {
      glBindTexture(GL_TEXTURE_2D, atlas_tex);
      glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
      glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, Font::kAtlasSize, Font::kAtlasSize, GL_RED,
                      GL_UNSIGNED_BYTE, font->atlas());
      atlas_generation = font->generation();
    }
    DrawTextured(atlas_tex, 0);
  }
  void DrawTextured(GLuint tex, int mode) {
    SetViewport(prog_tex);
    glUniform1i(glGetUniformLocation(prog_tex, "u_tex"), 0);
    glUniform1i(glGetUniformLocation(prog_tex, "u_mode"), mode);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, tex);
    glBindVertexArray(vao_tex);
    glBindBuffer(GL_ARRAY_BUFFER, vbo_tex);
    glBufferData(GL_ARRAY_BUFFER, text.size() * sizeof(float), text.data(), GL_STREAM_DRAW);
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(text.size() / 8));
    text.clear();
  }
  void FlushAll() {
    FlushTri();
    FlushInstanced(&disks, prog_disk, vao_disk, vbo_disk);
    FlushInstanced(&arrows, prog_arrow, vao_arrow, vbo_arrow);
    FlushText();
  }
  void Scissor(const PixelRect& r) {
    glEnable(GL_SCISSOR_TEST);
    const int x0 = static_cast<int>(std::floor(r.x)), y0 = static_cast<int>(std::floor(r.y));
    const int x1 = static_cast<int>(std::ceil(r.Right())),
              y1 = static_cast<int>(std::ceil(r.Bottom()));
    glScissor(x0, height - y1, x1 - x0, y1 - y0);
  }
  void NoScissor() { glDisable(GL_SCISSOR_TEST); }

  void Skip(int* counter) {
    ++*counter;
    ++stats->skipped_items;
  }

  // --- layers ----------------------------------------------------------------------------
  void DrawGrid(const Frame& f) {
    const ScalarGrid& g = *f.grid;
    const ColorScale& sc = L->bars[L->grid_bar].scale;
    std::vector<uint8_t> rgba(static_cast<size_t>(g.nx) * g.ny * 4);
    for (size_t k = 0; k < g.values.size(); ++k) {
      const double v = g.values[k];
      uint8_t* p = &rgba[k * 4];
      if (!std::isfinite(v)) {
        p[0] = p[1] = p[2] = p[3] = 0;
        continue;
      }
      const Rgba c = MapColor(sc.map, ScalePosition(sc, v));
      p[0] = static_cast<uint8_t>(std::lround(c.r * 255.0f));
      p[1] = static_cast<uint8_t>(std::lround(c.g * 255.0f));
      p[2] = static_cast<uint8_t>(std::lround(c.b * 255.0f));
      p[3] = 255;
    }
    glBindTexture(GL_TEXTURE_2D, grid_tex);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, g.nx, g.ny, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                 rgba.data());
    const double x0 = L->ToPixelX(g.x0), x1 = L->ToPixelX(g.x0 + g.nx * g.cell_w);
    const double y0 = L->ToPixelY(g.y0), y1 = L->ToPixelY(g.y0 + g.ny * g.cell_h);
    const float opacity = static_cast<float>(std::clamp(g.opacity, 0.0, 1.0));
    const Rgba c = {1, 1, 1, opacity};
    // Texture row 0 is the grid's bottom row (v = 0 at world y0, i.e. the lower pixel edge).
    TexVertex(x0, y0, 0, 0, c);
    TexVertex(x1, y0, 1, 0, c);
    TexVertex(x1, y1, 1, 1, c);
    TexVertex(x0, y0, 0, 0, c);
    TexVertex(x1, y1, 1, 1, c);
    TexVertex(x0, y1, 0, 1, c);
    if (g.smooth) {
      // Bilinear between cell centres. Masked texels are (0, 0, 0, 0), valid ones opaque, so
      // the texture is premultiplied as it stands and filters without dark fringes.
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      glBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
      DrawTextured(grid_tex, 2);
      glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
      return;
    }
    // Opaque cells need no blending (masked ones are discarded), which skips reading the
    // framebuffer back (~10 % of the grid's cost).
    if (opacity >= 1.0f) glDisable(GL_BLEND);
    DrawTextured(grid_tex, 1);
    glEnable(GL_BLEND);
  }

  void DrawContour(const Frame& f) {
    const ScalarGrid& g = *f.grid;
    if (!g.contour_level || !std::isfinite(*g.contour_level)) return;
    std::vector<std::array<double, 4>> segs;
    ContourSegments(g, *g.contour_level, L->bars[L->grid_bar].scale.log, &segs);
    // One pass, no halo: llvmpipe pays ~1 us per triangle, and a noisy field has many.
    const double w = std::max(1.2, 2.0 * L->scale_factor);
    for (const auto& s : segs) {
      Line(L->ToPixelX(s[0]), L->ToPixelY(s[1]), L->ToPixelX(s[2]), L->ToPixelY(s[3]), w,
           g.contour_color, 0.5 * w);
    }
    FlushTri();
  }

  void DrawCircles(const Frame& f) {
    int bad = 0;
    const ColorScale* sc = L->circle_bar >= 0 ? &L->bars[L->circle_bar].scale : nullptr;
    const float alpha = static_cast<float>(std::clamp(f.circle_alpha, 0.0, 1.0));
    disks.reserve(f.circles.size() * 12);
    for (const Circle& c : f.circles) {
      if (!Finite(c.x) || !Finite(c.y) || !Finite(c.r) || !(c.r > 0.0)) {
        Skip(&bad);
        continue;
      }
      Rgba fill = (sc && std::isfinite(c.value)) ? MapColor(sc->map, ScalePosition(*sc, c.value))
                                                 : c.color;
      fill.a *= alpha;
      const double r = c.r * L->px_per_m;
      const double ow = (f.circle_outline && r >= 2.0) ? std::clamp(0.09 * r, 0.6, 1.6) : 0.0;
      const Rgba line = Darker(fill, 0.62f);
      disks.insert(disks.end(),
                   {static_cast<float>(L->ToPixelX(c.x)), static_cast<float>(L->ToPixelY(c.y)),
                    static_cast<float>(r), static_cast<float>(ow), fill.r, fill.g, fill.b,
                    fill.a, line.r, line.g, line.b, line.a});
    }
    if (bad) stats->warnings.push_back(std::to_string(bad) + " circle(s) with a non-finite "
                                       "position or radius <= 0 were not drawn");
    FlushInstanced(&disks, prog_disk, vao_disk, vbo_disk);
  }

  void DrawSegments(const Frame& f) {
    int bad = 0;
    for (const Segment& s : f.segments) {
      if (!Finite(s.x0) || !Finite(s.y0) || !Finite(s.x1) || !Finite(s.y1) ||
          !Finite(s.thickness)) {
        Skip(&bad);
        continue;
      }
      const double w = std::max(1.5, s.thickness * L->px_per_m);
      Line(L->ToPixelX(s.x0), L->ToPixelY(s.y0), L->ToPixelX(s.x1), L->ToPixelY(s.y1), w,
           s.color, 0.5 * w);
    }
    if (bad) stats->warnings.push_back(std::to_string(bad) + " segment(s) with a non-finite "
                                       "coordinate were not drawn");
    FlushTri();
  }

  // Arrow geometry (px) for a vector of length len_px: heads grow with the arrow up to a cap.
  void ArrowShape(double len_px, double* shaft_hw, double* head_len, double* head_hw) const {
    *shaft_hw = std::max(0.5, 0.8 * L->scale_factor);
    *head_len = std::min(0.35 * len_px, 10.0 * L->scale_factor);
    *head_hw = std::max(*shaft_hw + 0.5, 0.5 * *head_len);
  }
  void AddArrow(double ox, double oy, double vx, double vy, const Rgba& c) {
    double shaft_hw, head_len, head_hw;
    ArrowShape(std::hypot(vx, vy), &shaft_hw, &head_len, &head_hw);
    arrows.insert(arrows.end(), {static_cast<float>(ox), static_cast<float>(oy),
                                 static_cast<float>(vx), static_cast<float>(vy),
                                 static_cast<float>(shaft_hw), static_cast<float>(head_len),
                                 static_cast<float>(head_hw), 0.0f, c.r, c.g, c.b, c.a});
  }
  void DrawArrows(const Frame& f) {
    int bad = 0;
    const double k = f.arrows.scale * L->px_per_m;
    arrows.reserve(f.arrows.items.size() * 12);
    for (const Arrow& a : f.arrows.items) {
      if (!Finite(a.x) || !Finite(a.y) || !Finite(a.dx) || !Finite(a.dy)) {
        Skip(&bad);
        continue;
      }
      const double vx = a.dx * k, vy = -a.dy * k;
      if (std::hypot(vx, vy) < 0.5) continue;  // shorter than half a pixel: nothing to see
      AddArrow(L->ToPixelX(a.x), L->ToPixelY(a.y), vx, vy, f.arrows.color);
    }
    if (bad) stats->warnings.push_back(std::to_string(bad) + " arrow(s) with a non-finite "
                                       "coordinate were not drawn");
    FlushInstanced(&arrows, prog_arrow, vao_arrow, vbo_arrow);
  }

  void DrawPolylines(const Frame& f) {
    int bad = 0;
    for (const Polyline& pl : f.polylines) {
      std::vector<std::array<double, 2>> pts;
      for (const Point& p : pl.points) {
        if (!Finite(p.x) || !Finite(p.y)) {
          Skip(&bad);
          continue;
        }
        pts.push_back({L->ToPixelX(p.x), L->ToPixelY(p.y)});
      }
      const double w = std::max(1.0, pl.width_px * L->scale_factor);
      Path(pts, w, pl.color, pl.dashed);
    }
    if (bad) stats->warnings.push_back(std::to_string(bad) + " polyline point(s) with a "
                                       "non-finite coordinate were left out");
    FlushTri();
  }

  void DrawWorldTexts(const Frame& f) {
    int bad = 0;
    for (const TextItem& t : f.texts) {
      if (t.placement != TextPlacement::kWorld) continue;
      if (!Finite(t.x) || !Finite(t.y)) {
        Skip(&bad);
        continue;
      }
      const int px = std::max(8, static_cast<int>(std::lround(L->body_px * t.size)));
      HaloText(t.text, L->ToPixelX(t.x), L->ToPixelY(t.y), px, t.color);
    }
    if (bad) stats->warnings.push_back(std::to_string(bad) + " text item(s) with a non-finite "
                                       "position were not drawn");
    FlushText();
  }

  void DrawHeader(const Frame& f) {
    const double x = L->plot.x;
    if (!f.title.empty()) Text(f.title, x, L->title_baseline, L->title_px, kInk);
    const double space = std::round(L->body_px * 1.6);
    for (size_t k = 0; k < L->header_lines.size(); ++k) {
      double pen = x;
      for (int i : L->header_lines[k]) {
        const TextItem& t = f.texts[i];
        const int px = std::max(8, static_cast<int>(std::lround(L->body_px * t.size)));
        pen += Text(t.text, pen, L->header_baselines[k], px, t.color) + space;
      }
    }
    int bad = 0;
    for (const TextItem& t : f.texts) {
      if (t.placement != TextPlacement::kPixel) continue;
      if (!Finite(t.x) || !Finite(t.y)) {
        Skip(&bad);
        continue;
      }
      const int px = std::max(8, static_cast<int>(std::lround(L->body_px * t.size)));
      Text(t.text, t.x, t.y, px, t.color);
    }
    if (bad) stats->warnings.push_back(std::to_string(bad) + " pixel text item(s) with a "
                                       "non-finite position were not drawn");
  }

  void DrawColorBars() {
    const int sp = L->small_px;
    const double asc = font->Ascent(sp);
    const double lw = std::max(1.0, std::round(L->scale_factor));
    for (const ColorBarLayout& b : L->bars) {
      // The gradient: one texel per pixel row (t at the row's centre), sampled nearest.
      const int rows = std::max(1, static_cast<int>(std::lround(b.bar.h)));
      std::vector<uint8_t> texels(static_cast<size_t>(rows) * 4);
      for (int r = 0; r < rows; ++r) {
        const Rgba c = MapColor(b.scale.map, (r + 0.5) / rows);  // texture row 0 = bottom
        texels[r * 4 + 0] = static_cast<uint8_t>(std::lround(c.r * 255.0f));
        texels[r * 4 + 1] = static_cast<uint8_t>(std::lround(c.g * 255.0f));
        texels[r * 4 + 2] = static_cast<uint8_t>(std::lround(c.b * 255.0f));
        texels[r * 4 + 3] = 255;
      }
      FlushText();
      glBindTexture(GL_TEXTURE_2D, grid_tex);
      glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 1, rows, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                   texels.data());
      const Rgba opaque = {1, 1, 1, 1};
      const double x0 = b.bar.x, x1 = b.bar.Right(), y0 = b.bar.y, y1 = b.bar.y + rows;
      TexVertex(x0, y1, 0, 0, opaque);
      TexVertex(x1, y1, 1, 0, opaque);
      TexVertex(x1, y0, 1, 1, opaque);
      TexVertex(x0, y1, 0, 0, opaque);
      TexVertex(x1, y0, 1, 1, opaque);
      TexVertex(x0, y0, 0, 1, opaque);
      DrawTextured(grid_tex, 1);
      // Frame around the gradient, ticks and their labels.
      Rect(b.bar.x - lw, b.bar.y - lw, b.bar.w + 2 * lw, lw, kInk);
      Rect(b.bar.x - lw, b.bar.Bottom(), b.bar.w + 2 * lw, lw, kInk);
      Rect(b.bar.x - lw, b.bar.y, lw, b.bar.h, kInk);
      Rect(b.bar.Right(), b.bar.y, lw, b.bar.h, kInk);
      for (const Tick& t : b.ticks) {
        const double y = std::round(b.bar.Bottom() - t.position * b.bar.h);
        Rect(b.bar.Right(), y - 0.5 * lw, b.tick_length, lw, kInk);
        Text(t.label, b.label_x, y + asc * 0.5, sp, kInk);
      }
      if (!b.title.empty()) {
        const int bp = L->body_px;
        const double w = font->Measure(b.title, bp);
        const double ox = b.title_x + 0.5 * (font->Ascent(bp) - font->Descent(bp));
        Text(b.title, ox, b.bar.y + 0.5 * (b.bar.h + w), bp, kInk, /*rotated=*/true);
      }
    }
  }

  void DrawFooter(const Frame& f) {
    const int bp = L->body_px;
    // Items that would run past the picture's right margin are left out, whole.
    const double limit = width - L->margin;
    auto fits = [&](double pen, double graphic, const std::string& label) {
      return pen + graphic + std::round(bp * 0.45) + font->Measure(label, bp) <= limit;
    };
    const double base = L->footer_baseline;
    const double mid = base - font->Ascent(bp) * 0.45;  // optical middle of the text line
    const double space = std::round(bp * 1.4), pad = std::round(bp * 0.45);
    double pen = L->plot.x;
    const double lw = std::max(1.0, std::round(L->scale_factor * 1.2));
    if (f.scale_bar) {
      // The largest 1-2-5 length not longer than a fifth of the world's width.
      const double target = 0.2 * f.world.Width();
      double len = std::pow(10.0, std::floor(std::log10(target)));
      if (5 * len <= target) len *= 5;
      else if (2 * len <= target) len *= 2;
      const double px = std::round(len * L->px_per_m);
      const double th = std::max(2.0, std::round(bp * 0.22));
      if (!fits(pen, px, LengthLabel(len))) return;
      Rect(pen, std::round(mid - th * 0.5), px, th, kInk);
      Rect(pen, std::round(mid - th * 1.5), lw, th * 3, kInk);
      Rect(pen + px - lw, std::round(mid - th * 1.5), lw, th * 3, kInk);
      pen += px + pad;
      pen += Text(LengthLabel(len), pen, base, bp, kInk) + space;
    }
    if (f.arrows.legend_length > 0.0 && Finite(f.arrows.legend_length)) {
      const double px = f.arrows.legend_length * f.arrows.scale * L->px_per_m;
      char buf[160];
      std::snprintf(buf, sizeof buf, "%s%s%g %s", f.arrows.legend_label.c_str(),
                    f.arrows.legend_label.empty() ? "" : " ",
                    f.arrows.legend_length * f.arrows.legend_unit_factor,
                    f.arrows.legend_unit.c_str());
      std::string label = buf;
      if (f.arrows.scale != 1.0) {
        std::snprintf(buf, sizeof buf, " (drawn \u00d7%g)", f.arrows.scale);
        label += buf;
      }
      if (!fits(pen, px, label)) return;
      if (px >= 1.0) AddArrow(pen, mid, px, 0.0, f.arrows.color);
      pen += px + pad;
      pen += Text(label, pen, base, bp, kInk) + space;
    }
    const double sample = std::round(bp * 2.2);
    for (const Polyline& p : f.polylines) {
      if (p.label.empty()) continue;
      if (!fits(pen, sample, p.label)) return;
      const double w = std::max(1.0, p.width_px * L->scale_factor);
      Path({{pen, mid}, {pen + sample, mid}}, w, p.color, p.dashed);
      pen += sample + pad;
      pen += Text(p.label, pen, base, bp, kInk) + space;
    }
    if (f.grid && f.grid->contour_level && !f.grid->contour_label.empty()) {
      if (!fits(pen, sample, f.grid->contour_label)) return;
      const double w = std::max(1.2, 2.0 * L->scale_factor);
      // A dark edge under the sample: the usual white contour would vanish on the page.
      Line(pen, mid, pen + sample, mid, w + 2.0, {0.0f, 0.0f, 0.0f, 0.6f}, 0);
      Line(pen, mid, pen + sample, mid, w, f.grid->contour_color, 0);
      pen += sample + pad;
      pen += Text(f.grid->contour_label, pen, base, bp, kInk) + space;
    }
  }

  void DrawChart(const Frame& f) {
    const Chart& c = *f.chart;
    const PixelRect P = *L->chart;
    const int sp = L->small_px;
    const double asc = font->Ascent(sp), desc = font->Descent(sp);
    const double lw = std::max(1.0, std::round(L->scale_factor));
    const double pad = std::round(sp * 0.6), tick = std::round(sp * 0.35);

    // Data range: every finite point of every series; y always includes 0 (forces).
    double xlo = INFINITY, xhi = -INFINITY, ylo = 0.0, yhi = 0.0;
    bool any = false;
    for (const ChartSeries& s : c.series) {
      for (size_t i = 0; i < s.x.size(); ++i) {
        if (!Finite(s.x[i]) || !Finite(s.y[i])) continue;
        any = true;
        xlo = std::min(xlo, s.x[i]);
        xhi = std::max(xhi, s.x[i]);
        ylo = std::min(ylo, s.y[i]);
        yhi = std::max(yhi, s.y[i]);
      }
    }
    if (!any) {
      xlo = 0.0;
      xhi = 1.0;
      ylo = 0.0;
      yhi = 1.0;
    }
    const std::string xtitle = AxisTitle(c.x_label, c.x_unit);
    const std::string ytitle = AxisTitle(c.y_label, c.y_unit);
    // x spans the data exactly; y the data and 0, with 5 % room above and below (a flat or
    // single-point series gets a unit of room).
    if (!(xhi > xlo)) {
      xlo -= 0.5;
      xhi += 0.5;
    }
    const double ypad = yhi > ylo ? 0.05 * (yhi - ylo) : 1.0;
    ylo -= ypad;
    yhi += ypad;
    // The axes box depends on the tick labels' widths and the tick counts on the box: start
    // from the panel, settle in two rounds. Ticks at least ~4 (x) and ~2.2 (y) text sizes apart.
    PixelRect A = {P.x, P.y, P.w, P.h};
    std::vector<Tick> xticks, yticks;
    for (int round = 0; round < 2; ++round) {
      xticks = LinearTicksAtMost(xlo, xhi, static_cast<int>(A.w / (sp * 4.0)) + 1);
      yticks = LinearTicksAtMost(ylo, yhi, static_cast<int>(A.h / (sp * 2.2)) + 1);
      double ylab_w = 0.0;
      for (const Tick& t : yticks) ylab_w = std::max(ylab_w, double(font->Measure(t.label, sp)));
      const double last_half =
          xticks.empty() ? 0.0 : 0.5 * font->Measure(xticks.back().label, sp);
      A.x = std::round(P.x + pad + (ytitle.empty() ? 0.0 : asc + desc + pad * 0.6) + ylab_w +
                       tick + pad * 0.5);
      // Below the legend row (and half a label, so the top tick label fits).
      A.y = std::round(P.y + pad + (c.series.empty() ? 0.0 : asc + desc + pad * 0.5) + asc * 0.5);
      const double right = std::round(P.Right() - pad - std::max(0.0, last_half - pad));
      const double bottom =
          std::round(P.Bottom() - pad - (xtitle.empty() ? 0.0 : asc + desc + pad * 0.4) -
                     (asc + desc) - tick - pad * 0.3);
      A.w = right - A.x;
      A.h = bottom - A.y;
    }
    if (A.w < 20 || A.h < 20) return;  // too small to say anything

    // Panel, grid lines, box, ticks, labels.
    Rect(P.x, P.y, P.w, P.h, {1.0f, 1.0f, 1.0f, 0.88f});
    Rect(P.x, P.y, P.w, lw, {0.6f, 0.6f, 0.6f, 1.0f});
    Rect(P.x, P.Bottom() - lw, P.w, lw, {0.6f, 0.6f, 0.6f, 1.0f});
    Rect(P.x, P.y, lw, P.h, {0.6f, 0.6f, 0.6f, 1.0f});
    Rect(P.Right() - lw, P.y, lw, P.h, {0.6f, 0.6f, 0.6f, 1.0f});
    auto X = [&](double v) { return A.x + (v - xlo) / (xhi - xlo) * A.w; };
    auto Y = [&](double v) { return A.Bottom() - (v - ylo) / (yhi - ylo) * A.h; };
    for (const Tick& t : xticks) Rect(std::round(X(t.value)), A.y, lw, A.h, kGridLine);
    for (const Tick& t : yticks) Rect(A.x, std::round(Y(t.value)), A.w, lw, kGridLine);
    if (ylo < 0.0 && yhi > 0.0) Rect(A.x, std::round(Y(0.0)), A.w, lw, {0.55f, 0.55f, 0.55f, 1});
    Rect(A.x, A.y, A.w, lw, kInk);
    Rect(A.x, A.Bottom(), A.w + lw, lw, kInk);
    Rect(A.x, A.y, lw, A.h, kInk);
    Rect(A.Right(), A.y, lw, A.h, kInk);
    for (const Tick& t : xticks) {
      const double x = std::round(X(t.value));
      Rect(x, A.Bottom(), lw, tick, kInk);
      Text(t.label, x - 0.5 * font->Measure(t.label, sp), A.Bottom() + tick + asc + pad * 0.3,
           sp, kInk);
    }
    for (const Tick& t : yticks) {
      const double y = std::round(Y(t.value));
      Rect(A.x - tick, y, tick, lw, kInk);
      Text(t.label, A.x - tick - pad * 0.4 - font->Measure(t.label, sp), y + 0.5 * asc, sp, kInk);
    }
    if (!xtitle.empty()) {
      Text(xtitle, A.x + 0.5 * (A.w - font->Measure(xtitle, sp)), P.Bottom() - pad - desc, sp,
           kInk);
    }
    if (!ytitle.empty()) {
      Text(ytitle, P.x + pad + asc, A.y + 0.5 * (A.h + font->Measure(ytitle, sp)), sp, kInk,
           true);
    }
    FlushTri();
    FlushText();

    // Series, clipped to the axes box.
    Scissor(A);
    const double sw = std::max(1.2, 2.2 * L->scale_factor);
    int palette = 0;
    std::vector<Rgba> colors;
    for (const ChartSeries& s : c.series) {
      Rgba col = s.color.a > 0.0f ? s.color : kPalette[palette++ % 6];
      colors.push_back(col);
      std::vector<std::array<double, 2>> pts;
      for (size_t i = 0; i < s.x.size(); ++i) {
        if (!Finite(s.x[i]) || !Finite(s.y[i])) {
          Path(pts, sw, col, false);
          pts.clear();
          continue;
        }
        pts.push_back({X(s.x[i]), Y(s.y[i])});
      }
      Path(pts, sw, col, false);
      if (pts.size() == 1) Rect(pts[0][0] - sw, pts[0][1] - sw, 2 * sw, 2 * sw, col);
    }
    FlushTri();
    NoScissor();

    // Legend: one row above the axes, right-aligned, so that it never hides a curve.
    if (!c.series.empty()) {
      const double sample = std::round(sp * 1.6), space = std::round(sp * 1.0);
      double total = 0.0;
      for (const ChartSeries& s : c.series) {
        total += sample + pad * 0.5 + font->Measure(s.label, sp) + space;
      }
      double lx = std::max(A.x, A.Right() - (total - space));
      const double base = std::round(P.y + pad + asc);
      for (size_t i = 0; i < c.series.size(); ++i) {
        Line(lx, base - asc * 0.4, lx + sample, base - asc * 0.4, sw, colors[i], 0);
        lx += sample + pad * 0.5;
        lx += Text(c.series[i].label, lx, base, sp, kInk) + space;
      }
      FlushTri();
      FlushText();
    }
  }
};

std::unique_ptr<Renderer> Renderer::Create(int width, int height, const std::string& font_path,
                                           std::string* error) {
  std::string dummy;
  if (!error) error = &dummy;
  if (width < kMinWidth || width > kMaxWidth || height < kMinHeight || height > kMaxHeight) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "picture size %dx%d is outside %dx%d .. %dx%d pixels", width,
                  height, kMinWidth, kMinHeight, kMaxWidth, kMaxHeight);
    *error = buf;
    return nullptr;
  }
  std::unique_ptr<Renderer> r(new Renderer());
  r->width_ = width;
  r->height_ = height;
  r->impl_ = std::make_unique<Impl>();
  r->impl_->width = width;
  r->impl_->height = height;
  r->impl_->font = Font::Open(font_path, error);
  if (!r->impl_->font) return nullptr;
  if (std::string e = r->impl_->Init(); !e.empty()) {
    *error = e;
    return nullptr;
  }
  return r;
}

Renderer::~Renderer() = default;

std::string Renderer::Render(const Frame& frame, Image* image) {
  if (std::string e = ValidateFrame(frame); !e.empty()) return e;
  Impl& I = *impl_;
  if (!I.MakeCurrent()) return "OSMesaMakeCurrent failed";
  stats_ = RenderStats();
  layout_ = ComputeLayout(frame, width_, height_, *I.font);
  I.L = &layout_;
  I.stats = &stats_;

  glViewport(0, 0, width_, height_);
  glDisable(GL_DEPTH_TEST);
  glEnable(GL_BLEND);
  // Colour blends over; alpha accumulates coverage so that the picture stays opaque.
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  // The whole picture is cleared to the plot's colour, then the margins are painted opaque:
  // llvmpipe clears the whole buffer fast but a scissored clear costs as much as a quad.
  const Layout& L = layout_;
  glDisable(GL_SCISSOR_TEST);
  glClearColor(frame.plot_background.r, frame.plot_background.g, frame.plot_background.b, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  {
    Rgba bg = frame.background;
    bg.a = 1.0f;
    const double W = width_, H = height_;
    I.Rect(0, 0, W, L.plot.y, bg);
    I.Rect(0, L.plot.Bottom(), W, H - L.plot.Bottom(), bg);
    I.Rect(0, L.plot.y, L.plot.x, L.plot.h, bg);
    I.Rect(L.plot.Right(), L.plot.y, W - L.plot.Right(), L.plot.h, bg);
    glDisable(GL_BLEND);
    I.FlushTri();
    glEnable(GL_BLEND);
  }

  // World layers, clipped to the plot.
  I.Scissor(L.plot);
  if (frame.grid && !frame.grid_over_circles) I.DrawGrid(frame);
  I.DrawCircles(frame);
  if (frame.grid && frame.grid_over_circles) I.DrawGrid(frame);
  I.DrawSegments(frame);
  if (frame.grid) I.DrawContour(frame);
  I.DrawPolylines(frame);
  I.DrawArrows(frame);
  I.DrawWorldTexts(frame);
  I.NoScissor();

  // Plot border, then everything around the plot.
  const double lw = std::max(1.0, std::round(L.scale_factor));
  const Rgba border = {0.55f, 0.55f, 0.55f, 1.0f};
  I.Rect(L.plot.x - lw, L.plot.y - lw, L.plot.w + 2 * lw, lw, border);
  I.Rect(L.plot.x - lw, L.plot.Bottom(), L.plot.w + 2 * lw, lw, border);
  I.Rect(L.plot.x - lw, L.plot.y, lw, L.plot.h, border);
  I.Rect(L.plot.Right(), L.plot.y, lw, L.plot.h, border);
  I.DrawHeader(frame);
  I.DrawColorBars();
  I.DrawFooter(frame);
  I.FlushAll();
  if (frame.chart && L.chart) I.DrawChart(frame);
  I.FlushAll();
  glFinish();
  if (GLenum e = glGetError(); e != GL_NO_ERROR) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "GL error 0x%04x while drawing", e);
    stats_.warnings.push_back(buf);
  }
  image->width = width_;
  image->height = height_;
  image->rgba.assign(I.buffer.begin(), I.buffer.end());
  return "";
}

}  // namespace furrow
