// Offscreen renderer: Frame -> RGBA pixels, on the CPU through OSMesa (llvmpipe), core profile.
// Deterministic: the same frame and size give the same bytes on the same Mesa build.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "render/canvas.h"
#include "render/canvas_layout.h"
#include "render/frame.h"
#include "render/image.h"
#include "render/layout.h"
#include "render/render_stats.h"

namespace furrow {

class Painter;

// Supported picture sizes (px). Odd sizes render; the video encoder pads them to even.
constexpr int kMinWidth = 320, kMinHeight = 180;
constexpr int kMaxWidth = 3840, kMaxHeight = 2160;

// DejaVu Sans: $FURROW_FONT if set, else where fonts-dejavu-core installs it.
std::string DefaultFontPath();

class Renderer {
 public:
  // Creates the GL context, shaders and font for width x height pictures. nullptr and a
  // message (size out of range, font missing, no OSMesa context) on failure.
  static std::unique_ptr<Renderer> Create(int width, int height, const std::string& font_path,
                                          std::string* error);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Draws `frame` into *image (resized to width x height). Returns "" on success, or what is
  // wrong with the frame (then *image is left as it was). Items that cannot be drawn (NaN
  // coordinates, radius <= 0) are skipped and reported in last_stats().
  std::string Render(const Frame& frame, Image* image);
  // The same for several frames side by side with what they share (render/canvas.h).
  std::string Render(const Canvas& canvas, Image* image);

  int width() const { return width_; }
  int height() const { return height_; }
  const RenderStats& last_stats() const { return stats_; }
  // Where the last frame's parts went (plot rectangle, colour bars, chart...).
  const Layout& last_layout() const { return layout_; }
  // The same for the last canvas.
  const CanvasLayout& last_canvas_layout() const { return canvas_layout_; }

 private:
  Renderer() = default;
  std::string Read(Image* image);
  int width_ = 0, height_ = 0;
  RenderStats stats_;
  Layout layout_;
  CanvasLayout canvas_layout_;
  std::unique_ptr<Painter> painter_;
};

}  // namespace furrow
