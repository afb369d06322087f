#include "render/chart_painter.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "render/decorations.h"
#include "render/ticks.h"

namespace furrow {

namespace {

bool Finite(double a) { return std::isfinite(a); }

constexpr Rgba kGridLine = {0.88f, 0.88f, 0.88f, 1.0f};
// Series colours when the chart gives none (Okabe-Ito: blue, vermillion, green, ...).
constexpr Rgba kPalette[] = {{0.0f, 0.447f, 0.698f, 1.0f},   {0.835f, 0.369f, 0.0f, 1.0f},
                             {0.0f, 0.62f, 0.451f, 1.0f},    {0.8f, 0.475f, 0.655f, 1.0f},
                             {0.337f, 0.706f, 0.914f, 1.0f}, {0.902f, 0.624f, 0.0f, 1.0f}};

}  // namespace

void DrawChart(Painter& p, const Chart& c, const PixelRect& P, const Layout& L) {
  Font& font = p.font();
  const int sp = L.small_px;
  const double asc = font.Ascent(sp), desc = font.Descent(sp);
  const double lw = std::max(1.0, std::round(L.scale_factor));
  const double pad = std::round(sp * 0.6), tick = std::round(sp * 0.35);

  // x as the axis spaces it: log10 x on a log axis (where x <= 0 has no place: NaN).
  auto XV = [&](double v) { return !c.x_log ? v : v > 0.0 ? std::log10(v) : NAN; };
  // Data range: every finite point of every series; y always includes 0 (forces).
  double xlo = INFINITY, xhi = -INFINITY, ylo = 0.0, yhi = 0.0;
  bool any = false;
  auto extend = [&](double x, double y) {
    if (!Finite(x) || !Finite(y)) return;
    any = true;
    xlo = std::min(xlo, x);
    xhi = std::max(xhi, x);
    ylo = std::min(ylo, y);
    yhi = std::max(yhi, y);
  };
  for (const ChartSeries& s : c.series) {
    for (size_t i = 0; i < s.x.size(); ++i) {
      const double x = XV(s.x[i]);
      if (!Finite(x) || !Finite(s.y[i])) continue;
      extend(x, s.y[i]);
      // Bands and error bars are part of what the chart shows: they stay inside the axes.
      if (!s.band_lo.empty()) {
        extend(x, s.band_lo[i]);
        extend(x, s.band_hi[i]);
      }
      const double ex = s.x_err.empty() || !Finite(s.x_err[i]) ? 0.0 : std::fabs(s.x_err[i]);
      const double ey = s.y_err.empty() || !Finite(s.y_err[i]) ? 0.0 : std::fabs(s.y_err[i]);
      extend(x, s.y[i] - ey);
      extend(x, s.y[i] + ey);
      extend(XV(s.x[i] - ex), s.y[i]);
      extend(XV(s.x[i] + ex), s.y[i]);
    }
  }
  if (!any) {
    xlo = 0.0;
    xhi = 1.0;
    ylo = 0.0;
    yhi = 1.0;
  }
  // Fixed ranges win over the data's (y still includes 0).
  if (Finite(XV(c.x_min))) xlo = XV(c.x_min);
  if (Finite(XV(c.x_max))) xhi = XV(c.x_max);
  if (Finite(c.y_min)) ylo = std::min(c.y_min, 0.0);
  if (Finite(c.y_max)) yhi = std::max(c.y_max, 0.0);
  bool legend = false;
  for (const ChartSeries& s : c.series) legend = legend || !s.label.empty();
  const int tp = L.body_px;
  const double title_h =
      c.title.empty() ? 0.0 : font.Ascent(tp) + font.Descent(tp) + std::round(pad * 0.5);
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
    const int xcount = static_cast<int>(A.w / (sp * 4.0)) + 1;
    xticks = c.x_log ? LogTicks(std::pow(10.0, xlo), std::pow(10.0, xhi), xcount)
                     : LinearTicksAtMost(xlo, xhi, xcount);
    yticks = LinearTicksAtMost(ylo, yhi, static_cast<int>(A.h / (sp * 2.2)) + 1);
    double ylab_w = 0.0;
    for (const Tick& t : yticks) ylab_w = std::max(ylab_w, double(font.Measure(t.label, sp)));
    const double last_half = xticks.empty() ? 0.0 : 0.5 * font.Measure(xticks.back().label, sp);
    A.x = std::round(P.x + pad + (ytitle.empty() ? 0.0 : asc + desc + pad * 0.6) + ylab_w + tick +
                     pad * 0.5);
    // Below the title and the legend row (and half a label, so the top tick label fits).
    A.y = std::round(P.y + pad + title_h + (!legend ? 0.0 : asc + desc + pad * 0.5) + asc * 0.5);
    const double right = std::round(P.Right() - pad - std::max(0.0, last_half - pad));
    const double bottom =
        std::round(P.Bottom() - pad - (xtitle.empty() ? 0.0 : asc + desc + pad * 0.4) -
                   (asc + desc) - tick - pad * 0.3);
    A.w = right - A.x;
    A.h = bottom - A.y;
  }
  if (A.w < 20 || A.h < 20) return;  // too small to say anything

  // Panel, grid lines, box, ticks, labels.
  p.Rect(P.x, P.y, P.w, P.h, {1.0f, 1.0f, 1.0f, 0.88f});
  p.Rect(P.x, P.y, P.w, lw, {0.6f, 0.6f, 0.6f, 1.0f});
  p.Rect(P.x, P.Bottom() - lw, P.w, lw, {0.6f, 0.6f, 0.6f, 1.0f});
  p.Rect(P.x, P.y, lw, P.h, {0.6f, 0.6f, 0.6f, 1.0f});
  p.Rect(P.Right() - lw, P.y, lw, P.h, {0.6f, 0.6f, 0.6f, 1.0f});
  auto X = [&](double v) { return A.x + (XV(v) - xlo) / (xhi - xlo) * A.w; };
  auto Y = [&](double v) { return A.Bottom() - (v - ylo) / (yhi - ylo) * A.h; };
  for (const Tick& t : xticks) p.Rect(std::round(X(t.value)), A.y, lw, A.h, kGridLine);
  for (const Tick& t : yticks) p.Rect(A.x, std::round(Y(t.value)), A.w, lw, kGridLine);
  if (ylo < 0.0 && yhi > 0.0) p.Rect(A.x, std::round(Y(0.0)), A.w, lw, {0.55f, 0.55f, 0.55f, 1});
  p.Rect(A.x, A.y, A.w, lw, kInk);
  p.Rect(A.x, A.Bottom(), A.w + lw, lw, kInk);
  p.Rect(A.x, A.y, lw, A.h, kInk);
  p.Rect(A.Right(), A.y, lw, A.h, kInk);
  for (const Tick& t : xticks) {
    const double x = std::round(X(t.value));
    p.Rect(x, A.Bottom(), lw, tick, kInk);
    p.Text(t.label, x - 0.5 * font.Measure(t.label, sp), A.Bottom() + tick + asc + pad * 0.3, sp,
           kInk);
  }
  for (const Tick& t : yticks) {
    const double y = std::round(Y(t.value));
    p.Rect(A.x - tick, y, tick, lw, kInk);
    p.Text(t.label, A.x - tick - pad * 0.4 - font.Measure(t.label, sp), y + 0.5 * asc, sp, kInk);
  }
  if (!xtitle.empty()) {
    p.Text(xtitle, A.x + 0.5 * (A.w - font.Measure(xtitle, sp)), P.Bottom() - pad - desc, sp, kInk);
  }
  if (!ytitle.empty()) {
    p.Text(ytitle, P.x + pad + asc, A.y + 0.5 * (A.h + font.Measure(ytitle, sp)), sp, kInk, true);
  }
  if (!c.title.empty())
    p.Text(c.title, P.x + pad, std::round(P.y + pad + font.Ascent(tp)), tp, kInk);
  p.FlushTri();
  p.FlushText();

  // Series, clipped to the axes box: the bands first, under every line.
  p.Scissor(A);
  const double sw = std::max(1.2, 2.2 * L.scale_factor);
  int palette = 0;
  std::vector<Rgba> colors;
  for (const ChartSeries& s : c.series) {
    colors.push_back(s.color.a > 0.0f ? s.color : kPalette[palette++ % 6]);
  }
  for (size_t k = 0; k < c.series.size(); ++k) {
    const ChartSeries& s = c.series[k];
    if (s.band_lo.empty()) continue;
    Rgba fill = colors[k];
    fill.a *= 0.22f;
    auto ok = [&](size_t i) {
      return Finite(XV(s.x[i])) && Finite(s.band_lo[i]) && Finite(s.band_hi[i]);
    };
    for (size_t i = 0; i + 1 < s.x.size(); ++i) {
      if (!ok(i) || !ok(i + 1)) continue;
      const double x0 = X(s.x[i]), x1 = X(s.x[i + 1]);
      p.Triangle(x0, Y(s.band_lo[i]), x0, Y(s.band_hi[i]), x1, Y(s.band_hi[i + 1]), fill);
      p.Triangle(x0, Y(s.band_lo[i]), x1, Y(s.band_hi[i + 1]), x1, Y(s.band_lo[i + 1]), fill);
    }
  }
  p.FlushTri();
  const double dot = std::max(2.5, 5.0 * L.scale_factor);
  for (size_t k = 0; k < c.series.size(); ++k) {
    const ChartSeries& s = c.series[k];
    const Rgba col = colors[k];
    if (s.markers) {
      // A scatter: error bars, then a dot on each point.
      for (size_t i = 0; i < s.x.size(); ++i) {
        if (!Finite(XV(s.x[i])) || !Finite(s.y[i])) continue;
        const double px = X(s.x[i]), py = Y(s.y[i]);
        if (!s.x_err.empty() && Finite(s.x_err[i])) {
          p.Line(X(s.x[i] - s.x_err[i]), py, X(s.x[i] + s.x_err[i]), py, 0.6 * sw, col, 0);
        }
        if (!s.y_err.empty() && Finite(s.y_err[i])) {
          p.Line(px, Y(s.y[i] - s.y_err[i]), px, Y(s.y[i] + s.y_err[i]), 0.6 * sw, col, 0);
        }
        p.Disk(px, py, dot, 1.0, col, kInk);
      }
      continue;
    }
    std::vector<std::array<double, 2>> pts;
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!Finite(XV(s.x[i])) || !Finite(s.y[i])) {
        p.Path(pts, sw, col, s.dashed);
        pts.clear();
        continue;
      }
      pts.push_back({X(s.x[i]), Y(s.y[i])});
    }
    p.Path(pts, sw, col, s.dashed);
    if (pts.size() == 1) p.Rect(pts[0][0] - sw, pts[0][1] - sw, 2 * sw, 2 * sw, col);
  }
  p.FlushTri();
  p.FlushDisks();
  p.NoScissor();

  // Legend: one row above the axes, right-aligned, so that it never hides a curve.
  if (legend) {
    const double sample = std::round(sp * 1.6), space = std::round(sp * 1.0);
    double total = 0.0;
    for (const ChartSeries& s : c.series) {
      if (!s.label.empty()) total += sample + pad * 0.5 + font.Measure(s.label, sp) + space;
    }
    double lx = std::max(A.x, A.Right() - (total - space));
    const double base = std::round(P.y + pad + title_h + asc);
    for (size_t i = 0; i < c.series.size(); ++i) {
      if (c.series[i].label.empty()) continue;
      const double ly = base - asc * 0.4;
      if (c.series[i].markers) {
        p.Disk(lx + 0.5 * sample, ly, dot, 1.0, colors[i], kInk);
      } else if (c.series[i].dashed) {
        p.Path({{lx, ly}, {lx + sample, ly}}, sw, colors[i], true);
      } else {
        p.Line(lx, ly, lx + sample, ly, sw, colors[i], 0);
      }
      lx += sample + pad * 0.5;
      lx += p.Text(c.series[i].label, lx, base, sp, kInk) + space;
    }
    p.FlushTri();
    p.FlushDisks();
    p.FlushText();
  }
}

}  // namespace furrow
