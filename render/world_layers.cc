#include "render/world_layers.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "render/contour.h"

namespace furrow {

namespace {

bool Finite(double a) { return std::isfinite(a); }

Rgba Darker(Rgba c, float f) { return {c.r * f, c.g * f, c.b * f, c.a}; }

// Counts skipped items of one kind and says so once, with the count.
class Skipped {
 public:
  Skipped(RenderStats* stats, std::string what) : stats_(stats), what_(std::move(what)) {}
  ~Skipped() {
    if (count_) stats_->warnings.push_back(std::to_string(count_) + " " + what_);
  }
  void Add() {
    ++count_;
    ++stats_->skipped_items;
  }

 private:
  RenderStats* stats_;
  std::string what_;
  int count_ = 0;
};

void DrawGrid(Painter& p, const Frame& f, const Layout& L) {
  const ScalarGrid& g = *f.grid;
  const ColorScale& sc = *L.grid_scale;
  std::vector<uint8_t> rgba(static_cast<size_t>(g.nx) * g.ny * 4);
  for (size_t k = 0; k < g.values.size(); ++k) {
    const double v = g.values[k];
    uint8_t* px = &rgba[k * 4];
    if (!std::isfinite(v)) {
      px[0] = px[1] = px[2] = px[3] = 0;
      continue;
    }
    const Rgba c = MapColor(sc.map, ScalePosition(sc, v));
    px[0] = static_cast<uint8_t>(std::lround(c.r * 255.0f));
    px[1] = static_cast<uint8_t>(std::lround(c.g * 255.0f));
    px[2] = static_cast<uint8_t>(std::lround(c.b * 255.0f));
    px[3] = 255;
  }
  p.UploadImage(g.nx, g.ny, rgba.data());
  const double x0 = L.ToPixelX(g.x0), x1 = L.ToPixelX(g.x0 + g.nx * g.cell_w);
  const double y0 = L.ToPixelY(g.y0), y1 = L.ToPixelY(g.y0 + g.ny * g.cell_h);
  const float opacity = static_cast<float>(std::clamp(g.opacity, 0.0, 1.0));
  // Texture row 0 is the grid's bottom row (v = 0 at world y0, i.e. the lower pixel edge).
  if (g.smooth) {
    // Bilinear between cell centres. Masked texels are (0, 0, 0, 0), valid ones opaque, so
    // the texture is premultiplied as it stands and filters without dark fringes.
    p.DrawImage(x0, y0, x1, y1, opacity, ImageBlend::kPremultiplied);
  } else {
    // Opaque cells need no blending (masked ones are discarded).
    p.DrawImage(x0, y0, x1, y1, opacity, opacity >= 1.0f ? ImageBlend::kOpaque : ImageBlend::kOver);
  }
}

void DrawContour(Painter& p, const Frame& f, const Layout& L) {
  const ScalarGrid& g = *f.grid;
  if (!g.contour_level || !std::isfinite(*g.contour_level)) return;
  std::vector<std::array<double, 4>> segs;
  ContourSegments(g, *g.contour_level, L.grid_scale->log, &segs);
  // One pass, no halo: llvmpipe pays ~1 us per triangle, and a noisy field has many.
  const double w = std::max(1.2, 2.0 * L.scale_factor);
  for (const auto& s : segs) {
    p.Line(L.ToPixelX(s[0]), L.ToPixelY(s[1]), L.ToPixelX(s[2]), L.ToPixelY(s[3]), w,
           g.contour_color, 0.5 * w);
  }
  p.FlushTri();
}

void DrawCircles(Painter& p, const Frame& f, const Layout& L, RenderStats* stats) {
  Skipped bad(stats, "circle(s) with a non-finite position or radius <= 0 were not drawn");
  const ColorScale* sc = L.circle_scale ? &*L.circle_scale : nullptr;
  const float alpha = static_cast<float>(std::clamp(f.circle_alpha, 0.0, 1.0));
  for (const Circle& c : f.circles) {
    if (!Finite(c.x) || !Finite(c.y) || !Finite(c.r) || !(c.r > 0.0)) {
      bad.Add();
      continue;
    }
    Rgba fill =
        (sc && std::isfinite(c.value)) ? MapColor(sc->map, ScalePosition(*sc, c.value)) : c.color;
    fill.a *= alpha;
    const double r = c.r * L.px_per_m;
    const double ow = (f.circle_outline && r >= 2.0) ? std::clamp(0.09 * r, 0.6, 1.6) : 0.0;
    p.Disk(L.ToPixelX(c.x), L.ToPixelY(c.y), r, ow, fill, Darker(fill, 0.62f));
  }
  p.FlushDisks();
}

void DrawPolygons(Painter& p, const Frame& f, const Layout& L, RenderStats* stats) {
  if (f.polygons.empty()) return;
  Skipped bad(stats, "polygon(s) with fewer than 3 finite points were not drawn");
  for (const Polygon& poly : f.polygons) {
    std::vector<std::array<double, 2>> pts;
    for (const Point& q : poly.points) {
      if (Finite(q.x) && Finite(q.y)) pts.push_back({L.ToPixelX(q.x), L.ToPixelY(q.y)});
    }
    if (pts.size() < 3) {
      bad.Add();
      continue;
    }
    // The fill is a fan (convex polygons); its edges are hidden under the outline.
    for (size_t i = 1; i + 1 < pts.size(); ++i) {
      p.Triangle(pts[0][0], pts[0][1], pts[i][0], pts[i][1], pts[i + 1][0], pts[i + 1][1],
                 poly.fill);
    }
    p.FlushTri();
    if (poly.outline_px > 0.0 && Finite(poly.outline_px)) {
      pts.push_back(pts.front());
      p.Path(pts, std::max(1.0, poly.outline_px * L.scale_factor), poly.outline, poly.dashed);
      p.FlushTri();
    }
  }
}

void DrawSegments(Painter& p, const Frame& f, const Layout& L, RenderStats* stats) {
  Skipped bad(stats, "segment(s) with a non-finite coordinate were not drawn");
  for (const Segment& s : f.segments) {
    if (!Finite(s.x0) || !Finite(s.y0) || !Finite(s.x1) || !Finite(s.y1) || !Finite(s.thickness)) {
      bad.Add();
      continue;
    }
    const double w = std::max(1.5, s.thickness * L.px_per_m);
    p.Line(L.ToPixelX(s.x0), L.ToPixelY(s.y0), L.ToPixelX(s.x1), L.ToPixelY(s.y1), w, s.color,
           0.5 * w);
  }
  p.FlushTri();
}

void DrawArrows(Painter& p, const Frame& f, const Layout& L, RenderStats* stats) {
  Skipped bad(stats, "arrow(s) with a non-finite coordinate were not drawn");
  const double k = f.arrows.scale * L.px_per_m;
  for (const Arrow& a : f.arrows.items) {
    if (!Finite(a.x) || !Finite(a.y) || !Finite(a.dx) || !Finite(a.dy)) {
      bad.Add();
      continue;
    }
    const double vx = a.dx * k, vy = -a.dy * k;
    if (std::hypot(vx, vy) < 0.5) continue;  // shorter than half a pixel: nothing to see
    p.Arrow(L.ToPixelX(a.x), L.ToPixelY(a.y), vx, vy, f.arrows.color, L.scale_factor);
  }
  p.FlushArrows();
}

void DrawPolylines(Painter& p, const Frame& f, const Layout& L, RenderStats* stats) {
  Skipped bad(stats, "polyline point(s) with a non-finite coordinate were left out");
  for (const Polyline& pl : f.polylines) {
    std::vector<std::array<double, 2>> pts;
    for (const Point& q : pl.points) {
      if (!Finite(q.x) || !Finite(q.y)) {
        bad.Add();
        continue;
      }
      pts.push_back({L.ToPixelX(q.x), L.ToPixelY(q.y)});
    }
    const double w = std::max(1.0, pl.width_px * L.scale_factor);
    p.Path(pts, w, pl.color, pl.dashed);
  }
  p.FlushTri();
}

void DrawWorldTexts(Painter& p, const Frame& f, const Layout& L, RenderStats* stats) {
  Skipped bad(stats, "text item(s) with a non-finite position were not drawn");
  for (const TextItem& t : f.texts) {
    if (t.placement != TextPlacement::kWorld) continue;
    if (!Finite(t.x) || !Finite(t.y)) {
      bad.Add();
      continue;
    }
    const int px = std::max(8, static_cast<int>(std::lround(L.body_px * t.size)));
    p.HaloText(t.text, L.ToPixelX(t.x), L.ToPixelY(t.y), px, t.color);
  }
  p.FlushText();
}

}  // namespace

void DrawWorldLayers(Painter& p, const Frame& f, const Layout& L, RenderStats* stats) {
  p.Scissor(L.plot);
  if (f.grid && !f.grid_over_circles) DrawGrid(p, f, L);
  DrawCircles(p, f, L, stats);
  if (f.grid && f.grid_over_circles) DrawGrid(p, f, L);
  DrawPolygons(p, f, L, stats);
  DrawSegments(p, f, L, stats);
  if (f.grid) DrawContour(p, f, L);
  DrawPolylines(p, f, L, stats);
  DrawArrows(p, f, L, stats);
  DrawWorldTexts(p, f, L, stats);
  p.NoScissor();
}

}  // namespace furrow
