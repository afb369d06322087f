// Fig. 8 of the report: the inertial number at x = 6 d of the paper's three cases,
// averaged over seeds, drawn as the run's own Fig. 8 is (app/figures.cc: the frame
// builder's map with its I = 1e-3 contour), with the census's shares as mean ± SE.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/frame_builder.h"
#include "app/printf.h"
#include "app/report_claims.h"  // FormatEstimate
#include "app/report_figures.h"

namespace furrow {
namespace {

std::string Percent(const BinStats& s) {
  if (!std::isfinite(s.mean)) return "n/a";
  return FormatEstimate(100.0 * s.mean, 100.0 * s.se) + " %";
}

const ReportCase* CaseOf(const ReportData& d, int index) {
  for (const ReportCase& c : d.cases) {
    if (c.index == index) return &c;
  }
  return nullptr;
}

// The map's panel: the box, the plate and the averaged field, cropped to the bed around
// the plate.
Frame MapPanel(const InertialMap& map, const ReportCase& c, char letter) {
  CoarseFields fields;
  fields.grid = map.grid;
  fields.computed = kFieldInertialNumber;
  fields.inertial_number = map.mean_i;
  RenderModel render;
  render.layers = kLayerWalls | kLayerInertialNumber | kLayerScaleBar;
  FrameOverlays overlays;
  overlays.fields = &fields;
  Frame frame = BuildFrame(map.model, render, map.snapshot, {}, overlays);
  const Snapshot& s = map.snapshot;
  const double surface = s.free_surface;
  const double x_plate = s.has_plate ? s.plate.lower_x : 0.5 * s.container_width;
  frame.world.x0 = std::max(-0.01, x_plate - 0.12);
  frame.world.x1 = std::min(s.container_width + 0.01, x_plate + 0.30);
  frame.world.y0 = std::max(-0.01, surface - 0.16);
  frame.world.y1 = std::min(s.container_height + 0.01, surface + 0.05);
  char title[160];
  std::snprintf(title, sizeof title, "(%c) A = %g°, V = %g m/s, %d seeds", letter, c.angle_deg,
                c.speed, map.runs);
  frame.title = title;
  frame.texts.push_back({"I < 10⁻³ in " + Percent(c.measures[kMeasureBedBelow]) + " of the bed"});
  frame.texts.push_back({"(far: " + Percent(c.measures[kMeasureFarBelow]) + ")"});
  frame.texts.push_back(
      {"I > 10⁻³ in " + Percent(c.measures[kMeasureNearAbove]) + " near the face"});
  return frame;
}

// The share of the bed below I = 1e-3 against the distance from the plate, one series
// per case with its band of one SE: how far each case's flow reaches. The last band, with
// no outer bound, is left out.
ChartSeries ReachSeries(const InertialMap& map, const ReportCase& c) {
  ChartSeries s;
  s.label = Printf("A = %g°, V = %g m/s", c.angle_deg, c.speed);
  for (size_t k = 0; k < map.band_below.size(); ++k) {
    const BinStats& b = map.band_below[k];
    if (!std::isfinite(map.band_to_d[k]) || !std::isfinite(b.mean)) continue;
    const double se = std::isfinite(b.se) ? b.se : 0.0;
    s.x.push_back(0.5 * (map.band_from_d[k] + map.band_to_d[k]));
    s.y.push_back(100.0 * b.mean);
    s.band_lo.push_back(100.0 * (b.mean - se));
    s.band_hi.push_back(100.0 * (b.mean + se));
  }
  return s;
}

}  // namespace

std::optional<FigureSpec> BuildInertialFigure(const ReportData& d, std::string* why_not) {
  FigureSpec f;
  f.file = "fig8_inertial_number.png";
  f.title = "Fig. 8: the inertial number at x = 6 d, averaged over seeds";
  f.width = 1920;
  f.height = 1080;
  char letter = 'a';
  std::string missing;
  Chart reach{.title = "the share of the bed with I < 10⁻³ against the distance from the plate",
              .series = {},
              .x_label = "distance from the plate's surface",
              .x_unit = "d",
              .y_label = "I < 10⁻³",
              .y_unit = "%",
              .placement = ChartPlacement::kBelow,
              .x_min = 0.0,
              .y_min = 0.0,
              .y_max = 100.0};
  for (const auto& fc : kFigure8Cases) {
    const ReportCase* c = FindCase(d, fc[0], fc[1]);
    const InertialMap* map = nullptr;
    for (const InertialMap& m : d.maps) {
      if (c && m.case_index == c->index) map = &m;
    }
    char name[64];
    std::snprintf(name, sizeof name, "A = %g°, V = %g m/s", fc[0], fc[1]);
    if (!c || !map || map->runs == 0) {
      missing += std::string(missing.empty() ? "" : ", ") + name;
      continue;
    }
    f.canvas.panels.push_back(MapPanel(*map, *CaseOf(d, map->case_index), letter++));
    reach.series.push_back(ReachSeries(*map, *CaseOf(d, map->case_index)));
  }
  if (f.canvas.panels.empty()) {
    *why_not =
        "the study has none of the paper's Fig. 8 cases with the inertial number "
        "stored (analysis.fields = [\"inertial_number\"])";
    return std::nullopt;
  }
  f.canvas.columns = static_cast<int>(f.canvas.panels.size());
  f.canvas.title = f.title;
  double reach_end = 0.0;
  for (const ChartSeries& s : reach.series) {
    if (!s.x.empty()) reach_end = std::max(reach_end, s.x.back());
  }
  if (reach_end > 0.0) {  // some case has bands (its snapshot had the plate)
    reach.series.push_back({.label = "half the cells",
                            .x = {0.0, reach_end},
                            .y = {50.0, 50.0},
                            .color = {0.45f, 0.45f, 0.45f, 1.0f},
                            .dashed = true});
    f.canvas.chart = reach;
  }
  f.caption =
      "Each cell is the geometric mean of I over the seeds (the mean of log10 I over the runs "
      "with material there; blank where fewer than half have), at each run's first analysed "
      "snapshot at x ≥ 6 d, with the I = 10⁻³ contour of that mean. The shares are each run's "
      "census of its own field (as its summary.json reports it), mean ± one standard error "
      "over seeds; near: within 2 d of the plate's face, in front of it; far: more than 10 d "
      "from the plate. Under the maps: the share of the cells with I < 10⁻³ in bands of "
      "distance from the plate's surface (0-2, 2-5, 5-10, 10-15, 15-20, 20-30, 30-40, 40-60 d "
      "and on, drawn at each band's middle), mean ± one standard error over the seeds.";
  if (!missing.empty()) f.caption += " Not in the study: " + missing + ".";
  return f;
}

}  // namespace furrow
