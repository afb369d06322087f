#include "app/figures.h"

#include <cmath>
#include <iostream>

#include "app/frame_builder.h"

namespace furrow {

namespace {

std::string Save(FrameRecorder& recorder, const Frame& frame, const std::string& path) {
  if (std::string e = recorder.RenderPng(frame, path); !e.empty()) {
    std::cerr << "furrow: " << path << ": " << e << "\n";
    return "";
  }
  return path;
}

// A chart series from two JSON arrays of the summary (nulls skipped), x in mm.
ChartSeries Series(const std::string& label, const nlohmann::json& x, const nlohmann::json& y,
                   double y_factor) {
  ChartSeries s{label, {}, {}};
  for (size_t k = 0; k < x.size() && k < y.size(); ++k) {
    if (x[k].is_null() || y[k].is_null()) continue;
    s.x.push_back(1e3 * x[k].get<double>());
    s.y.push_back(y_factor * y[k].get<double>());
  }
  return s;
}

}  // namespace

double Figure8Displacement(const Scene& scene) { return 12.0 * scene.grains.mean_radius; }

std::string WriteFigure8(const Scene& scene, FrameRecorder& recorder, const Snapshot& snapshot,
                         const SnapshotAnalysis& analysis, const std::string& dir) {
  if (!analysis.fields || !analysis.fields->Has(kFieldInertialNumber)) {
    std::cerr << "furrow: no Fig. 8: the inertial number was not computed\n";
    return "";
  }
  RenderSpec spec = scene.render;
  spec.layers = {"grains", "walls", "inertial_number", "shear_band", "text", "scalebar"};
  spec.grain_color = "flat";
  Frame frame = BuildFrame(scene, spec, snapshot, {}, OverlaysOf(analysis));
  frame.title = "Inertial number at x = 6 d (cf. paper Fig. 8): " + frame.title;
  return Save(recorder, frame, dir + "/fig8_inertial_number.png");
}

std::vector<std::string> WriteFigure10(const Scene& scene, FrameRecorder& recorder,
                                       const Snapshot& snapshot, const SnapshotAnalysis& analysis,
                                       const std::vector<ForceLogRow>& rows,
                                       const nlohmann::json& summary, const std::string& dir) {
  std::vector<std::string> written;
  const nlohmann::json* wedge =
      summary.contains("wedge_model") ? &summary["wedge_model"] : nullptr;
  if (!wedge || !wedge->contains("model_curves")) {
    std::cerr << "furrow: no Fig. 10: the wedge model was not fitted ("
              << (wedge && wedge->contains("fit") ? (*wedge)["fit"].value("message", "")
                                                   : std::string("not asked"))
              << ")\n";
    return written;
  }
  const nlohmann::json& derived = (*wedge)["model_curves"]["derived"];
  const nlohmann::json& printed = (*wedge)["model_curves"]["printed"];
  RenderSpec spec = scene.render;
  spec.layers = {"grains", "walls", "pile", "shear_band", "text", "scalebar"};
  spec.grain_color = "flat";
  FrameOverlays overlays = OverlaysOf(analysis);
  const double theta = derived["theta_deg"].back().is_null()
                           ? NAN
                           : derived["theta_deg"].back().get<double>() * M_PI / 180.0;
  if (std::isfinite(theta)) overlays.model_theta = theta;

  // (a) pile height: measured at the snapshots against Eq. (3).
  {
    Frame frame = BuildFrame(scene, spec, snapshot, {}, overlays);
    frame.title = "Pile-up height (cf. paper Fig. 10a): " + frame.title;
    Chart chart;
    chart.x_label = "plate displacement x";
    chart.x_unit = "mm";
    chart.y_label = "pile height h";
    chart.y_unit = "mm";
    ChartSeries measured{"measured", {}, {}};
    for (const auto& row : summary["snapshots"]) {
      if (row["pile_height_m"].is_null()) continue;
      measured.x.push_back(1e3 * row["x_m"].get<double>());
      measured.y.push_back(1e3 * row["pile_height_m"].get<double>());
    }
    chart.series = {measured, Series("Eq. 3", derived["x_m"], derived["h_m"], 1e3)};
    chart.inset_width = 0.34;
    chart.inset_height = 0.27;
    frame.chart = chart;
    frame.world.y1 += 0.04;
    if (measured.x.size() >= 2) {
      if (std::string p = Save(recorder, frame, dir + "/fig10a_pile_height.png"); !p.empty()) {
        written.push_back(p);
      }
    }
  }
  // (b) total force: the run's |F| against Eq. (6), derived and printed forms.
  {
    Frame frame = BuildFrame(scene, spec, snapshot, {}, overlays);
    frame.title = "Total force on the plate (cf. paper Fig. 10b): " + frame.title;
    Chart chart;
    chart.x_label = "plate displacement x";
    chart.x_unit = "mm";
    chart.y_label = "total force F";
    chart.y_unit = "N/m";
    ChartSeries measured{"DEM", {}, {}};
    for (const ForceLogRow& r : rows) {
      if (r.time < 0.0) continue;
      measured.x.push_back(1e3 * r.plate_x);
      measured.y.push_back(std::hypot(r.drag, r.lift));
    }
    const double phi = (*wedge)["fit"]["phi_d_deg"].get<double>();
    char label[96];
    std::snprintf(label, sizeof label, "Eq. 6, φ_d = %.1f°", phi);
    chart.series = {measured, Series(label, derived["x_m"], derived["F_N_per_m"], 1.0),
                    Series("as printed", printed["x_m"], printed["F_N_per_m"], 1.0)};
    chart.inset_width = 0.42;
    chart.inset_height = 0.27;
    frame.chart = chart;
    frame.world.y1 += 0.04;
    if (std::string p = Save(recorder, frame, dir + "/fig10b_total_force.png"); !p.empty()) {
      written.push_back(p);
    }
  }
  return written;
}

}  // namespace furrow
