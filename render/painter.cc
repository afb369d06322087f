#include "render/painter.h"

#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "render/shaders.h"

namespace furrow {

std::unique_ptr<Painter> Painter::Create(int width, int height, std::unique_ptr<Font> font,
                                         std::string* error) {
  std::unique_ptr<Painter> p(new Painter());
  p->width_ = width;
  p->height_ = height;
  p->font_ = std::move(font);
  if (std::string e = p->Init(); !e.empty()) {
    *error = e;
    return nullptr;
  }
  return p;
}

Painter::~Painter() {
  if (context_) OSMesaDestroyContext(context_);
}

std::string Painter::Init() {
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         0,
                         OSMESA_STENCIL_BITS,
                         0,
                         OSMESA_ACCUM_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  context_ = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!context_) return "OSMesa could not create a GL 3.3 core context (is libosmesa6 installed?)";
  buffer_.assign(static_cast<size_t>(width_) * height_ * 4, 0);
  if (!MakeCurrent()) return "OSMesaMakeCurrent failed";
  std::string error;
  if (!(prog_tri_ = BuildProgram(ShaderProgram::kTriangles, &error))) return error;
  if (!(prog_disk_ = BuildProgram(ShaderProgram::kDisks, &error))) return error;
  if (!(prog_arrow_ = BuildProgram(ShaderProgram::kArrows, &error))) return error;
  if (!(prog_tex_ = BuildProgram(ShaderProgram::kTextured, &error))) return error;

  const float corners[12] = {-1, -1, 1, -1, 1, 1, -1, -1, 1, 1, -1, 1};
  glGenBuffers(1, &vbo_corner_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_corner_);
  glBufferData(GL_ARRAY_BUFFER, sizeof corners, corners, GL_STATIC_DRAW);

  auto attrib = [](GLuint loc, int n, int stride_floats, int offset_floats, bool instanced) {
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, n, GL_FLOAT, GL_FALSE, stride_floats * sizeof(float),
                          reinterpret_cast<void*>(offset_floats * sizeof(float)));
    glVertexAttribDivisor(loc, instanced ? 1 : 0);
  };
  // The core profile draws nothing without a vertex array object (render/README.md).
  glGenVertexArrays(1, &vao_tri_);
  glBindVertexArray(vao_tri_);
  glGenBuffers(1, &vbo_tri_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_tri_);
  attrib(0, 2, 8, 0, false);
  attrib(1, 4, 8, 2, false);
  attrib(2, 2, 8, 6, false);

  for (auto [vao, vbo] : {std::pair{&vao_disk_, &vbo_disk_}, std::pair{&vao_arrow_, &vbo_arrow_}}) {
    glGenVertexArrays(1, vao);
    glBindVertexArray(*vao);
    glBindBuffer(GL_ARRAY_BUFFER, vbo_corner_);
    attrib(0, 2, 2, 0, false);
    glGenBuffers(1, vbo);
    glBindBuffer(GL_ARRAY_BUFFER, *vbo);
    attrib(1, 4, 12, 0, true);
    attrib(2, 4, 12, 4, true);
    attrib(3, 4, 12, 8, true);
  }

  glGenVertexArrays(1, &vao_tex_);
  glBindVertexArray(vao_tex_);
  glGenBuffers(1, &vbo_tex_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_tex_);
  attrib(0, 2, 8, 0, false);
  attrib(1, 2, 8, 2, false);
  attrib(2, 4, 8, 4, false);

  for (GLuint* t : {&atlas_tex_, &image_tex_}) {
    glGenTextures(1, t);
    glBindTexture(GL_TEXTURE_2D, *t);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  }
  glBindTexture(GL_TEXTURE_2D, atlas_tex_);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, Font::kAtlasSize, Font::kAtlasSize, 0, GL_RED,
               GL_UNSIGNED_BYTE, nullptr);
  if (glGetError() != GL_NO_ERROR) return "GL set-up failed";
  return "";
}

bool Painter::MakeCurrent() {
  if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, width_, height_)) {
    return false;
  }
  // GL rows run bottom-up; this makes row 0 of the buffer the top of the picture.
  OSMesaPixelStore(OSMESA_Y_UP, 0);
  return true;
}

void Painter::Begin(const Rgba& color) {
  glViewport(0, 0, width_, height_);
  glDisable(GL_DEPTH_TEST);
  glEnable(GL_BLEND);
  // Colour blends over; alpha accumulates coverage so that the picture stays opaque.
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glDisable(GL_SCISSOR_TEST);
  glClearColor(color.r, color.g, color.b, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
}

std::string Painter::Finish() {
  glFinish();
  if (GLenum e = glGetError(); e != GL_NO_ERROR) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "GL error 0x%04x while drawing", e);
    return buf;
  }
  return "";
}

// --- triangles ---------------------------------------------------------------------------

void Painter::Vertex(double x, double y, const Rgba& c, double across, double half_width) {
  tri_.insert(tri_.end(), {static_cast<float>(x), static_cast<float>(y), c.r, c.g, c.b, c.a,
                           static_cast<float>(across), static_cast<float>(half_width)});
}

// Filled shapes carry a huge half-width, so that they cover fully.
void Painter::Rect(double x, double y, double w, double h, const Rgba& c) {
  Vertex(x, y, c, 0, 1e4);
  Vertex(x + w, y, c, 0, 1e4);
  Vertex(x + w, y + h, c, 0, 1e4);
  Vertex(x, y, c, 0, 1e4);
  Vertex(x + w, y + h, c, 0, 1e4);
  Vertex(x, y + h, c, 0, 1e4);
}

void Painter::Triangle(double x0, double y0, double x1, double y1, double x2, double y2,
                       const Rgba& c) {
  Vertex(x0, y0, c, 0, 1e4);
  Vertex(x1, y1, c, 0, 1e4);
  Vertex(x2, y2, c, 0, 1e4);
}

void Painter::Line(double x0, double y0, double x1, double y1, double width, const Rgba& c,
                   double cap) {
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

void Painter::Path(const std::vector<std::array<double, 2>>& p, double width, const Rgba& c,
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
        Line(x0 + a * (x1 - x0), y0 + a * (y1 - y0), x0 + b * (x1 - x0), y0 + b * (y1 - y0), width,
             c, 0.0);
      }
      s += step;
      phase += step;
      if (phase >= dash + gap) phase = 0.0;
    }
  }
}

void Painter::UseProgram(GLuint program) {
  glUseProgram(program);
  glUniform2f(glGetUniformLocation(program, "u_viewport"), static_cast<float>(width_),
              static_cast<float>(height_));
}

void Painter::FlushTri() {
  if (tri_.empty()) return;
  UseProgram(prog_tri_);
  glBindVertexArray(vao_tri_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_tri_);
  glBufferData(GL_ARRAY_BUFFER, tri_.size() * sizeof(float), tri_.data(), GL_STREAM_DRAW);
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(tri_.size() / 8));
  tri_.clear();
}

void Painter::FlushTriOpaque() {
  glDisable(GL_BLEND);
  FlushTri();
  glEnable(GL_BLEND);
}

// --- instanced shapes --------------------------------------------------------------------

void Painter::Disk(double x, double y, double r, double outline, const Rgba& fill,
                   const Rgba& line) {
  disks_.insert(disks_.end(), {static_cast<float>(x), static_cast<float>(y), static_cast<float>(r),
                               static_cast<float>(outline), fill.r, fill.g, fill.b, fill.a, line.r,
                               line.g, line.b, line.a});
}

void Painter::FlushInstanced(std::vector<float>* data, GLuint program, GLuint vao, GLuint vbo) {
  if (data->empty()) return;
  UseProgram(program);
  glBindVertexArray(vao);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  glBufferData(GL_ARRAY_BUFFER, data->size() * sizeof(float), data->data(), GL_STREAM_DRAW);
  glDrawArraysInstanced(GL_TRIANGLES, 0, 6, static_cast<GLsizei>(data->size() / 12));
  data->clear();
}

void Painter::FlushDisks() { FlushInstanced(&disks_, prog_disk_, vao_disk_, vbo_disk_); }

void Painter::Arrow(double x, double y, double vx, double vy, const Rgba& c, double scale_factor) {
  const double len_px = std::hypot(vx, vy);
  const double shaft_hw = std::max(0.5, 0.8 * scale_factor);
  const double head_len = std::min(0.35 * len_px, 10.0 * scale_factor);
  const double head_hw = std::max(shaft_hw + 0.5, 0.5 * head_len);
  arrows_.insert(arrows_.end(), {static_cast<float>(x), static_cast<float>(y),
                                 static_cast<float>(vx), static_cast<float>(vy),
                                 static_cast<float>(shaft_hw), static_cast<float>(head_len),
                                 static_cast<float>(head_hw), 0.0f, c.r, c.g, c.b, c.a});
}

void Painter::FlushArrows() { FlushInstanced(&arrows_, prog_arrow_, vao_arrow_, vbo_arrow_); }

// --- text --------------------------------------------------------------------------------

void Painter::TexVertex(double x, double y, double u, double v, const Rgba& c) {
  text_.insert(text_.end(), {static_cast<float>(x), static_cast<float>(y), static_cast<float>(u),
                             static_cast<float>(v), c.r, c.g, c.b, c.a});
}

double Painter::Text(const std::string& s, double x, double y, int px, const Rgba& c,
                     bool rotated) {
  // On whole pixels, so that glyphs stay crisp.
  x = std::round(x);
  y = std::round(y);
  const double inv = 1.0 / Font::kAtlasSize;
  int pen = 0;
  uint32_t prev = 0;
  for (uint32_t cp : DecodeUtf8(s)) {
    pen += font_->Kerning(prev, cp, px);
    prev = cp;
    const Font::Glyph* g = font_->Get(cp, px);
    if (!g) continue;
    if (g->width > 0) {
      const double u0 = g->atlas_x * inv, v0 = g->atlas_y * inv;
      const double u1 = (g->atlas_x + g->width) * inv, v1 = (g->atlas_y + g->height) * inv;
      // Local glyph box: along the baseline [l0, l1], below it [t0, t1] (screen y down).
      const double l0 = pen + g->left, l1 = l0 + g->width;
      const double t0 = -g->top, t1 = t0 + g->height;
      auto put = [&](double l, double t, double u, double v) {
        if (rotated) {
          TexVertex(x + t, y - l, u, v, c);
        } else {
          TexVertex(x + l, y + t, u, v, c);
        }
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

void Painter::HaloText(const std::string& s, double x, double y, int px, const Rgba& c) {
  const Rgba halo = {1.0f, 1.0f, 1.0f, 0.75f};
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      if (dx || dy) Text(s, x + dx, y + dy, px, halo);
    }
  }
  Text(s, x, y, px, c);
}

void Painter::FlushText() {
  if (text_.empty()) return;
  if (atlas_generation_ != font_->generation()) {
    glBindTexture(GL_TEXTURE_2D, atlas_tex_);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, Font::kAtlasSize, Font::kAtlasSize, GL_RED,
                    GL_UNSIGNED_BYTE, font_->atlas());
    atlas_generation_ = font_->generation();
  }
  DrawTextured(atlas_tex_, 0);
}

// Mode 0 = glyph coverage (R8) times the vertex colour, 1 = RGBA image, 2 = premultiplied.
void Painter::DrawTextured(GLuint texture, int mode) {
  UseProgram(prog_tex_);
  glUniform1i(glGetUniformLocation(prog_tex_, "u_tex"), 0);
  glUniform1i(glGetUniformLocation(prog_tex_, "u_mode"), mode);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, texture);
  glBindVertexArray(vao_tex_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_tex_);
  glBufferData(GL_ARRAY_BUFFER, text_.size() * sizeof(float), text_.data(), GL_STREAM_DRAW);
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(text_.size() / 8));
  text_.clear();
}

// --- images ------------------------------------------------------------------------------

void Painter::UploadImage(int w, int h, const uint8_t* rgba) {
  FlushText();
  glBindTexture(GL_TEXTURE_2D, image_tex_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
}

void Painter::DrawImage(double ax, double ay, double bx, double by, float opacity,
                        ImageBlend blend) {
  const Rgba c = {1, 1, 1, opacity};
  TexVertex(ax, ay, 0, 0, c);
  TexVertex(bx, ay, 1, 0, c);
  TexVertex(bx, by, 1, 1, c);
  TexVertex(ax, ay, 0, 0, c);
  TexVertex(bx, by, 1, 1, c);
  TexVertex(ax, by, 0, 1, c);
  switch (blend) {
    case ImageBlend::kOver:
      DrawTextured(image_tex_, 1);
      break;
    case ImageBlend::kOpaque:
      // No blending skips reading the framebuffer back (~10 % of a field's cost).
      glDisable(GL_BLEND);
      DrawTextured(image_tex_, 1);
      glEnable(GL_BLEND);
      break;
    case ImageBlend::kPremultiplied:
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      glBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
      DrawTextured(image_tex_, 2);
      glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
      break;
  }
}

void Painter::FlushAll() {
  FlushTri();
  FlushDisks();
  FlushArrows();
  FlushText();
}

void Painter::Scissor(const PixelRect& r) {
  glEnable(GL_SCISSOR_TEST);
  const int x0 = static_cast<int>(std::floor(r.x)), y0 = static_cast<int>(std::floor(r.y));
  const int x1 = static_cast<int>(std::ceil(r.Right())),
            y1 = static_cast<int>(std::ceil(r.Bottom()));
  // GL's scissor box counts rows from the bottom.
  glScissor(x0, height_ - y1, x1 - x0, y1 - y0);
}

void Painter::NoScissor() { glDisable(GL_SCISSOR_TEST); }

}  // namespace furrow
