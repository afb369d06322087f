#include "app/figures.h"

#include <cmath>
#include <cstdio>
#include <iostream>

#include "app/frame_builder.h"
#include "engine/units.h"

namespace furrow {

namespace {

std::string Save(FrameRecorder& recorder, const Frame& frame, const std::string& path) {
  if (std::string e = recorder.RenderPng(frame, path); !e.empty()) {
    std::cerr << "furrow: " << path << ": " << e << "\n";
    return "";
  }
  return path;
}

// A chart series of a wedge-model curve, x in mm; points where it is not finite skipped.
ChartSeries Series(const std::string& label, const std::vector<WedgePoint>& curve,
                   double WedgePoint::*y, double y_factor) {
  ChartSeries s{label, {}, {}};
  for (const WedgePoint& p : curve) {
    if (!std::isfinite(p.*y)) continue;
    s.x.push_back(1e3 * p.x);
    s.y.push_back(y_factor * (p.*y));
  }
  return s;
}

// The figures draw the grains flat, under the named layers.
RenderModel FigureRender(const RenderModel& render, LayerMask layers) {
  RenderModel r = render;
  r.layers = layers;
  r.grain_color = GrainColoring::kFlat;
  return r;
}

}  // namespace

std::string WriteFigure8(const Model& model, const RenderModel& render, FrameRecorder& recorder,
                         const Snapshot& snapshot, const SnapshotAnalysis& analysis,
                         const InertialNumberCensus& census, const std::string& dir) {
  if (!analysis.fields || !analysis.fields->Has(kFieldInertialNumber)) {
    std::cerr << "furrow: no Fig. 8: the inertial number was not computed\n";
    return "";
  }
  const RenderModel r = FigureRender(render, kLayerGrains | kLayerWalls | kLayerInertialNumber |
                                                 kLayerShearBand | kLayerText | kLayerScaleBar);
  Frame frame = BuildFrame(model, r, snapshot, {}, OverlaysOf(analysis));
  frame.title = "Inertial number at x = 6 d (cf. paper Fig. 8): " + frame.title;
  char line[200];
  std::snprintf(line, sizeof line,
                "I < 10⁻³ in %.0f %% of the bed (%.0f %% of it more than 10 d from the plate); "
                "I > 10⁻³ in %.0f %% within 2 d of its face; velocities over %.0f ms",
                100.0 * census.below, 100.0 * census.far_below, 100.0 * census.near_above,
                1e3 * census.window);
  frame.texts.push_back({line});
  // Where the bed turns quasi-static (no bands: no plate in the snapshot, no distances).
  if (!census.bands.empty()) {
    if (std::isfinite(census.quasi_static_from_d)) {
      std::snprintf(line, sizeof line, "mostly quasi-static (I < 10⁻³) from %.0f d of the plate on",
                    census.quasi_static_from_d);
    } else {
      std::snprintf(line, sizeof line,
                    "mostly flowing (I > 10⁻³) at every distance from the plate");
    }
    frame.texts.push_back({line});
  }
  return Save(recorder, frame, dir + "/fig8_inertial_number.png");
}

std::vector<std::string> WriteFigure10(const Model& model, const RenderModel& render,
                                       FrameRecorder& recorder, const Snapshot& snapshot,
                                       const SnapshotAnalysis& analysis,
                                       const std::vector<ForceLogRow>& rows,
                                       const AnalysisSummary& summary, const std::string& dir) {
  std::vector<std::string> written;
  const WedgeSummary* wedge = summary.wedge ? &*summary.wedge : nullptr;
  if (!wedge || !wedge->fit.ok) {
    std::cerr << "furrow: no Fig. 10: the wedge model was not fitted ("
              << (!wedge                 ? std::string("not asked")
                  : wedge->error.empty() ? wedge->fit.message
                                         : wedge->error)
              << ")\n";
    return written;
  }
  const RenderModel r = FigureRender(render, kLayerGrains | kLayerWalls | kLayerPile |
                                                 kLayerShearBand | kLayerText | kLayerScaleBar);
  FrameOverlays overlays = OverlaysOf(analysis);
  const double theta = wedge->derived.back().theta;
  if (std::isfinite(theta)) overlays.model_theta = theta;
  // The measured and the model band side by side: they need not agree (docs/MEASUREMENTS.md).
  char angles[240];
  std::snprintf(angles, sizeof angles,
                "θ measured %.1f ± %.1f° (time-averaged shear rate), wedge model %.1f° "
                "(Eq. 5 with α_r measured %.1f ± %.1f°)",
                Degrees(summary.band_angle.value), Degrees(summary.band_angle.sigma),
                Degrees(theta), Degrees(summary.repose.value), Degrees(summary.repose.sigma));

  // One panel: the last snapshot under `title`, the angles' line and a chart of `y_label`
  // against the plate's travel, the chart as an inset of `inset_width`.
  const auto panel = [&](const std::string& title, const char* y_label, const char* y_unit,
                         Chart chart, double inset_width) {
    Frame frame = BuildFrame(model, r, snapshot, {}, overlays);
    frame.title = title + ": " + frame.title;
    frame.texts.push_back({angles});
    chart.x_label = "plate displacement x";
    chart.x_unit = "mm";
    chart.y_label = y_label;
    chart.y_unit = y_unit;
    chart.inset_width = inset_width;
    chart.inset_height = 0.27;
    frame.chart = chart;
    frame.world.y1 += 0.04;
    return frame;
  };
  // (a) pile height: measured at the snapshots against Eq. (3).
  {
    Chart chart;
    ChartSeries measured{"measured", {}, {}};
    for (const AnalysisRow& row : summary.snapshots) {
      if (!std::isfinite(row.h)) continue;
      measured.x.push_back(1e3 * row.x);
      measured.y.push_back(1e3 * row.h);
    }
    chart.series = {measured, Series("Eq. 3", wedge->derived, &WedgePoint::h, 1e3)};
    const Frame frame =
        panel("Pile-up height (cf. paper Fig. 10a)", "pile height h", "mm", chart, 0.34);
    if (measured.x.size() >= 2) {
      if (std::string p = Save(recorder, frame, dir + "/fig10a_pile_height.png"); !p.empty()) {
        written.push_back(p);
      }
    }
  }
  // (b) total force: the run's |F| against Eq. (6), derived and printed forms.
  {
    Chart chart;
    ChartSeries measured{"DEM", {}, {}};
    for (const ForceLogRow& row : rows) {
      if (row.time < 0.0) continue;
      measured.x.push_back(1e3 * row.plate_x);
      measured.y.push_back(std::hypot(row.drag, row.lift));
    }
    char label[96];
    std::snprintf(label, sizeof label, "Eq. 6, φ_d = %.1f°", Degrees(wedge->fit.phi_d));
    chart.series = {measured, Series(label, wedge->derived, &WedgePoint::force, 1.0),
                    Series("as printed", wedge->printed, &WedgePoint::force, 1.0)};
    const Frame frame =
        panel("Total force on the plate (cf. paper Fig. 10b)", "total force F", "N/m", chart, 0.42);
    if (std::string p = Save(recorder, frame, dir + "/fig10b_total_force.png"); !p.empty()) {
      written.push_back(p);
    }
  }
  return written;
}

}  // namespace furrow
