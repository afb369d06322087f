// The renderer's drawing surface: one OSMesa GL 3.3 core context, its shader programs and
// the batches that collect triangles, disks, arrows and textured quads until they are
// flushed. Everything that calls GL is here and in shaders.cc; the layers, decorations and
// charts (world_layers.h, decorations.h, chart_painter.h) draw through this class only.
//
// Positions are pixels, origin top-left, y down; pixel (i, j) covers [i, i+1] x [j, j+1].
// Widths are in pixels. Batches are drawn in the order they are flushed, so the callers
// decide what lies on top by when they flush.
#pragma once

#include <GL/osmesa.h>

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "render/colormap.h"
#include "render/font.h"
#include "render/layout.h"

namespace furrow {

// How a textured quad meets what is below it.
enum class ImageBlend {
  kOver,           // straight alpha, blended over
  kOpaque,         // no blending (cells with alpha 0 are discarded by the shader)
  kPremultiplied,  // premultiplied texels, filtered bilinearly (no dark fringes)
};

class Painter {
 public:
  // A width x height context and its programs; nullptr and *error on failure.
  static std::unique_ptr<Painter> Create(int width, int height, std::unique_ptr<Font> font,
                                         std::string* error);
  ~Painter();
  Painter(const Painter&) = delete;
  Painter& operator=(const Painter&) = delete;

  bool MakeCurrent();
  int width() const { return width_; }
  int height() const { return height_; }
  Font& font() { return *font_; }

  // Starts a picture: blending on, no scissor, the whole buffer cleared to `color`.
  void Begin(const Rgba& color);
  // Waits for GL; "" or the GL error seen while drawing.
  std::string Finish();
  // The picture, RGBA, row 0 at the top (valid after Finish()).
  const std::vector<uint8_t>& pixels() const { return buffer_; }

  // --- triangles ---
  void Rect(double x, double y, double w, double h, const Rgba& c);
  void Triangle(double x0, double y0, double x1, double y1, double x2, double y2, const Rgba& c);
  // A line of `width` px, anti-aliased across it; `cap` extends both ends (px).
  void Line(double x0, double y0, double x1, double y1, double width, const Rgba& c, double cap);
  // A polyline, solid or dashed (dashes and gaps grow with the width).
  void Path(const std::vector<std::array<double, 2>>& points, double width, const Rgba& c,
            bool dashed);
  void FlushTri();
  // Flushes the triangles without blending (opaque fills over whatever was there).
  void FlushTriOpaque();

  // --- instanced shapes ---
  // A disk of radius r px at (x, y) with an outline ring `outline` px wide.
  void Disk(double x, double y, double r, double outline, const Rgba& fill, const Rgba& line);
  void FlushDisks();
  // An arrow from (x, y) along (vx, vy) px; heads grow with the arrow up to a cap that
  // scales with the picture (`scale_factor`, 1 at 1920x1080).
  void Arrow(double x, double y, double vx, double vy, const Rgba& c, double scale_factor);
  void FlushArrows();

  // --- text ---
  // Text with its baseline starting at (x, y); `rotated` reads upwards (y-axis titles).
  // Returns the advance in px.
  double Text(const std::string& s, double x, double y, int px, const Rgba& c,
              bool rotated = false);
  // Text with a light halo, legible on top of grains.
  void HaloText(const std::string& s, double x, double y, int px, const Rgba& c);
  void FlushText();

  // --- images ---
  // Replaces the image texture with w x h RGBA texels (row 0 first). Pending text is
  // drawn first: glyph quads and image quads share one batch.
  void UploadImage(int w, int h, const uint8_t* rgba);
  // Draws the image on the quad with texel corner (0, 0) at (ax, ay) and (1, 1) at (bx, by).
  void DrawImage(double ax, double ay, double bx, double by, float opacity, ImageBlend blend);

  void FlushAll();
  void Scissor(const PixelRect& r);
  void NoScissor();

 private:
  Painter() = default;
  std::string Init();
  void Vertex(double x, double y, const Rgba& c, double across, double half_width);
  void TexVertex(double x, double y, double u, double v, const Rgba& c);
  void UseProgram(GLuint program);
  void FlushInstanced(std::vector<float>* data, GLuint program, GLuint vao, GLuint vbo);
  void DrawTextured(GLuint texture, int mode);

  OSMesaContext context_ = nullptr;
  std::vector<uint8_t> buffer_;  // OSMesa's colour buffer, row 0 = top
  std::unique_ptr<Font> font_;
  int width_ = 0, height_ = 0;

  GLuint prog_tri_ = 0, prog_disk_ = 0, prog_arrow_ = 0, prog_tex_ = 0;
  GLuint vao_tri_ = 0, vao_disk_ = 0, vao_arrow_ = 0, vao_tex_ = 0;
  GLuint vbo_tri_ = 0, vbo_corner_ = 0, vbo_disk_ = 0, vbo_arrow_ = 0, vbo_tex_ = 0;
  GLuint atlas_tex_ = 0, image_tex_ = 0;
  uint64_t atlas_generation_ = ~uint64_t{0};

  std::vector<float> tri_, disks_, arrows_, text_;
};

}  // namespace furrow
