#include "app/side_by_side.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/printf.h"
#include "app/run_analysis.h"
#include "app/wedge_overlay.h"
#include "engine/units.h"

namespace furrow {

namespace {

// Okabe-Ito: one colour per run in the chart (the renderer's own palette order).
constexpr Rgba kRunColors[] = {{0.0f, 0.447f, 0.698f, 1.0f},   {0.835f, 0.369f, 0.0f, 1.0f},
                               {0.0f, 0.62f, 0.451f, 1.0f},    {0.8f, 0.475f, 0.655f, 1.0f},
                               {0.337f, 0.706f, 0.914f, 1.0f}, {0.902f, 0.624f, 0.0f, 1.0f}};

// The chart of every run's drag and lift against travel up to x, on fixed axes.
Chart ForceChart(const std::vector<SideBySideRun>& runs, const std::vector<std::string>& labels,
                 double x, double travel) {
  Chart chart;
  chart.x_label = "plate displacement x";
  chart.x_unit = "mm";
  chart.y_label = "drag (solid), lift (dashed)";
  chart.y_unit = "N/m";
  chart.x_min = 0.0;
  chart.x_max = 1e3 * travel;
  double lo = 0.0, hi = 0.0;
  for (size_t i = 0; i < runs.size(); ++i) {
    ChartSeries drag{labels[i], {}, {}, kRunColors[i % 6], false};
    ChartSeries lift{"", {}, {}, kRunColors[i % 6], true};
    for (const ForceLogRow& r : *runs[i].rows) {
      if (r.time < 0.0) continue;
      lo = std::min({lo, r.drag, r.lift});
      hi = std::max({hi, r.drag, r.lift});
      if (r.plate_x > x + 1e-12) continue;
      drag.x.push_back(1e3 * r.plate_x);
      drag.y.push_back(r.drag);
      lift.x.push_back(1e3 * r.plate_x);
      lift.y.push_back(r.lift);
    }
    chart.series.push_back(std::move(drag));
    chart.series.push_back(std::move(lift));
  }
  // The whole runs' range: the axes do not move while the curves grow.
  chart.y_min = lo;
  chart.y_max = hi;
  return chart;
}

}  // namespace

std::vector<std::string> RunLabels(const std::vector<const Model*>& models) {
  auto differ = [&](auto of) {
    for (const Model* m : models) {
      if (of(*m) != of(*models.front())) return true;
    }
    return false;
  };
  const bool angle =
      differ([](const Model& m) { return std::lround(Degrees(m.plate.shape.angle)); });
  const bool speed = differ([](const Model& m) { return std::lround(1e3 * m.plate.speed); });
  const bool depth = differ([](const Model& m) { return std::lround(1e3 * m.plate.shape.depth); });
  const bool name = differ([](const Model& m) { return m.name; });
  std::vector<std::string> labels;
  for (size_t i = 0; i < models.size(); ++i) {
    const Model& m = *models[i];
    std::string label;
    auto add = [&](const std::string& part) { label += (label.empty() ? "" : ", ") + part; };
    if (angle) add(Printf("A = %.0f°", Degrees(m.plate.shape.angle)));
    if (speed) add(Printf("V = %.2f m/s", m.plate.speed));
    if (depth) add(Printf("Z = %.0f mm", 1e3 * m.plate.shape.depth));
    if (label.empty()) label = name ? m.name : "run " + std::to_string(i + 1);
    labels.push_back(label);
  }
  return labels;
}

Canvas BuildSideBySide(const std::vector<SideBySideRun>& runs, double x,
                       const SideBySideOptions& options) {
  Canvas canvas;
  canvas.columns = options.columns;
  canvas.rows = options.rows;
  const RenderModel& shared = *runs.front().render;
  std::vector<const Model*> models;
  for (const SideBySideRun& r : runs) models.push_back(r.model);
  const std::vector<std::string> labels = RunLabels(models);

  canvas.title = shared.title;
  if (canvas.title.empty()) {
    std::string joined;
    for (const std::string& l : labels) joined += (joined.empty() ? "" : " | ") + l;
    canvas.title = "Side by side at the same plate travel: " + joined;
  }
  canvas.texts.push_back({Printf("plate travel x = %.1f mm", 1e3 * x)});
  canvas.notes = NotesAt(shared, x);
  canvas.note_lines = NoteLinesToReserve(shared);

  for (const SideBySideRun& r : runs) {
    // The panel: the run's own layers but the chart (shared) and the header (a caption).
    RenderModel panel_render = *r.render;
    panel_render.layers &= ~(LayerMask(kLayerChart) | LayerMask(kLayerText));
    panel_render.title.clear();
    panel_render.notes.clear();
    const std::vector<ForceLogRow> history;  // the panels draw no chart
    Frame panel = BuildFrame(*r.model, panel_render, r.snapshot, history, r.overlays);
    panel.title = PlateCaption(*r.model);
    if (r.render->Has(kLayerText)) {
      panel.texts.push_back({Printf("t = %.3f s", std::max(r.snapshot.time, 0.0))});
      panel.texts.push_back({Printf("drag = %.1f N/m", r.snapshot.drag)});
      panel.texts.push_back({Printf("lift = %.1f N/m", r.snapshot.lift)});
    }
    if (options.still) panel.arrows = ArrowLayer();  // they would hide the wedge
    if (options.still && r.repose) {
      AddWedgeModel(WedgeModelFor(*r.model, *r.repose), r.snapshot, &panel);
      panel.texts.push_back({Printf("α_r = %.0f°", Degrees(*r.repose))});
    }
    canvas.panels.push_back(std::move(panel));
  }
  if (options.still) {
    bool all = true;
    for (const SideBySideRun& r : runs) all = all && r.repose.has_value();
    canvas.notes = {all ? "Blue: the wedge model of the paper (Eqs. 3–5) with each run's measured "
                          "angle of repose α_r, over the grains"
                        : WedgeStillNote(std::nullopt)};
    canvas.note_lines = std::max(canvas.note_lines, 1);
  }
  if (shared.Has(kLayerChart)) canvas.chart = ForceChart(runs, labels, x, options.travel);
  return canvas;
}

}  // namespace furrow
