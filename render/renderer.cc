// The renderer's order of drawing, for a frame and for a canvas of frames. The drawing
// itself is in painter.cc (GL), world_layers.cc, decorations.cc and chart_painter.cc.
#include "render/renderer.h"

#include <cstdio>
#include <cstdlib>

#include "render/chart_painter.h"
#include "render/decorations.h"
#include "render/frame_validation.h"
#include "render/painter.h"
#include "render/world_layers.h"

namespace furrow {

std::string DefaultFontPath() {
  if (const char* env = std::getenv("FURROW_FONT"); env && *env) return env;
  return FURROW_FONT_PATH;
}

namespace {

// One frame's content where its layout put it: world layers, border, caption, notes, its
// own colour bars, legend row and chart.
void DrawFramePart(Painter& p, const Frame& frame, const Layout& L, RenderStats* stats) {
  DrawWorldLayers(p, frame, L, stats);
  DrawPlotBorder(p, L);
  DrawHeader(p, frame.title, frame.texts, L, stats);
  DrawNotes(p, L);
  DrawColorBars(p, L.bars, L);
  DrawFooter(p, frame, L);
  p.FlushAll();
  if (frame.chart && L.chart) DrawChart(p, *frame.chart, *L.chart, L);
  p.FlushAll();
}

}  // namespace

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
  std::unique_ptr<Font> font = Font::Open(font_path, error);
  if (!font) return nullptr;
  std::unique_ptr<Renderer> r(new Renderer());
  r->width_ = width;
  r->height_ = height;
  r->painter_ = Painter::Create(width, height, std::move(font), error);
  if (!r->painter_) return nullptr;
  return r;
}

Renderer::~Renderer() = default;

std::string Renderer::Read(Image* image) {
  if (std::string e = painter_->Finish(); !e.empty()) stats_.warnings.push_back(e);
  image->width = width_;
  image->height = height_;
  image->rgba.assign(painter_->pixels().begin(), painter_->pixels().end());
  return "";
}

std::string Renderer::Render(const Frame& frame, Image* image) {
  if (std::string e = ValidateFrame(frame); !e.empty()) return e;
  Painter& p = *painter_;
  if (!p.MakeCurrent()) return "OSMesaMakeCurrent failed";
  stats_ = RenderStats();
  layout_ = ComputeLayout(frame, width_, height_, p.font());
  const Layout& L = layout_;

  // The whole picture is cleared to the plot's colour, then the margins are painted opaque:
  // llvmpipe clears the whole buffer fast but a scissored clear costs as much as a quad.
  p.Begin(frame.plot_background);
  Rgba bg = frame.background;
  bg.a = 1.0f;
  const double W = width_, H = height_;
  p.Rect(0, 0, W, L.plot.y, bg);
  p.Rect(0, L.plot.Bottom(), W, H - L.plot.Bottom(), bg);
  p.Rect(0, L.plot.y, L.plot.x, L.plot.h, bg);
  p.Rect(L.plot.Right(), L.plot.y, W - L.plot.Right(), L.plot.h, bg);
  p.FlushTriOpaque();

  DrawFramePart(p, frame, L, &stats_);
  return Read(image);
}

std::string Renderer::Render(const Canvas& canvas, Image* image) {
  if (std::string e = ValidateCanvas(canvas); !e.empty()) return e;
  Painter& p = *painter_;
  if (!p.MakeCurrent()) return "OSMesaMakeCurrent failed";
  stats_ = RenderStats();
  canvas_layout_ = ComputeCanvasLayout(canvas, width_, height_, p.font());
  const CanvasLayout& C = canvas_layout_;

  Rgba bg = canvas.background;
  bg.a = 1.0f;
  p.Begin(bg);
  for (size_t i = 0; i < canvas.panels.size(); ++i) {
    const Frame& frame = canvas.panels[i];
    const Layout& L = C.panels[i];
    Rgba plot_bg = frame.plot_background;
    plot_bg.a = 1.0f;
    p.Rect(L.plot.x, L.plot.y, L.plot.w, L.plot.h, plot_bg);
    p.FlushTriOpaque();
    DrawFramePart(p, frame, L, &stats_);
  }
  for (size_t i = 0; i < canvas.charts.size(); ++i) {
    DrawChart(p, canvas.charts[i], C.chart_cells[i], C.header);
  }
  p.FlushAll();
  DrawHeader(p, canvas.title, canvas.texts, C.header, &stats_);
  DrawNotes(p, C.header);
  DrawColorBars(p, C.bars, C.header);
  p.FlushAll();
  if (canvas.chart && C.chart) DrawChart(p, *canvas.chart, *C.chart, C.header);
  p.FlushAll();
  return Read(image);
}

}  // namespace furrow
