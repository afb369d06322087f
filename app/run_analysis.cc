#include "app/run_analysis.h"

#include <algorithm>
#include <cmath>

#include "engine/units.h"

namespace furrow {

namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

nlohmann::json NumberOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; }

}  // namespace

WedgeModelParams WedgeModelFor(const Model& model, double repose) {
  WedgeModelParams p;
  p.angle = model.plate.shape.angle;
  p.depth = model.plate.shape.depth;
  p.repose = repose;
  p.bulk_density = model.bed.packing_fraction * model.grains.density;
  p.gravity = model.gravity;
  p.form = model.analysis.form;
  return p;
}

FrameOverlays OverlaysOf(const SnapshotAnalysis& a) {
  FrameOverlays o;
  o.fields = a.fields ? &*a.fields : nullptr;
  o.band = a.band ? &*a.band : nullptr;
  o.pile = a.pile ? &*a.pile : nullptr;
  return o;
}

void TotalForceCurve(const std::vector<ForceLogRow>& rows, std::vector<double>* x,
                     std::vector<double>* force) {
  for (const ForceLogRow& r : rows) {
    if (r.time < 0.0) continue;
    x->push_back(r.plate_x);
    force->push_back(std::hypot(r.drag, r.lift));
  }
}

RunAnalysis::RunAnalysis(const Model& model) : model_(model) {
  const AnalysisModel& a = model.analysis;
  if (a.fields) {
    CoarseGrainOptions options;
    options.kernel = a.kernel;
    options.width = a.kernel_width;
    options.cutoff = a.kernel_cutoff;
    options.nx = a.grid_nx;
    options.ny = a.grid_ny;
    options.fields = a.fields;
    grainer_.emplace(options);
  }
}

SnapshotAnalysis RunAnalysis::Analyse(const Snapshot& s) {
  const Snapshot* one[] = {&s};
  return Measure(one, grainer_ ? std::optional(grainer_->Compute(s)) : std::nullopt);
}

SnapshotAnalysis RunAnalysis::Analyse(const std::vector<Snapshot>& window) {
  std::vector<const Snapshot*> pointers;
  for (const Snapshot& s : window) pointers.push_back(&s);
  return Measure(pointers,
                 grainer_ ? std::optional(grainer_->ComputeAverage(pointers)) : std::nullopt);
}

SnapshotAnalysis RunAnalysis::Measure(std::span<const Snapshot* const> window,
                                      std::optional<CoarseFields> fields) {
  const Snapshot& s = *window.front();
  SnapshotAnalysis out;
  out.plate_displacement = s.plate_displacement;
  out.fields = std::move(fields);
  const bool moving = s.plate_displacement > 0.0;
  const AnalysisModel& a = model_.analysis;
  if (moving && a.shear_band && out.fields) {
    out.band = FindShearBand(*out.fields, s.plate, s.free_surface);
  }
  if (moving && (a.pile || a.wedge_model || a.fit)) {
    const double theta = out.band && out.band->found ? out.band->angle : NAN;
    out.pile = AnalysePile(window, theta, model_.gravity);
  }
  std::optional<InertialNumberCensus> census;
  if (out.fields && out.fields->Has(kFieldInertialNumber)) {
    census = CensusOfInertialNumber(*out.fields, s, window.back()->time - window.front()->time);
    if (!figure8_ && s.plate_displacement >= Figure8Displacement(model_) - 1e-9) {
      figure8_ = census;
    }
  }
  if (moving && (out.band || out.pile || census)) {
    AnalysisRow row;
    row.quasi_static = census ? census->below : NAN;
    row.far_quasi_static = census ? census->far_below : NAN;
    row.x = s.plate_displacement;
    row.band_found = out.band && out.band->found;
    row.theta = row.band_found ? out.band->angle : NAN;
    row.theta_sigma = row.band_found ? out.band->angle_sigma : NAN;
    row.band_contrast = row.band_found ? out.band->contrast : NAN;
    row.has_repose = out.pile && out.pile->has_repose;
    row.h = out.pile ? out.pile->height : NAN;
    row.repose = row.has_repose ? out.pile->repose : NAN;
    row.repose_sigma = row.has_repose ? out.pile->repose_sigma : NAN;
    row.wedge_mass = out.pile ? out.pile->wedge_mass : NAN;
    row.log_force_ratio = out.pile ? out.pile->log_force_ratio : NAN;
    table_.push_back(row);
  }
  return out;
}

std::optional<double> RunAnalysis::ModelBandAngle(double x) const {
  const Measured alpha = MeasuredRepose();
  if (!alpha.ok() || x <= 0.0) return std::nullopt;
  return BandAngle(WedgeModelFor(model_, alpha.value), x);  // Eq. (5): theta needs no phi_d
}

Measured RunAnalysis::OverTheRun(double AnalysisRow::*value, double AnalysisRow::*sigma) const {
  // The pile and its band settle once the pile has grown: the second half of the travel.
  std::vector<const AnalysisRow*> late, all;
  for (const AnalysisRow& r : table_) {
    if (!std::isfinite(r.*value)) continue;
    all.push_back(&r);
    if (r.x >= 0.5 * model_.plate.travel) late.push_back(&r);
  }
  const std::vector<const AnalysisRow*>& used = late.size() >= 2 ? late : all;
  Measured m;
  m.samples = int(used.size());
  if (used.empty()) return m;
  double sum = 0.0;
  for (const AnalysisRow* r : used) sum += r->*value;
  m.value = sum / m.samples;
  if (m.samples == 1) {
    // One sample: its own error where it has one (a fit's), none for a share.
    if (sigma) m.sigma = used.front()->*sigma;
    return m;
  }
  double var = 0.0;
  for (const AnalysisRow* r : used) var += (r->*value - m.value) * (r->*value - m.value);
  m.sigma = std::sqrt(var / (m.samples - 1) / m.samples);
  return m;
}

Measured RunAnalysis::MeasuredRepose() const {
  return OverTheRun(&AnalysisRow::repose, &AnalysisRow::repose_sigma);
}

Measured RunAnalysis::MeasuredBandAngle() const {
  return OverTheRun(&AnalysisRow::theta, &AnalysisRow::theta_sigma);
}

double Figure8Displacement(const Model& model) { return 12.0 * model.grains.mean_radius; }

InertialNumberCensus CensusOfInertialNumber(const CoarseFields& f, const Snapshot& s,
                                            double window) {
  InertialNumberCensus c;
  c.x = s.plate_displacement;
  c.window = window;
  std::vector<double> values, near;
  int below = 0, near_above = 0, far_below = 0;
  const double d = f.mean_diameter;
  constexpr int kBands = int(std::size(kCensusBandEdges));
  std::vector<std::vector<double>> banded(kBands);
  for (int j = 0; j < f.grid.ny; ++j) {
    for (int i = 0; i < f.grid.nx; ++i) {
      const double v = f.inertial_number[f.grid.Index(i, j)];
      if (!std::isfinite(v)) continue;
      values.push_back(v);
      below += v < 1e-3;
      if (!s.has_plate) continue;
      const double x = f.grid.CellX(i), y = f.grid.CellY(j);
      double cx, cy;
      const double gap = s.plate.DistanceToCentreLine(x, y, cx, cy) - s.plate.half_thickness;
      if (gap < 2.0 * d && s.plate.FaceSide(x, y) > 0.0) {
        ++c.near_cells;
        near_above += v > 1e-3;
        near.push_back(v);
      }
      if (gap > 10.0 * d) {
        ++c.far_cells;
        far_below += v < 1e-3;
      }
      const double* edge =
          std::upper_bound(std::begin(kCensusBandEdges), std::end(kCensusBandEdges), gap / d);
      if (edge != std::begin(kCensusBandEdges))
        banded[edge - std::begin(kCensusBandEdges) - 1].push_back(v);
    }
  }
  for (int b = 0; b < kBands; ++b) {
    if (banded[b].empty()) continue;
    InertialNumberCensus::Band band;
    band.from_d = kCensusBandEdges[b];
    band.to_d = b + 1 < kBands ? kCensusBandEdges[b + 1] : INFINITY;
    band.cells = int(banded[b].size());
    band.below = double(std::count_if(banded[b].begin(), banded[b].end(),
                                      [](double v) { return v < 1e-3; })) /
                 band.cells;
    band.median = Median(banded[b]);
    c.bands.push_back(band);
  }
  for (auto band = c.bands.rbegin(); band != c.bands.rend() && band->below > 0.5; ++band) {
    c.quasi_static_from_d = band->from_d;
  }
  c.cells = int(values.size());
  if (values.empty()) return c;
  c.median = Median(values);
  c.below = double(below) / c.cells;
  if (c.near_cells) c.near_above = double(near_above) / c.near_cells;
  c.near_median = Median(near);
  if (c.far_cells) c.far_below = double(far_below) / c.far_cells;
  return c;
}

AnalysisSummary RunAnalysis::Summarise(const std::vector<ForceLogRow>& rows) const {
  AnalysisSummary out;
  out.snapshots = table_;
  out.repose = MeasuredRepose();
  out.band_angle = MeasuredBandAngle();
  out.figure8 = figure8_;
  out.quasi_static = OverTheRun(&AnalysisRow::quasi_static, nullptr);
  out.far_quasi_static = OverTheRun(&AnalysisRow::far_quasi_static, nullptr);
  if (out.repose.ok()) {
    out.model_band_angle = BandAngle(WedgeModelFor(model_, out.repose.value), model_.plate.travel);
  }
  if (!model_.analysis.wedge_model && !model_.analysis.fit) return out;
  WedgeSummary& wedge = out.wedge.emplace();
  if (!out.repose.ok()) {
    wedge.error =
        "no angle of repose was measured (no pile found), so the wedge model cannot be evaluated";
    return out;
  }
  wedge.repose = out.repose.value;
  wedge.params = WedgeModelFor(model_, wedge.repose);
  std::vector<double> x, force;
  TotalForceCurve(rows, &x, &force);
  wedge.fit = FitDynamicFrictionAngle(wedge.params, x, force, {});
  // Both forms of Eq. (6) with the fitted phi_d, next to the measured total force.
  if (wedge.fit.ok) {
    wedge.params.friction_angle = wedge.fit.phi_d;
    WedgeModelParams p = wedge.params;
    p.form = WedgeForm::kDerived;
    wedge.derived = WedgeModelCurve(p, model_.plate.travel, 21);
    p.form = WedgeForm::kPrinted;
    wedge.printed = WedgeModelCurve(p, model_.plate.travel, 21);
  }
  // The measured total force on the same 21 points (nearest logged row).
  for (int k = 0; k <= 20 && !x.empty(); ++k) {
    const double xk = model_.plate.travel * k / 20.0;
    const auto it = std::lower_bound(x.begin(), x.end(), xk);
    const size_t i = std::min<size_t>(size_t(it - x.begin()), x.size() - 1);
    wedge.measured_x.push_back(x[i]);
    wedge.measured_force.push_back(force[i]);
  }
  return out;
}

nlohmann::json ToJson(const AnalysisSummary& s) {
  nlohmann::json out = nlohmann::json::object();
  nlohmann::json table = nlohmann::json::array();
  for (const AnalysisRow& r : s.snapshots) {
    table.push_back({{"x_m", r.x},
                     {"theta_deg", NumberOrNull(Degrees(r.theta))},
                     {"theta_sigma_deg", NumberOrNull(Degrees(r.theta_sigma))},
                     {"band_contrast", NumberOrNull(r.band_contrast)},
                     {"pile_height_m", NumberOrNull(r.h)},
                     {"repose_deg", NumberOrNull(Degrees(r.repose))},
                     {"repose_sigma_deg", NumberOrNull(Degrees(r.repose_sigma))},
                     {"wedge_mass_kg_per_m", NumberOrNull(r.wedge_mass)},
                     {"log_force_over_Mg", NumberOrNull(r.log_force_ratio)},
                     {"quasi_static_share", NumberOrNull(r.quasi_static)},
                     {"far_quasi_static_share", NumberOrNull(r.far_quasi_static)}});
  }
  out["snapshots"] = std::move(table);
  if (!s.snapshots.empty()) {
    const AnalysisRow& last = s.snapshots.back();
    out["final"] = {{"x_m", last.x},
                    {"theta_deg", NumberOrNull(Degrees(last.theta))},
                    {"pile_height_m", NumberOrNull(last.h)},
                    {"repose_deg", NumberOrNull(Degrees(last.repose))},
                    {"wedge_mass_kg_per_m", NumberOrNull(last.wedge_mass)}};
  }
  auto measured = [](const Measured& m) {
    return nlohmann::json{{"deg", NumberOrNull(Degrees(m.value))},
                          {"sigma_deg", NumberOrNull(Degrees(m.sigma))},
                          {"snapshots", m.samples}};
  };
  out["repose_measured"] = measured(s.repose);
  out["band_angle_measured"] = measured(s.band_angle);
  out["band_angle_model_deg"] = NumberOrNull(Degrees(s.model_band_angle));
  out["measured_over"] =
      "the mean over the snapshots of the travel's second half (all when it "
      "has fewer than two) and the standard error of that mean";
  if (s.figure8) {
    const InertialNumberCensus& c = *s.figure8;
    out["figure8"] = {{"x_m", c.x},
                      {"velocity_window_s", c.window},
                      {"cells", c.cells},
                      {"median_inertial_number", NumberOrNull(c.median)},
                      {"fraction_below_1e-3", NumberOrNull(c.below)},
                      {"near_plate_cells", c.near_cells},
                      {"near_plate_fraction_above_1e-3", NumberOrNull(c.near_above)},
                      {"near_plate_median_inertial_number", NumberOrNull(c.near_median)},
                      {"far_cells", c.far_cells},
                      {"far_fraction_below_1e-3", NumberOrNull(c.far_below)},
                      {"regions",
                       "near: within 2 d of the plate's face, in front of it; far: more "
                       "than 10 d from the plate"}};
    nlohmann::json bands = nlohmann::json::array();
    for (const InertialNumberCensus::Band& b : c.bands) {
      bands.push_back({{"from_d", b.from_d},
                       {"to_d", NumberOrNull(b.to_d)},
                       {"cells", b.cells},
                       {"fraction_below_1e-3", NumberOrNull(b.below)},
                       {"median_inertial_number", NumberOrNull(b.median)}});
    }
    out["figure8"]["by_distance"] = std::move(bands);
    out["figure8"]["quasi_static_from_d"] = NumberOrNull(c.quasi_static_from_d);
    out["figure8"]["by_distance_what"] =
        "the cells in bands of distance from the plate's surface (mean grain diameters d; "
        "to_d null: no bound), and the distance from which every band has most of its cells "
        "below I = 1e-3 (null: none)";
  }
  if (s.quasi_static.ok()) {
    auto share = [](const Measured& m) {
      return nlohmann::json{{"mean", NumberOrNull(m.value)},
                            {"sigma", NumberOrNull(m.sigma)},
                            {"snapshots", m.samples}};
    };
    out["quasi_static_share"] = {{"bed", share(s.quasi_static)},
                                 {"far", share(s.far_quasi_static)},
                                 {"what",
                                  "the share of the bed with I < 1e-3 (far: more than "
                                  "10 d from the plate), measured as alpha_r and theta"}};
  }
  if (!s.wedge) return out;
  const WedgeSummary& w = *s.wedge;
  if (!w.error.empty()) {
    out["wedge_model"] = {{"error", w.error}};
    return out;
  }
  nlohmann::json wedge = {{"repose_deg_measured", Degrees(w.repose)},
                          {"form", w.params.form == WedgeForm::kPrinted ? "printed" : "derived"},
                          {"bulk_density_kg_per_m3", w.params.bulk_density}};
  wedge["fit"] = {{"ok", w.fit.ok},
                  {"message", w.fit.message},
                  {"phi_d_deg", NumberOrNull(Degrees(w.fit.phi_d))},
                  {"sigma_phi_d_deg", NumberOrNull(Degrees(w.fit.sigma_phi_d))},
                  {"rms_residual_N_per_m", NumberOrNull(w.fit.rms_residual)},
                  {"points", w.fit.points}};
  if (w.fit.ok) {
    nlohmann::json curves = nlohmann::json::object();
    for (const auto& [name, curve] : {std::pair{"derived", &w.derived}, {"printed", &w.printed}}) {
      nlohmann::json c = {{"x_m", {}},       {"h_m", {}},          {"theta_deg", {}},
                          {"F_N_per_m", {}}, {"drag_N_per_m", {}}, {"lift_N_per_m", {}}};
      for (const WedgePoint& p : *curve) {
        c["x_m"].push_back(p.x);
        c["h_m"].push_back(NumberOrNull(p.h));
        c["theta_deg"].push_back(NumberOrNull(Degrees(p.theta)));
        c["F_N_per_m"].push_back(NumberOrNull(p.force));
        c["drag_N_per_m"].push_back(NumberOrNull(p.drag));
        c["lift_N_per_m"].push_back(NumberOrNull(p.lift));
      }
      curves[name] = std::move(c);
    }
    wedge["model_curves"] = std::move(curves);
  }
  wedge["measured"] = {{"x_m", w.measured_x}, {"F_N_per_m", w.measured_force}};
  out["wedge_model"] = std::move(wedge);
  return out;
}

std::vector<NamedField> FieldsToSave(const CoarseFields& f, FieldMask saved) {
  std::vector<NamedField> out;
  auto add = [&](FieldFlag flag, const char* name, const std::vector<double>& v,
                 const char* units) {
    if (f.Has(flag) && (saved & flag)) out.push_back({name, &v, units});
  };
  add(kFieldPackingFraction, "packing_fraction", f.packing_fraction, "1");
  add(kFieldDensity, "density", f.density, "kg/m^3");
  add(kFieldVelocity, "vx", f.vx, "m/s");
  add(kFieldVelocity, "vy", f.vy, "m/s");
  add(kFieldStrainRate, "strain_rate_xx", f.strain_xx, "1/s");
  add(kFieldStrainRate, "strain_rate_xy", f.strain_xy, "1/s");
  add(kFieldStrainRate, "strain_rate_yy", f.strain_yy, "1/s");
  add(kFieldVorticity, "vorticity", f.vorticity, "1/s");
  add(kFieldShearRate, "shear_rate", f.shear_rate, "1/s");
  add(kFieldStress, "stress_xx", f.stress_xx, "Pa");
  add(kFieldStress, "stress_xy", f.stress_xy, "Pa");
  add(kFieldStress, "stress_yy", f.stress_yy, "Pa");
  add(kFieldPressure, "pressure", f.pressure, "Pa");
  add(kFieldPrincipalStress, "principal_stress_angle", f.principal_stress_angle, "rad");
  add(kFieldInertialNumber, "inertial_number", f.inertial_number, "1");
  return out;
}

}  // namespace furrow
