#include "render/decorations.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace furrow {

namespace {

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

// `text` without its last UTF-8 code point.
std::string TrimLastCodePoint(std::string text) {
  while (!text.empty()) {
    const unsigned char c = static_cast<unsigned char>(text.back());
    text.pop_back();
    if ((c & 0xC0) != 0x80) break;  // not a continuation byte: a whole code point is gone
  }
  return text;
}

}  // namespace

void DrawPlotBorder(Painter& p, const Layout& L) {
  const double lw = std::max(1.0, std::round(L.scale_factor));
  const Rgba border = {0.55f, 0.55f, 0.55f, 1.0f};
  p.Rect(L.plot.x - lw, L.plot.y - lw, L.plot.w + 2 * lw, lw, border);
  p.Rect(L.plot.x - lw, L.plot.Bottom(), L.plot.w + 2 * lw, lw, border);
  p.Rect(L.plot.x - lw, L.plot.y, lw, L.plot.h, border);
  p.Rect(L.plot.Right(), L.plot.y, lw, L.plot.h, border);
}

void DrawHeader(Painter& p, const std::string& title, const std::vector<TextItem>& texts,
                const Layout& L, RenderStats* stats) {
  const double x = L.header_x;
  if (!title.empty()) p.Text(title, x, L.title_baseline, L.title_px, kInk);
  const double space = std::round(L.body_px * 1.6);
  for (size_t k = 0; k < L.header_lines.size(); ++k) {
    double pen = x;
    for (int i : L.header_lines[k]) {
      const TextItem& t = texts[i];
      const int px = std::max(8, static_cast<int>(std::lround(L.body_px * t.size)));
      pen += p.Text(t.text, pen, L.header_baselines[k], px, t.color) + space;
    }
  }
  int bad = 0;
  for (const TextItem& t : texts) {
    if (t.placement != TextPlacement::kPixel) continue;
    if (!std::isfinite(t.x) || !std::isfinite(t.y)) {
      ++bad;
      ++stats->skipped_items;
      continue;
    }
    const int px = std::max(8, static_cast<int>(std::lround(L.body_px * t.size)));
    p.Text(t.text, t.x, t.y, px, t.color);
  }
  if (bad) {
    stats->warnings.push_back(std::to_string(bad) +
                              " pixel text item(s) with a non-finite position were not drawn");
  }
}

void DrawNotes(Painter& p, const Layout& L) {
  if (!L.notes_band) return;
  const PixelRect& band = *L.notes_band;
  p.Rect(band.x, band.y, band.w, band.h, {1.0f, 0.96f, 0.80f, 1.0f});
  p.Rect(band.x, band.y, std::max(2.0, std::round(3.0 * L.scale_factor)), band.h,
         {0.85f, 0.55f, 0.05f, 1.0f});
  // The band lies under its text: draw it before the text batch is flushed.
  p.FlushTri();
  const Rgba ink = {0.30f, 0.18f, 0.0f, 1.0f};
  for (size_t k = 0; k < L.note_lines.size() && k < L.note_baselines.size(); ++k) {
    const double w = p.font().Measure(L.note_lines[k], L.body_px);
    p.Text(L.note_lines[k], band.x + 0.5 * (band.w - w), L.note_baselines[k], L.body_px, ink);
  }
}

void DrawColorBars(Painter& p, const std::vector<ColorBarLayout>& bars, const Layout& L) {
  const int sp = L.small_px;
  const double asc = p.font().Ascent(sp);
  const double lw = std::max(1.0, std::round(L.scale_factor));
  for (const ColorBarLayout& b : bars) {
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
    p.UploadImage(1, rows, texels.data());
    p.DrawImage(b.bar.x, b.bar.y + rows, b.bar.Right(), b.bar.y, 1.0f, ImageBlend::kOver);
    // Frame around the gradient, ticks and their labels.
    p.Rect(b.bar.x - lw, b.bar.y - lw, b.bar.w + 2 * lw, lw, kInk);
    p.Rect(b.bar.x - lw, b.bar.Bottom(), b.bar.w + 2 * lw, lw, kInk);
    p.Rect(b.bar.x - lw, b.bar.y, lw, b.bar.h, kInk);
    p.Rect(b.bar.Right(), b.bar.y, lw, b.bar.h, kInk);
    for (const Tick& t : b.ticks) {
      const double y = std::round(b.bar.Bottom() - t.position * b.bar.h);
      p.Rect(b.bar.Right(), y - 0.5 * lw, b.tick_length, lw, kInk);
      p.Text(t.label, b.label_x, y + asc * 0.5, sp, kInk);
    }
    if (!b.title.empty()) {
      // A title longer than its bar (a short panel's) is set smaller, down to 3/4 of the
      // small text size, then cut with an ellipsis.
      int bp = L.body_px;
      const int smallest = std::max(8, static_cast<int>(0.75 * L.small_px));
      while (bp > smallest && p.font().Measure(b.title, bp) > b.bar.h) --bp;
      std::string title = b.title;
      while (title.size() > 1 && p.font().Measure(title, bp) > b.bar.h) {
        title = TrimLastCodePoint(TrimLastCodePoint(title)) + "…";
      }
      const double w = p.font().Measure(title, bp);
      const double ox = b.title_x + 0.5 * (p.font().Ascent(bp) - p.font().Descent(bp));
      p.Text(title, ox, b.bar.y + 0.5 * (b.bar.h + w), bp, kInk, /*rotated=*/true);
    }
  }
}

void DrawFooter(Painter& p, const Frame& f, const Layout& L) {
  Font& font = p.font();
  const int bp = L.body_px;
  // Items that would run past the area's right margin are left out, whole.
  const double limit = L.area.Right() - L.margin;
  auto fits = [&](double pen, double graphic, const std::string& label) {
    return pen + graphic + std::round(bp * 0.45) + font.Measure(label, bp) <= limit;
  };
  const double base = L.footer_baseline;
  const double mid = base - font.Ascent(bp) * 0.45;  // optical middle of the text line
  const double space = std::round(bp * 1.4), pad = std::round(bp * 0.45);
  double pen = L.plot.x;
  const double lw = std::max(1.0, std::round(L.scale_factor * 1.2));
  if (f.scale_bar) {
    // The largest 1-2-5 length not longer than a fifth of the world's width.
    const double target = 0.2 * f.world.Width();
    double len = std::pow(10.0, std::floor(std::log10(target)));
    if (5 * len <= target) {
      len *= 5;
    } else if (2 * len <= target) {
      len *= 2;
    }
    const double px = std::round(len * L.px_per_m);
    const double th = std::max(2.0, std::round(bp * 0.22));
    if (!fits(pen, px, LengthLabel(len))) return;
    p.Rect(pen, std::round(mid - th * 0.5), px, th, kInk);
    p.Rect(pen, std::round(mid - th * 1.5), lw, th * 3, kInk);
    p.Rect(pen + px - lw, std::round(mid - th * 1.5), lw, th * 3, kInk);
    pen += px + pad;
    pen += p.Text(LengthLabel(len), pen, base, bp, kInk) + space;
  }
  if (f.arrows.legend_length > 0.0 && std::isfinite(f.arrows.legend_length)) {
    const double px = f.arrows.legend_length * f.arrows.scale * L.px_per_m;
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
    if (px >= 1.0) p.Arrow(pen, mid, px, 0.0, f.arrows.color, L.scale_factor);
    pen += px + pad;
    pen += p.Text(label, pen, base, bp, kInk) + space;
  }
  const double sample = std::round(bp * 2.2);
  for (const Polygon& poly : f.polygons) {
    if (poly.label.empty()) continue;
    if (!fits(pen, sample, poly.label)) return;
    const double h = std::round(bp * 0.8);
    p.Rect(pen, std::round(mid - 0.5 * h), sample, h, poly.fill);
    const double w = std::max(1.0, poly.outline_px * L.scale_factor);
    p.Path({{pen, mid - 0.5 * h},
            {pen + sample, mid - 0.5 * h},
            {pen + sample, mid + 0.5 * h},
            {pen, mid + 0.5 * h},
            {pen, mid - 0.5 * h}},
           w, poly.outline, poly.dashed);
    pen += sample + pad;
    pen += p.Text(poly.label, pen, base, bp, kInk) + space;
  }
  for (const Polyline& pl : f.polylines) {
    if (pl.label.empty()) continue;
    if (!fits(pen, sample, pl.label)) return;
    const double w = std::max(1.0, pl.width_px * L.scale_factor);
    p.Path({{pen, mid}, {pen + sample, mid}}, w, pl.color, pl.dashed);
    pen += sample + pad;
    pen += p.Text(pl.label, pen, base, bp, kInk) + space;
  }
  if (f.grid && f.grid->contour_level && !f.grid->contour_label.empty()) {
    if (!fits(pen, sample, f.grid->contour_label)) return;
    const double w = std::max(1.2, 2.0 * L.scale_factor);
    // A dark edge under the sample: the usual white contour would vanish on the page.
    p.Line(pen, mid, pen + sample, mid, w + 2.0, {0.0f, 0.0f, 0.0f, 0.6f}, 0);
    p.Line(pen, mid, pen + sample, mid, w, f.grid->contour_color, 0);
    pen += sample + pad;
    pen += p.Text(f.grid->contour_label, pen, base, bp, kInk) + space;
  }
}

}  // namespace furrow
