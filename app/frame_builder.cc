#include "app/frame_builder.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "app/printf.h"
#include "engine/units.h"

namespace furrow {

namespace {

void AddGrains(const Model& model, const RenderModel& render, const Snapshot& s, Frame& frame) {
  frame.circle_scale.map = render.colormap;
  const GrainColoring by = render.grain_color;
  if (by == GrainColoring::kSpeed) {
    frame.circle_scale.label = "grain speed";
    frame.circle_scale.unit = "m/s";
    frame.circle_scale.min = 0.0;
    frame.circle_scale.max = 2.0 * model.plate.speed;
  } else if (by == GrainColoring::kDisplacement) {
    frame.circle_scale.label = "grain displacement";
    frame.circle_scale.unit = "mm";
    frame.circle_scale.min = 0.0;
    frame.circle_scale.max = 1e3 * std::max(0.25 * model.plate.travel, 1e-3);
  } else if (by == GrainColoring::kSize) {
    frame.circle_scale.label = "grain radius";
    frame.circle_scale.unit = "mm";
    frame.circle_scale.min = 1e3 * model.grains.min_radius;
    frame.circle_scale.max = 1e3 * model.grains.max_radius;
  }
  frame.circles.reserve(s.x.size());
  for (size_t k = 0; k < s.x.size(); ++k) {
    Circle c;
    c.x = s.x[k];
    c.y = s.y[k];
    c.r = s.radius[k];
    if (by == GrainColoring::kSpeed) c.value = std::hypot(s.vx[k], s.vy[k]);
    if (by == GrainColoring::kDisplacement && k < s.dx.size()) {
      c.value = 1e3 * std::hypot(s.dx[k], s.dy[k]);
    }
    if (by == GrainColoring::kSize) c.value = 1e3 * s.radius[k];
    frame.circles.push_back(c);
  }
}

void AddWallsAndPlate(const Snapshot& s, Frame& frame) {
  const double w = s.container_width, h = s.container_height, t = 0.003;
  frame.segments.push_back({-0.5 * t, 0.0, -0.5 * t, h, t});
  frame.segments.push_back({w + 0.5 * t, 0.0, w + 0.5 * t, h, t});
  frame.segments.push_back({-t, -0.5 * t, w + t, -0.5 * t, t});
  const PlatePose& p = s.plate;
  if (s.has_plate) {
    Segment plate{p.lower_x, p.lower_y, p.upper_x, p.upper_y, p.thickness()};
    plate.color = {0.80f, 0.20f, 0.15f, 1.0f};
    frame.segments.push_back(plate);
  }
}

// 1, 2 or 5 times a power of ten, at most v.
double NiceFloor(double v) {
  const double p = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {5.0, 2.0, 1.0}) {
    if (m * p <= v) return m * p;
  }
  return p;
}

// Automatic scale: the 98th percentile displacement drawn ~2.5 mean diameters long.
double AutoArrowScale(const Snapshot& s) {
  std::vector<double> length;
  double mean_r = 0.0;
  for (size_t k = 0; k < s.dx.size(); ++k) {
    length.push_back(std::hypot(s.dx[k], s.dy[k]));
    mean_r += s.radius[k];
  }
  if (length.empty()) return 1.0;
  mean_r /= double(length.size());
  const size_t at = size_t(0.98 * double(length.size() - 1));
  std::nth_element(length.begin(), length.begin() + at, length.end());
  const double big = length[at];
  return big > 0.0 ? NiceFloor(5.0 * mean_r / big) : 1.0;
}

void AddArrows(const Model& model, const RenderModel& render, const Snapshot& s, Frame& frame) {
  frame.arrows.scale = render.arrow_scale > 0.0 ? render.arrow_scale : AutoArrowScale(s);
  // A legend arrow drawn about two grain diameters long, of a round length.
  frame.arrows.legend_length = NiceFloor(0.02 / frame.arrows.scale);
  frame.arrows.legend_unit = "mm";
  frame.arrows.legend_unit_factor = 1e3;
  frame.arrows.legend_label = "displacement";
  // Arrows shorter than a tenth of a grain radius would be dots: leave them out.
  const double shortest = 0.1 * model.grains.mean_radius;
  for (size_t k = 0; k < s.dx.size(); ++k) {
    if (std::hypot(s.dx[k], s.dy[k]) < shortest) continue;
    frame.arrows.items.push_back({s.x[k], s.y[k], s.dx[k], s.dy[k]});
  }
}

void AddInertialNumber(const RenderModel& render, const CoarseFields& f, Frame& frame) {
  if (!f.Has(kFieldInertialNumber)) return;
  ScalarGrid grid;
  grid.x0 = f.grid.x0;
  grid.y0 = f.grid.y0;
  grid.cell_w = grid.cell_h = f.grid.cell;
  grid.nx = f.grid.nx;
  grid.ny = f.grid.ny;
  grid.values = f.inertial_number;
  // Magma for the map when the grains use the default viridis, so that the two differ.
  grid.scale.map = render.colormap == Colormap::kViridis ? Colormap::kMagma : render.colormap;
  grid.scale.log = true;
  grid.scale.min = 1e-6;
  grid.scale.max = 1e-1;
  grid.scale.label = "inertial number I";
  // Paper Fig. 8: I > 1e-3 is dense flow, below it quasi-static.
  grid.contour_level = 1e-3;
  grid.contour_label = "I = 10⁻³";
  frame.grid = std::move(grid);
  // Translucent grains over the map, so both read.
  frame.circle_alpha = 0.35;
}

void AddShearBands(const Snapshot& s, const FrameOverlays& o, Frame& frame) {
  const double surface = s.free_surface;
  auto band_line = [&](double x0, double y0, double theta) {
    const double run = (surface - y0) / std::tan(theta);
    return std::vector<Point>{{x0, y0}, {x0 + run, surface}};
  };
  if (o.band && o.band->found) {
    Polyline line;
    line.points = {{o.band->origin_x, o.band->origin_y}, {o.band->surface_x, o.band->surface_y}};
    line.color = {0.90f, 0.10f, 0.10f, 1.0f};
    line.width_px = 3.0;
    line.label = Printf("shear band (measured), θ = %.1f°", Degrees(o.band->angle));
    frame.polylines.push_back(line);
  }
  if (o.model_theta && s.has_plate) {
    Polyline line;
    line.points = band_line(s.plate.lower_x, s.plate.lower_y, *o.model_theta);
    line.color = {0.10f, 0.30f, 0.85f, 1.0f};
    line.width_px = 2.5;
    line.dashed = true;
    line.label = Printf("wedge model, θ = %.1f°", Degrees(*o.model_theta));
    frame.polylines.push_back(line);
  }
}

void AddPile(const Snapshot& s, const PileAnalysis& pile, Frame& frame) {
  // The profile ahead of the plate's lower edge, clear of the far wall.
  const double x_low = s.plate.lower_x;
  const double x_far = s.container_width - pile.profile.dx;
  Polyline line;
  for (size_t k = 0; k < pile.profile.height.size(); ++k) {
    const double x = pile.profile.ColumnX(int(k));
    if (!std::isfinite(pile.profile.height[k]) || x < x_low || x > x_far) continue;
    line.points.push_back({x, pile.profile.height[k]});
  }
  if (line.points.size() < 2) return;
  line.color = {0.05f, 0.55f, 0.25f, 1.0f};
  line.width_px = 2.0;
  line.label = pile.has_repose ? Printf("pile surface, h = %.1f mm, α_r = %.1f°", 1e3 * pile.height,
                                        Degrees(pile.repose))
                               : Printf("pile surface, h = %.1f mm", 1e3 * pile.height);
  frame.polylines.push_back(line);
}

void AddChart(const std::vector<ForceLogRow>& history, Frame& frame) {
  Chart chart;
  chart.x_label = "plate displacement x";
  chart.x_unit = "mm";
  chart.y_label = "force";
  chart.y_unit = "N/m";
  ChartSeries drag{"drag", {}, {}}, lift{"lift", {}, {}};
  for (const ForceLogRow& row : history) {
    if (row.time < 0.0) continue;
    drag.x.push_back(1e3 * row.plate_x);
    drag.y.push_back(row.drag);
    lift.x.push_back(1e3 * row.plate_x);
    lift.y.push_back(row.lift);
  }
  if (drag.x.size() < 2) return;
  chart.series = {std::move(drag), std::move(lift)};
  // Above the bed's surface (0.2 m of the 0.3 m box) in the top-right corner.
  chart.inset_width = 0.34;
  chart.inset_height = 0.27;
  frame.chart = std::move(chart);
}

}  // namespace

std::string PlateCaption(const Model& model) {
  return Printf("A = %.0f°, V = %.2f m/s, Z = %.0f mm", Degrees(model.plate.shape.angle),
                model.plate.speed, 1e3 * model.plate.shape.depth);
}

std::vector<std::string> NotesAt(const RenderModel& render, double x) {
  std::vector<std::string> out;
  for (const LessonNote& n : render.notes) {
    if (x >= n.from && x < n.to) out.push_back(n.text);
  }
  return out;
}

int NoteLinesToReserve(const RenderModel& render) {
  // The most notes at once is reached where some note starts.
  size_t most = 0;
  for (const LessonNote& n : render.notes) most = std::max(most, NotesAt(render, n.from).size());
  return int(most);
}

Frame BuildFrame(const Model& model, const RenderModel& render, const Snapshot& s,
                 const std::vector<ForceLogRow>& history, const FrameOverlays& overlays) {
  Frame frame;
  // The box plus a margin for the walls drawn outside it.
  frame.world = {-0.01, -0.01, s.container_width + 0.01, s.container_height + 0.01};
  frame.title = model.name + " — " + PlateCaption(model);
  if (!render.title.empty()) frame.title = render.title;
  frame.notes = NotesAt(render, s.plate_displacement);
  frame.note_lines = NoteLinesToReserve(render);
  if (render.Has(kLayerGrains)) AddGrains(model, render, s, frame);
  if (render.Has(kLayerWalls)) AddWallsAndPlate(s, frame);
  if (render.Has(kLayerArrows)) AddArrows(model, render, s, frame);
  if (render.Has(kLayerInertialNumber) && overlays.fields) {
    AddInertialNumber(render, *overlays.fields, frame);
  }
  if (render.Has(kLayerShearBand)) AddShearBands(s, overlays, frame);
  if (render.Has(kLayerPile) && overlays.pile) AddPile(s, *overlays.pile, frame);
  if (render.Has(kLayerText)) {
    if (!render.title.empty()) frame.texts.push_back({PlateCaption(model)});
    for (std::string text :
         {Printf("t = %.3f s", std::max(s.time, 0.0)),
          Printf("x = %.1f mm", 1e3 * s.plate_displacement), Printf("drag = %.1f N/m", s.drag),
          Printf("lift = %.1f N/m", s.lift)}) {
      frame.texts.push_back({text});
    }
  }
  if (render.Has(kLayerChart)) {
    AddChart(history, frame);
    // Head room for the inset chart above the pile.
    if (frame.chart) frame.world.y1 += 0.04;
  }
  frame.scale_bar = render.Has(kLayerScaleBar);
  return frame;
}

}  // namespace furrow
