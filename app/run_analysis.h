// The analysis a scene asks for, on the snapshots of a run: coarse-grained fields,
// the shear band, the pile, and at the end the wedge model with its fitted phi_d.
// Nothing here runs for a scene that asks for none of it.
#pragma once

#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "app/force_log.h"
#include "app/frame_builder.h"
#include "engine/analysis/coarse_grain.h"
#include "engine/analysis/friction_fit.h"
#include "engine/analysis/pile.h"
#include "engine/analysis/shear_band.h"
#include "engine/analysis/wedge_model.h"
#include "engine/model.h"
#include "engine/snapshot.h"

namespace furrow {

struct SnapshotAnalysis {
  double plate_displacement = 0.0;  // m
  std::optional<CoarseFields> fields;
  std::optional<ShearBand> band;
  std::optional<PileAnalysis> pile;
};

// What a frame draws of one snapshot's analysis (the wedge model's band is added apart).
FrameOverlays OverlaysOf(const SnapshotAnalysis& analysis);

// The wedge model of a run's plate and bed, with the angle of repose given (rad); the
// form of Eq. (6) as the model asks.
WedgeModelParams WedgeModelFor(const Model& model, double repose);

// The total force |(drag, lift)| against plate displacement, from the moving rows.
void TotalForceCurve(const std::vector<ForceLogRow>& rows, std::vector<double>* x,
                     std::vector<double>* force);

// One analysed snapshot's numbers, as summary.json lists them.
struct AnalysisRow {
  double x = 0.0;  // m of travel
  bool band_found = false;
  double theta = NAN;  // rad
  double band_contrast = NAN;
  double h = NAN;  // m, pile height
  bool has_repose = false;
  double repose = NAN;      // rad
  double wedge_mass = NAN;  // kg/m
  double log_force_ratio = NAN;
};

// The wedge model against a run: alpha_r measured, phi_d fitted, both forms of Eq. (6)
// with that phi_d, and the measured total force on the same travel points.
struct WedgeSummary {
  std::string error;        // why the model could not be evaluated ("" = it was)
  double repose = NAN;      // rad, measured alpha_r
  WedgeModelParams params;  // with the fitted phi_d when fit.ok
  FrictionFit fit;
  std::vector<WedgePoint> derived, printed;        // when fit.ok
  std::vector<double> measured_x, measured_force;  // m, N/m
};

struct AnalysisSummary {
  std::vector<AnalysisRow> snapshots;
  std::optional<WedgeSummary> wedge;  // when the model asks for the wedge model or the fit
};

// The "analysis" object of summary.json.
nlohmann::json ToJson(const AnalysisSummary& summary);

class RunAnalysis {
 public:
  explicit RunAnalysis(const Model& model);

  // Fields, band and pile of one snapshot, as the model asks.
  SnapshotAnalysis Analyse(const Snapshot& snapshot);
  // The same with the fields averaged over a window of snapshots (analysis.time_window);
  // the band and the pile are those of the window's first snapshot, the one saved.
  SnapshotAnalysis Analyse(const std::vector<Snapshot>& window);

  // The measured table over the snapshots, the wedge model with alpha_r measured, the
  // fit of phi_d to the force curve.
  AnalysisSummary Summarise(const std::vector<ForceLogRow>& rows) const;

  // The wedge model's band angle at plate displacement x (for the frames' dashed line),
  // once a repose angle is known; the paper's Table 1 value is not assumed.
  std::optional<double> ModelBandAngle(double x) const;

  // alpha_r measured so far: the median over the second half of the travel when it has
  // measurements, else over all of them; nothing when no pile had a repose angle.
  std::optional<double> MeasuredRepose() const;

 private:
  SnapshotAnalysis Measure(const Snapshot& s, std::optional<CoarseFields> fields);

  Model model_;
  std::optional<CoarseGrainer> grainer_;
  std::vector<AnalysisRow> table_;
};

// The named fields of `f` with their units, for run.h5 (/fields/<snapshot>/<name>).
struct NamedField {
  const char* name;
  const std::vector<double>* values;
  const char* units;
};
std::vector<NamedField> FieldsToSave(const CoarseFields& f);

}  // namespace furrow
