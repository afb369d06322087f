#include "app/run_analysis.h"

#include <algorithm>
#include <cmath>

#include "engine/analysis/friction_fit.h"
#include "engine/model.h"

namespace furrow {

namespace {

constexpr double kDegree = M_PI / 180.0;

bool Wants(const Scene& scene, const char* field) {
  const auto& f = scene.analysis.fields;
  return std::find(f.begin(), f.end(), field) != f.end();
}

double Median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

nlohmann::json NumberOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; }

}  // namespace

WedgeModelParams WedgeModelFor(const Scene& scene, double repose) {
  WedgeModelParams p;
  p.angle = scene.plate.angle;
  p.depth = scene.plate.depth;
  p.repose = repose;
  p.bulk_density = scene.bed.packing_fraction * scene.grains.density;
  p.gravity = kGravity;
  p.form = scene.analysis.printed_form ? WedgeForm::kPrinted : WedgeForm::kDerived;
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

FieldMask FieldsNeeded(const Scene& scene) {
  FieldMask mask = 0;
  if (Wants(scene, "density")) mask |= kFieldDensity | kFieldPackingFraction;
  if (Wants(scene, "velocity")) mask |= kFieldVelocity;
  if (Wants(scene, "strain_rate")) mask |= kFieldStrainRate | kFieldShearRate | kFieldVorticity;
  if (Wants(scene, "stress")) mask |= kFieldStress | kFieldPressure;
  if (Wants(scene, "inertial_number")) mask |= kFieldInertialNumber;
  if (scene.analysis.shear_band) mask |= kFieldShearRate;
  if (scene.render.enabled && HasLayer(scene.render, "inertial_number")) {
    mask |= kFieldInertialNumber;
  }
  return mask ? WithDependencies(mask) : 0;
}

bool AnalysisWanted(const Scene& scene) {
  const AnalysisSpec& a = scene.analysis;
  return FieldsNeeded(scene) != 0 || a.pile || a.wedge_model || a.fit;
}

RunAnalysis::RunAnalysis(const Scene& scene) : scene_(scene) {
  if (const FieldMask mask = FieldsNeeded(scene)) {
    CoarseGrainOptions options;
    options.kernel = scene.analysis.kernel == "lucy" ? KernelShape::kLucy : KernelShape::kGaussian;
    options.width = scene.analysis.kernel_width;
    options.cutoff = scene.analysis.kernel_cutoff;
    options.nx = scene.analysis.grid_nx;
    options.ny = scene.analysis.grid_ny;
    options.fields = mask;
    grainer_.emplace(options);
  }
}

SnapshotAnalysis RunAnalysis::Analyse(const Snapshot& s) {
  return Measure(s, grainer_ ? std::optional(grainer_->Compute(s)) : std::nullopt);
}

SnapshotAnalysis RunAnalysis::Analyse(const std::vector<Snapshot>& window) {
  std::vector<const Snapshot*> pointers;
  for (const Snapshot& s : window) pointers.push_back(&s);
  return Measure(window.front(),
                 grainer_ ? std::optional(grainer_->ComputeAverage(pointers)) : std::nullopt);
}

SnapshotAnalysis RunAnalysis::Measure(const Snapshot& s, std::optional<CoarseFields> fields) {
  SnapshotAnalysis out;
  out.plate_displacement = s.plate_displacement;
  out.fields = std::move(fields);
  const bool moving = s.plate_displacement > 0.0;
  if (moving && scene_.analysis.shear_band && out.fields) {
    out.band = FindShearBand(*out.fields, s.plate, s.free_surface);
  }
  const bool need_pile = scene_.analysis.pile || scene_.analysis.wedge_model || scene_.analysis.fit;
  if (moving && need_pile) {
    const double theta = out.band && out.band->found ? out.band->angle : NAN;
    out.pile = AnalysePile(s, theta, kGravity);
  }
  if (moving && (out.band || out.pile)) {
    Row row{};
    row.x = s.plate_displacement;
    row.band_found = out.band && out.band->found;
    row.theta = row.band_found ? out.band->angle : NAN;
    row.band_contrast = row.band_found ? out.band->contrast : NAN;
    row.has_repose = out.pile && out.pile->has_repose;
    row.h = out.pile ? out.pile->height : NAN;
    row.repose = row.has_repose ? out.pile->repose : NAN;
    row.wedge_mass = out.pile ? out.pile->wedge_mass : NAN;
    row.log_force_ratio = out.pile ? out.pile->log_force_ratio : NAN;
    table_.push_back(row);
  }
  return out;
}

std::optional<double> RunAnalysis::ModelBandAngle(double x) const {
  std::vector<double> repose;
  for (const Row& r : table_) {
    if (r.has_repose) repose.push_back(r.repose);
  }
  const double alpha = Median(repose);
  if (!std::isfinite(alpha) || x <= 0.0) return std::nullopt;
  return BandAngle(WedgeModelFor(scene_, alpha), x);  // Eq. (5): theta needs no phi_d
}

std::optional<double> RunAnalysis::MeasuredRepose() const {
  // The pile's repose angle settles once the pile has grown.
  std::vector<double> late, all;
  for (const Row& r : table_) {
    if (!r.has_repose) continue;
    all.push_back(r.repose);
    if (r.x >= 0.5 * scene_.plate.travel) late.push_back(r.repose);
  }
  const double alpha = Median(late.empty() ? all : late);
  return std::isfinite(alpha) ? std::optional(alpha) : std::nullopt;
}

nlohmann::json RunAnalysis::Summary(const std::vector<ForceLogRow>& rows) const {
  nlohmann::json out = nlohmann::json::object();
  nlohmann::json table = nlohmann::json::array();
  for (const Row& r : table_) {
    table.push_back({{"x_m", r.x},
                     {"theta_deg", NumberOrNull(r.theta / kDegree)},
                     {"band_contrast", NumberOrNull(r.band_contrast)},
                     {"pile_height_m", NumberOrNull(r.h)},
                     {"repose_deg", NumberOrNull(r.repose / kDegree)},
                     {"wedge_mass_kg_per_m", NumberOrNull(r.wedge_mass)},
                     {"log_force_over_Mg", NumberOrNull(r.log_force_ratio)}});
  }
  out["snapshots"] = std::move(table);
  if (!table_.empty()) {
    const Row& last = table_.back();
    out["final"] = {{"x_m", last.x},
                    {"theta_deg", NumberOrNull(last.theta / kDegree)},
                    {"pile_height_m", NumberOrNull(last.h)},
                    {"repose_deg", NumberOrNull(last.repose / kDegree)},
                    {"wedge_mass_kg_per_m", NumberOrNull(last.wedge_mass)}};
  }
  if (!scene_.analysis.wedge_model && !scene_.analysis.fit) return out;

  const std::optional<double> repose = MeasuredRepose();
  if (!repose) {
    out["wedge_model"] = {{"error", "no angle of repose was measured (no pile found), so the "
                                    "wedge model cannot be evaluated"}};
    return out;
  }
  const double alpha = *repose;
  WedgeModelParams model = WedgeModelFor(scene_, alpha);
  std::vector<double> x, force;
  TotalForceCurve(rows, &x, &force);
  nlohmann::json wedge = {{"repose_deg_measured", alpha / kDegree},
                          {"form", scene_.analysis.printed_form ? "printed" : "derived"},
                          {"bulk_density_kg_per_m3", model.bulk_density}};
  const FrictionFit fit = FitDynamicFrictionAngle(model, x, force, {});
  wedge["fit"] = {{"ok", fit.ok},
                  {"message", fit.message},
                  {"phi_d_deg", NumberOrNull(fit.phi_d / kDegree)},
                  {"sigma_phi_d_deg", NumberOrNull(fit.sigma_phi_d / kDegree)},
                  {"rms_residual_N_per_m", NumberOrNull(fit.rms_residual)},
                  {"points", fit.points}};
  // Both forms of Eq. (6) with the fitted phi_d, next to the measured total force.
  if (fit.ok) {
    model.friction_angle = fit.phi_d;
    nlohmann::json curves = nlohmann::json::object();
    for (WedgeForm form : {WedgeForm::kDerived, WedgeForm::kPrinted}) {
      model.form = form;
      nlohmann::json c = {{"x_m", {}}, {"h_m", {}}, {"theta_deg", {}}, {"F_N_per_m", {}},
                          {"drag_N_per_m", {}}, {"lift_N_per_m", {}}};
      for (const WedgePoint& p : WedgeModelCurve(model, scene_.plate.travel, 21)) {
        c["x_m"].push_back(p.x);
        c["h_m"].push_back(NumberOrNull(p.h));
        c["theta_deg"].push_back(NumberOrNull(p.theta / kDegree));
        c["F_N_per_m"].push_back(NumberOrNull(p.force));
        c["drag_N_per_m"].push_back(NumberOrNull(p.drag));
        c["lift_N_per_m"].push_back(NumberOrNull(p.lift));
      }
      curves[form == WedgeForm::kDerived ? "derived" : "printed"] = std::move(c);
    }
    wedge["model_curves"] = std::move(curves);
  }
  // The measured total force on the same 21 points (nearest logged row).
  nlohmann::json measured = {{"x_m", {}}, {"F_N_per_m", {}}};
  for (int k = 0; k <= 20 && !x.empty(); ++k) {
    const double xk = scene_.plate.travel * k / 20.0;
    const auto it = std::lower_bound(x.begin(), x.end(), xk);
    const size_t i = std::min<size_t>(size_t(it - x.begin()), x.size() - 1);
    measured["x_m"].push_back(x[i]);
    measured["F_N_per_m"].push_back(force[i]);
  }
  wedge["measured"] = std::move(measured);
  out["wedge_model"] = std::move(wedge);
  return out;
}

std::vector<NamedField> FieldsToSave(const CoarseFields& f) {
  std::vector<NamedField> out;
  auto add = [&](FieldFlag flag, const char* name, const std::vector<double>& v,
                 const char* units) {
    if (f.Has(flag)) out.push_back({name, &v, units});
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
  add(kFieldInertialNumber, "inertial_number", f.inertial_number, "1");
  return out;
}

}  // namespace furrow
