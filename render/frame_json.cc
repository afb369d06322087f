// JSON layout (all lengths in metres; colours [r, g, b, a] in 0..1; NaN as null):
// { "world": [x0, y0, x1, y1], "title": "...",
//   "texts": [{"text", "placement": "header"|"world"|"pixel", "x", "y", "color", "size"}],
//   "circle_scale": {"colormap", "min", "max", "log", "label", "unit"},
//   "circle_alpha", "circle_outline", "circle_color": default colour of flat circles,
//   "circles": [[x, y, r], [x, y, r, value], ...],
//   "segments": [{"p": [x0, y0, x1, y1], "thickness", "color"}],
//   "arrows": {"scale", "legend_length", "legend_unit", "legend_unit_factor", "legend_label",
//              "color", "items": [[x, y, dx, dy], ...]},
//   "grid": {"x0", "y0", "cell_w", "cell_h", "nx", "ny", "values": [...], "scale": {...},
//            "opacity", "smooth", "contour_level", "contour_color", "contour_label"},
//   "grid_over_circles", "polylines": [{"points": [[x, y], ...], "color", "width_px",
//   "dashed", "label"}], "polygons": [{"points", "fill", "outline", "outline_px", "dashed",
//   "label"}], "notes": ["..."], "note_lines",
//   "chart": {"series": [{"label", "x", "y", "color", "dashed"}], "x_label",
//   "x_unit", "y_label", "y_unit", "placement": "auto"|"top-right"|"top-left"|"below",
//   "inset_width", "inset_height", "x_min", "x_max", "y_min", "y_max", "x_log"}, "scale_bar",
//   "background", "plot_background" }
#include "render/frame_json.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace furrow {
namespace {

using nlohmann::json;

// Reading: every accessor names its key in the error it throws.
struct BadKey {
  std::string message;
};

double Num(const json& j, const std::string& where) {
  if (j.is_null()) return NAN;
  if (!j.is_number()) throw BadKey{where + ": expected a number"};
  return j.get<double>();
}

template <typename T>
T Get(const json& obj, const char* key, T fallback, const std::string& where) {
  auto it = obj.find(key);
  if (it == obj.end()) return fallback;
  try {
    if constexpr (std::is_same_v<T, double>)
      return Num(*it, where + "." + key);
    else
      return it->get<T>();
  } catch (const json::exception&) {
    throw BadKey{where + "." + key + ": wrong type"};
  }
}

Rgba Color(const json& obj, const char* key, Rgba fallback, const std::string& where) {
  auto it = obj.find(key);
  if (it == obj.end()) return fallback;
  if (!it->is_array() || (it->size() != 3 && it->size() != 4)) {
    throw BadKey{where + "." + key + ": expected [r, g, b] or [r, g, b, a]"};
  }
  Rgba c;
  c.r = static_cast<float>(Num((*it)[0], where + "." + key));
  c.g = static_cast<float>(Num((*it)[1], where + "." + key));
  c.b = static_cast<float>(Num((*it)[2], where + "." + key));
  c.a = it->size() == 4 ? static_cast<float>(Num((*it)[3], where + "." + key)) : 1.0f;
  return c;
}

std::vector<double> Numbers(const json& j, const std::string& where) {
  if (!j.is_array()) throw BadKey{where + ": expected an array of numbers"};
  std::vector<double> v;
  v.reserve(j.size());
  for (const json& x : j) v.push_back(Num(x, where));
  return v;
}

ColorScale Scale(const json& obj, const char* key, const std::string& where) {
  ColorScale s;
  auto it = obj.find(key);
  if (it == obj.end()) return s;
  const std::string w = where + "." + key;
  const std::string map = Get<std::string>(*it, "colormap", "viridis", w);
  if (!ParseColormap(map, &s.map)) {
    throw BadKey{w + ".colormap: '" + map + "' is not one of viridis, magma, cividis, diverging"};
  }
  s.min = Get<double>(*it, "min", 0.0, w);
  s.max = Get<double>(*it, "max", 0.0, w);
  s.log = Get<bool>(*it, "log", false, w);
  s.label = Get<std::string>(*it, "label", "", w);
  s.unit = Get<std::string>(*it, "unit", "", w);
  return s;
}

void Parse(const json& j, Frame* f) {
  if (!j.is_object()) throw BadKey{"frame: expected a JSON object"};
  const std::string w = "frame";
  if (auto it = j.find("world"); it != j.end()) {
    const std::vector<double> r = Numbers(*it, "frame.world");
    if (r.size() != 4) throw BadKey{"frame.world: expected [x0, y0, x1, y1]"};
    f->world = {r[0], r[1], r[2], r[3]};
  }
  f->title = Get<std::string>(j, "title", "", w);
  for (const json& t : j.value("texts", json::array())) {
    TextItem item;
    item.text = Get<std::string>(t, "text", "", "frame.texts[]");
    const std::string p = Get<std::string>(t, "placement", "header", "frame.texts[]");
    if (p == "header")
      item.placement = TextPlacement::kHeader;
    else if (p == "world")
      item.placement = TextPlacement::kWorld;
    else if (p == "pixel")
      item.placement = TextPlacement::kPixel;
    else
      throw BadKey{"frame.texts[].placement: '" + p + "' is not header, world or pixel"};
    item.x = Get<double>(t, "x", 0.0, "frame.texts[]");
    item.y = Get<double>(t, "y", 0.0, "frame.texts[]");
    item.color = Color(t, "color", item.color, "frame.texts[]");
    item.size = Get<double>(t, "size", 1.0, "frame.texts[]");
    f->texts.push_back(item);
  }
  f->circle_scale = Scale(j, "circle_scale", w);
  f->circle_alpha = Get<double>(j, "circle_alpha", 1.0, w);
  f->circle_outline = Get<bool>(j, "circle_outline", true, w);
  const Rgba circle_color = Color(j, "circle_color", Circle().color, w);
  for (const json& c : j.value("circles", json::array())) {
    const std::vector<double> v = Numbers(c, "frame.circles[]");
    if (v.size() != 3 && v.size() != 4)
      throw BadKey{"frame.circles[]: expected [x, y, r(, value)]"};
    Circle circle;
    circle.x = v[0];
    circle.y = v[1];
    circle.r = v[2];
    circle.value = v.size() == 4 ? v[3] : kNoValue;
    circle.color = circle_color;
    f->circles.push_back(circle);
  }
  for (const json& s : j.value("segments", json::array())) {
    const std::vector<double> p = Numbers(s.value("p", json::array()), "frame.segments[].p");
    if (p.size() != 4) throw BadKey{"frame.segments[].p: expected [x0, y0, x1, y1]"};
    Segment seg;
    seg.x0 = p[0];
    seg.y0 = p[1];
    seg.x1 = p[2];
    seg.y1 = p[3];
    seg.thickness = Get<double>(s, "thickness", seg.thickness, "frame.segments[]");
    seg.color = Color(s, "color", seg.color, "frame.segments[]");
    f->segments.push_back(seg);
  }
  if (auto it = j.find("arrows"); it != j.end()) {
    const std::string aw = "frame.arrows";
    ArrowLayer& a = f->arrows;
    a.scale = Get<double>(*it, "scale", a.scale, aw);
    a.legend_length = Get<double>(*it, "legend_length", a.legend_length, aw);
    a.legend_unit = Get<std::string>(*it, "legend_unit", a.legend_unit, aw);
    a.legend_unit_factor = Get<double>(*it, "legend_unit_factor", a.legend_unit_factor, aw);
    a.legend_label = Get<std::string>(*it, "legend_label", a.legend_label, aw);
    a.color = Color(*it, "color", a.color, aw);
    for (const json& item : it->value("items", json::array())) {
      const std::vector<double> v = Numbers(item, "frame.arrows.items[]");
      if (v.size() != 4) throw BadKey{"frame.arrows.items[]: expected [x, y, dx, dy]"};
      a.items.push_back({v[0], v[1], v[2], v[3]});
    }
  }
  if (auto it = j.find("grid"); it != j.end() && !it->is_null()) {
    const std::string gw = "frame.grid";
    ScalarGrid g;
    g.x0 = Get<double>(*it, "x0", 0.0, gw);
    g.y0 = Get<double>(*it, "y0", 0.0, gw);
    g.cell_w = Get<double>(*it, "cell_w", 0.0, gw);
    g.cell_h = Get<double>(*it, "cell_h", 0.0, gw);
    g.nx = Get<int>(*it, "nx", 0, gw);
    g.ny = Get<int>(*it, "ny", 0, gw);
    g.values = Numbers(it->value("values", json::array()), gw + ".values");
    g.scale = Scale(*it, "scale", gw);
    g.opacity = Get<double>(*it, "opacity", 1.0, gw);
    g.smooth = Get<bool>(*it, "smooth", false, gw);
    if (it->contains("contour_level") && !(*it)["contour_level"].is_null()) {
      g.contour_level = Get<double>(*it, "contour_level", 0.0, gw);
    }
    g.contour_color = Color(*it, "contour_color", g.contour_color, gw);
    g.contour_label = Get<std::string>(*it, "contour_label", "", gw);
    f->grid = g;
  }
  f->grid_over_circles = Get<bool>(j, "grid_over_circles", false, w);
  for (const json& p : j.value("polylines", json::array())) {
    Polyline pl;
    for (const json& pt : p.value("points", json::array())) {
      const std::vector<double> v = Numbers(pt, "frame.polylines[].points[]");
      if (v.size() != 2) throw BadKey{"frame.polylines[].points[]: expected [x, y]"};
      pl.points.push_back({v[0], v[1]});
    }
    pl.color = Color(p, "color", pl.color, "frame.polylines[]");
    pl.width_px = Get<double>(p, "width_px", pl.width_px, "frame.polylines[]");
    pl.dashed = Get<bool>(p, "dashed", false, "frame.polylines[]");
    pl.label = Get<std::string>(p, "label", "", "frame.polylines[]");
    f->polylines.push_back(pl);
  }
  for (const json& p : j.value("polygons", json::array())) {
    Polygon pg;
    for (const json& pt : p.value("points", json::array())) {
      const std::vector<double> v = Numbers(pt, "frame.polygons[].points[]");
      if (v.size() != 2) throw BadKey{"frame.polygons[].points[]: expected [x, y]"};
      pg.points.push_back({v[0], v[1]});
    }
    pg.fill = Color(p, "fill", pg.fill, "frame.polygons[]");
    pg.outline = Color(p, "outline", pg.outline, "frame.polygons[]");
    pg.outline_px = Get<double>(p, "outline_px", pg.outline_px, "frame.polygons[]");
    pg.dashed = Get<bool>(p, "dashed", false, "frame.polygons[]");
    pg.label = Get<std::string>(p, "label", "", "frame.polygons[]");
    f->polygons.push_back(pg);
  }
  f->notes = Get<std::vector<std::string>>(j, "notes", {}, w);
  f->note_lines = Get<int>(j, "note_lines", 0, w);
  if (auto it = j.find("chart"); it != j.end() && !it->is_null()) {
    const std::string cw = "frame.chart";
    Chart c;
    for (const json& s : it->value("series", json::array())) {
      ChartSeries cs;
      cs.label = Get<std::string>(s, "label", "", cw + ".series[]");
      cs.x = Numbers(s.value("x", json::array()), cw + ".series[].x");
      cs.y = Numbers(s.value("y", json::array()), cw + ".series[].y");
      cs.color = Color(s, "color", cs.color, cw + ".series[]");
      cs.dashed = Get<bool>(s, "dashed", false, cw + ".series[]");
      c.series.push_back(cs);
    }
    c.x_label = Get<std::string>(*it, "x_label", "", cw);
    c.x_unit = Get<std::string>(*it, "x_unit", "", cw);
    c.y_label = Get<std::string>(*it, "y_label", "", cw);
    c.y_unit = Get<std::string>(*it, "y_unit", "", cw);
    const std::string p = Get<std::string>(*it, "placement", "auto", cw);
    if (p == "auto")
      c.placement = ChartPlacement::kAuto;
    else if (p == "top-right")
      c.placement = ChartPlacement::kInsetTopRight;
    else if (p == "top-left")
      c.placement = ChartPlacement::kInsetTopLeft;
    else if (p == "below")
      c.placement = ChartPlacement::kBelow;
    else
      throw BadKey{cw + ".placement: '" + p + "' is not auto, top-right, top-left or below"};
    c.inset_width = Get<double>(*it, "inset_width", c.inset_width, cw);
    c.inset_height = Get<double>(*it, "inset_height", c.inset_height, cw);
    c.x_min = Get<double>(*it, "x_min", kNoValue, cw);
    c.x_max = Get<double>(*it, "x_max", kNoValue, cw);
    c.y_min = Get<double>(*it, "y_min", kNoValue, cw);
    c.y_max = Get<double>(*it, "y_max", kNoValue, cw);
    c.x_log = Get<bool>(*it, "x_log", false, cw);
    f->chart = c;
  }
  f->scale_bar = Get<bool>(j, "scale_bar", true, w);
  f->background = Color(j, "background", f->background, w);
  f->plot_background = Color(j, "plot_background", f->plot_background, w);
}

// Writing. Rounded to 9 significant digits: enough for metres, short files.
json N(double v) {
  if (!std::isfinite(v)) return nullptr;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return std::stod(buf);
}
json C(const Rgba& c) { return {N(c.r), N(c.g), N(c.b), N(c.a)}; }
json S(const ColorScale& s) {
  return {{"colormap", ColormapName(s.map)},
          {"min", N(s.min)},
          {"max", N(s.max)},
          {"log", s.log},
          {"label", s.label},
          {"unit", s.unit}};
}

}  // namespace

std::string FrameFromJson(const std::string& text, Frame* frame) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    return std::string("not valid JSON: ") + e.what();
  }
  Frame f;
  try {
    Parse(j, &f);
  } catch (const BadKey& e) {
    return e.message;
  } catch (const json::exception& e) {
    return std::string("frame: ") + e.what();
  }
  *frame = std::move(f);
  return "";
}

std::string ReadFrameJson(const std::string& path, Frame* frame) {
  std::ifstream in(path);
  if (!in) return "cannot read " + path;
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string e = FrameFromJson(ss.str(), frame);
  return e.empty() ? e : path + ": " + e;
}

std::string FrameToJson(const Frame& f) {
  json j;
  j["world"] = {N(f.world.x0), N(f.world.y0), N(f.world.x1), N(f.world.y1)};
  j["title"] = f.title;
  j["texts"] = json::array();
  for (const TextItem& t : f.texts) {
    const char* p = t.placement == TextPlacement::kHeader  ? "header"
                    : t.placement == TextPlacement::kWorld ? "world"
                                                           : "pixel";
    j["texts"].push_back({{"text", t.text},
                          {"placement", p},
                          {"x", N(t.x)},
                          {"y", N(t.y)},
                          {"color", C(t.color)},
                          {"size", N(t.size)}});
  }
  j["circle_scale"] = S(f.circle_scale);
  j["circle_alpha"] = N(f.circle_alpha);
  j["circle_outline"] = f.circle_outline;
  if (!f.circles.empty()) j["circle_color"] = C(f.circles.front().color);
  j["circles"] = json::array();
  for (const Circle& c : f.circles) {
    json e = {N(c.x), N(c.y), N(c.r)};
    if (std::isfinite(c.value)) e.push_back(N(c.value));
    j["circles"].push_back(e);
  }
  j["segments"] = json::array();
  for (const Segment& s : f.segments) {
    j["segments"].push_back({{"p", {N(s.x0), N(s.y0), N(s.x1), N(s.y1)}},
                             {"thickness", N(s.thickness)},
                             {"color", C(s.color)}});
  }
  json a = {{"scale", N(f.arrows.scale)},
            {"legend_length", N(f.arrows.legend_length)},
            {"legend_unit", f.arrows.legend_unit},
            {"legend_unit_factor", N(f.arrows.legend_unit_factor)},
            {"legend_label", f.arrows.legend_label},
            {"color", C(f.arrows.color)}};
  a["items"] = json::array();
  for (const Arrow& r : f.arrows.items) a["items"].push_back({N(r.x), N(r.y), N(r.dx), N(r.dy)});
  j["arrows"] = a;
  if (f.grid) {
    const ScalarGrid& g = *f.grid;
    json gj = {{"x0", N(g.x0)},
               {"y0", N(g.y0)},
               {"cell_w", N(g.cell_w)},
               {"cell_h", N(g.cell_h)},
               {"nx", g.nx},
               {"ny", g.ny},
               {"scale", S(g.scale)},
               {"opacity", N(g.opacity)},
               {"smooth", g.smooth},
               {"contour_color", C(g.contour_color)},
               {"contour_label", g.contour_label}};
    gj["values"] = json::array();
    for (double v : g.values) gj["values"].push_back(N(v));
    if (g.contour_level) gj["contour_level"] = N(*g.contour_level);
    j["grid"] = gj;
  }
  j["grid_over_circles"] = f.grid_over_circles;
  j["polylines"] = json::array();
  for (const Polyline& p : f.polylines) {
    json pts = json::array();
    for (const Point& q : p.points) pts.push_back({N(q.x), N(q.y)});
    j["polylines"].push_back({{"points", pts},
                              {"color", C(p.color)},
                              {"width_px", N(p.width_px)},
                              {"dashed", p.dashed},
                              {"label", p.label}});
  }
  if (!f.polygons.empty()) {
    j["polygons"] = json::array();
    for (const Polygon& p : f.polygons) {
      json pts = json::array();
      for (const Point& q : p.points) pts.push_back({N(q.x), N(q.y)});
      j["polygons"].push_back({{"points", pts},
                               {"fill", C(p.fill)},
                               {"outline", C(p.outline)},
                               {"outline_px", N(p.outline_px)},
                               {"dashed", p.dashed},
                               {"label", p.label}});
    }
  }
  if (!f.notes.empty()) j["notes"] = f.notes;
  if (f.note_lines != 0) j["note_lines"] = f.note_lines;
  if (f.chart) {
    const Chart& c = *f.chart;
    json cj = {{"x_label", c.x_label},
               {"x_unit", c.x_unit},
               {"y_label", c.y_label},
               {"y_unit", c.y_unit},
               {"inset_width", N(c.inset_width)},
               {"inset_height", N(c.inset_height)}};
    cj["placement"] = c.placement == ChartPlacement::kAuto            ? "auto"
                      : c.placement == ChartPlacement::kInsetTopRight ? "top-right"
                      : c.placement == ChartPlacement::kInsetTopLeft  ? "top-left"
                                                                      : "below";
    cj["series"] = json::array();
    for (const ChartSeries& s : c.series) {
      json x = json::array(), y = json::array();
      for (double v : s.x) x.push_back(N(v));
      for (double v : s.y) y.push_back(N(v));
      json sj = {{"label", s.label}, {"x", x}, {"y", y}, {"color", C(s.color)}};
      if (s.dashed) sj["dashed"] = true;
      cj["series"].push_back(sj);
    }
    for (auto [key, v] : {std::pair{"x_min", c.x_min}, std::pair{"x_max", c.x_max},
                          std::pair{"y_min", c.y_min}, std::pair{"y_max", c.y_max}}) {
      if (std::isfinite(v)) cj[key] = N(v);
    }
    if (c.x_log) cj["x_log"] = true;
    j["chart"] = cj;
  }
  j["scale_bar"] = f.scale_bar;
  j["background"] = C(f.background);
  j["plot_background"] = C(f.plot_background);
  return j.dump();
}

std::string WriteFrameJson(const Frame& frame, const std::string& path) {
  std::ofstream out(path);
  if (!out) return "cannot write " + path;
  out << FrameToJson(frame) << "\n";
  return out ? "" : "cannot write " + path;
}

}  // namespace furrow
