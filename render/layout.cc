#include "render/layout.h"

#include <algorithm>
#include <cmath>

namespace furrow {

ColorScale ResolveScale(const ColorScale& scale, const std::vector<double>& values) {
  ColorScale s = scale;
  const bool given =
      std::isfinite(s.min) && std::isfinite(s.max) && s.min < s.max && (!s.log || s.min > 0.0);
  if (given) return s;
  double lo = INFINITY, hi = -INFINITY;
  for (double v : values) {
    if (!std::isfinite(v) || (s.log && v <= 0.0)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (!(lo <= hi)) {
    lo = s.log ? 1e-3 : 0.0;
    hi = s.log ? 1.0 : 1.0;
  }
  if (hi <= lo) {
    if (s.log) {
      lo /= 10.0;
      hi *= 10.0;
    } else {
      const double pad = lo == 0.0 ? 1.0 : 0.1 * std::fabs(lo);
      lo -= pad;
      hi += pad;
    }
  }
  s.min = lo;
  s.max = hi;
  return s;
}

std::string AxisTitle(const std::string& label, const std::string& unit) {
  if (unit.empty()) return label;
  if (label.empty()) return unit;
  return label + " (" + unit + ")";
}

std::optional<ColorScale> ResolvedCircleScale(const Frame& frame) {
  bool scaled = false;
  for (const Circle& c : frame.circles) scaled = scaled || std::isfinite(c.value);
  if (!scaled) return std::nullopt;
  std::vector<double> values;
  values.reserve(frame.circles.size());
  for (const Circle& c : frame.circles) values.push_back(c.value);
  return ResolveScale(frame.circle_scale, values);
}

std::optional<ColorScale> ResolvedGridScale(const Frame& frame) {
  if (!frame.grid) return std::nullopt;
  return ResolveScale(frame.grid->scale, frame.grid->values);
}

LayoutMetrics MetricsFor(int width, int height) {
  LayoutMetrics m;
  // One length unit for the whole picture: 120 px at 1920x1080, growing with the area so that
  // 16:9 and 4:3 pictures of the same area get the same text size.
  m.base = std::sqrt(static_cast<double>(width) * height / 144.0);
  m.scale_factor = m.base / 120.0;
  m.body_px = std::clamp(static_cast<int>(std::lround(m.base * 0.21)), 11, 200);
  m.title_px = static_cast<int>(std::lround(m.body_px * 1.2));
  m.small_px = std::max(10, static_cast<int>(std::lround(m.body_px * 0.82)));
  m.margin = std::max(6.0, std::round(m.base * 0.12));
  return m;
}

ColorBarLayout MakeColorBar(const ColorScale& resolved, const Layout& L) {
  ColorBarLayout b;
  b.scale = resolved;
  b.title = AxisTitle(resolved.label, resolved.unit);
  b.tick_length = std::round(L.body_px * 0.3);
  return b;
}

double ColorBarBlockWidth(const ColorBarLayout& b, const Layout& L, Font& font) {
  const double bar_w = std::max(8.0, std::round(L.base * 0.15));
  // Tick labels are measured on provisional ticks; the final ticks depend on the bar height
  // but never have wider labels than these by more than a digit's width.
  std::vector<Tick> t = b.scale.log ? LogTicks(b.scale.min, b.scale.max, 6)
                                    : LinearTicksAtMost(b.scale.min, b.scale.max, 7);
  double lw = 0.0;
  for (const Tick& k : t) lw = std::max(lw, static_cast<double>(font.Measure(k.label, L.small_px)));
  lw += font.Measure("0", L.small_px);
  const double title_w = b.title.empty() ? 0.0 : L.body_px * 1.3;
  return L.margin + bar_w + b.tick_length + 0.3 * L.small_px + lw + title_w;
}

void PlaceColorBar(double block_x, double block_w, double y, double h, const Layout& L,
                   ColorBarLayout* b) {
  const double bar_w = std::max(8.0, std::round(L.base * 0.15));
  b->bar = {block_x + L.margin, y, bar_w, h};
  const int target = std::max(2, static_cast<int>(h / (L.small_px * 2.5)));
  b->ticks = b->scale.log ? LogTicks(b->scale.min, b->scale.max, target)
                          : LinearTicksAtMost(b->scale.min, b->scale.max, std::min(target, 7));
  b->label_x = b->bar.Right() + b->tick_length + 0.3 * L.small_px;
  b->title_x = block_x + block_w - L.body_px * 0.55;
}

std::vector<std::string> WrapText(const std::string& text, double max_w, int px, Font& font) {
  std::vector<std::string> lines;
  std::string line;
  size_t at = 0;
  while (at < text.size()) {
    size_t end = text.find(' ', at);
    if (end == std::string::npos) end = text.size();
    const std::string word = text.substr(at, end - at);
    at = end + 1;
    if (word.empty()) continue;
    const std::string longer = line.empty() ? word : line + " " + word;
    if (!line.empty() && font.Measure(longer, px) > max_w) {
      lines.push_back(line);
      line = word;
    } else {
      line = longer;
    }
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

double LayoutHeader(const std::string& title, const std::vector<TextItem>& texts,
                    const std::vector<std::string>& notes, int note_lines, double x, double top,
                    double max_w, Font& font, Layout* out) {
  Layout& L = *out;
  double y = top;
  if (!title.empty()) {
    y += font.Ascent(L.title_px);
    L.title_baseline = y;
    y += std::round(L.title_px * 0.55);
  }
  const double space = std::round(L.body_px * 1.6);
  double line_w = 0.0;
  std::vector<int> line;
  for (int i = 0; i < static_cast<int>(texts.size()); ++i) {
    if (texts[i].placement != TextPlacement::kHeader) continue;
    const int px = std::max(8, static_cast<int>(std::lround(L.body_px * texts[i].size)));
    const double w = font.Measure(texts[i].text, px);
    if (!line.empty() && line_w + space + w > max_w) {
      L.header_lines.push_back(line);
      line.clear();
      line_w = 0.0;
    }
    line_w += (line.empty() ? 0.0 : space) + w;
    line.push_back(i);
  }
  if (!line.empty()) L.header_lines.push_back(line);
  for (size_t k = 0; k < L.header_lines.size(); ++k) {
    y += font.Ascent(L.body_px) + (k == 0 && title.empty() ? 0 : L.body_px * 0.35);
    L.header_baselines.push_back(std::round(y));
    y += font.Descent(L.body_px);
  }
  // Notes: centred lines on a pale band, as many lines as reserved (or as they need), so
  // that a video's layout holds still while notes come and go.
  const double pad = std::round(L.body_px * 0.4);
  for (const std::string& note : notes) {
    for (std::string& l : WrapText(note, max_w - 2 * pad, L.body_px, font)) {
      L.note_lines.push_back(std::move(l));
    }
  }
  const int lines = std::max(note_lines, static_cast<int>(L.note_lines.size()));
  if (lines > 0) {
    y += std::round(L.body_px * 0.5);
    const double band_top = std::round(y);
    y += pad;
    for (int k = 0; k < lines; ++k) {
      y += font.Ascent(L.body_px) + (k == 0 ? 0 : L.body_px * 0.3);
      L.note_baselines.push_back(std::round(y));
      y += font.Descent(L.body_px);
    }
    y += pad;
    L.notes_band = PixelRect{x, band_top, max_w, std::round(y) - band_top};
  }
  return y;
}

Layout ComputeLayout(const Frame& frame, int width, int height, Font& font) {
  return LayoutFrame(frame, width, height, MetricsFor(width, height),
                     FrameArea{PixelRect{0.0, 0.0, double(width), double(height)}}, font);
}

Layout LayoutFrame(const Frame& frame, int width, int height, const LayoutMetrics& m,
                   const FrameArea& where, Font& font) {
  Layout L;
  L.width = width;
  L.height = height;
  L.area = where.area;
  L.world = frame.world;
  const PixelRect& A = where.area;
  L.base = m.base;
  L.scale_factor = m.scale_factor;
  L.body_px = m.body_px;
  L.title_px = m.title_px;
  L.small_px = m.small_px;
  L.margin = m.margin;
  const double gap = L.margin;

  // Header: the title, then the header texts, wrapped to the area's width, then the notes.
  const double y = LayoutHeader(frame.title, frame.texts, frame.notes, frame.note_lines,
                                A.x + L.margin, A.y + L.margin, A.w - 2 * L.margin, font, &L);
  const double header_bottom = std::round(y + gap * 0.8);

  // Footer (legends under the plot): scale bar, arrow legend, line legends.
  bool footer = frame.scale_bar || frame.arrows.legend_length > 0.0;
  for (const Polyline& p : frame.polylines) footer = footer || !p.label.empty();
  for (const Polygon& p : frame.polygons) footer = footer || !p.label.empty();
  if (frame.grid && frame.grid->contour_level && !frame.grid->contour_label.empty()) footer = true;
  const double footer_h = footer ? std::round(L.body_px * 2.0) : 0.0;

  // Colour bars on the right of the plot.
  L.circle_scale = ResolvedCircleScale(frame);
  if (L.circle_scale && where.circle_bar) {
    L.circle_bar = static_cast<int>(L.bars.size());
    L.bars.push_back(MakeColorBar(*L.circle_scale, L));
  }
  L.grid_scale = ResolvedGridScale(frame);
  if (L.grid_scale) {
    if (where.grid_bar) {
      L.grid_bar = static_cast<int>(L.bars.size());
      L.bars.push_back(MakeColorBar(*L.grid_scale, L));
    }
  }
  std::vector<double> block_w;
  double right_w = 0.0;
  for (ColorBarLayout& b : L.bars) {
    const double w = ColorBarBlockWidth(b, L, font);
    block_w.push_back(w);
    right_w += w;
  }

  // The plot: the largest rectangle of the world's aspect that fits what is left.
  const double avail_w = A.w - 2 * L.margin - right_w;
  const double avail_top = header_bottom;
  const double avail_h = (A.y + A.h) - avail_top - footer_h - L.margin;
  const double ww = frame.world.Width(), wh = frame.world.Height();
  double s = std::max(1e-9, std::min(avail_w / ww, avail_h / wh));

  bool chart_below = false;
  double chart_h = 0.0;
  if (frame.chart) {
    const ChartPlacement p = frame.chart->placement;
    const double spare = avail_h - wh * s;
    if (p == ChartPlacement::kBelow || (p == ChartPlacement::kAuto && spare >= 0.22 * A.h)) {
      chart_below = true;
      chart_h = std::clamp(spare - gap, 0.22 * A.h, 0.34 * A.h);
      s = std::max(1e-9, std::min(avail_w / ww, (avail_h - chart_h - gap) / wh));
    }
  }
  L.px_per_m = s;
  const double plot_w = std::floor(ww * s), plot_h = std::floor(wh * s);
  const double group_w = plot_w + right_w;
  const double group_h = plot_h + footer_h + (chart_below ? chart_h + gap : 0.0);
  const double x0 = std::round(A.x + L.margin + (A.w - 2 * L.margin - group_w) * 0.5);
  const double y0 =
      std::round(avail_top + std::max(0.0, ((A.y + A.h) - L.margin - avail_top - group_h) * 0.5));
  L.plot = {x0, y0, plot_w, plot_h};
  L.content_height = (avail_top - A.y) + group_h + L.margin;
  L.px_per_m = plot_w / ww;  // exact fit of the floored width
  L.header_x = L.plot.x;
  L.footer_baseline = std::round(L.plot.Bottom() + footer_h * 0.5 + font.Ascent(L.body_px) * 0.5);

  double bx = L.plot.Right();
  for (size_t i = 0; i < L.bars.size(); ++i) {
    PlaceColorBar(bx, block_w[i], L.plot.y, L.plot.h, L, &L.bars[i]);
    bx += block_w[i];
  }

  if (frame.chart) {
    const Chart& c = *frame.chart;
    if (chart_below) {
      const double top = L.plot.Bottom() + footer_h + gap * 0.5;
      L.chart = PixelRect{L.plot.x, top, L.plot.w, std::round(chart_h)};
    } else {
      const double cw = std::round(L.plot.w * std::clamp(c.inset_width, 0.15, 1.0));
      const double ch = std::round(L.plot.h * std::clamp(c.inset_height, 0.15, 1.0));
      const double inset = std::round(gap * 0.6);
      const double cx = c.placement == ChartPlacement::kInsetTopLeft ? L.plot.x + inset
                                                                     : L.plot.Right() - inset - cw;
      L.chart = PixelRect{cx, L.plot.y + inset, cw, ch};
    }
  }
  return L;
}

}  // namespace furrow
