// The analysis a scene asks for, on the snapshots of a run: coarse-grained fields,
// the shear band, the pile, and at the end the wedge model with its fitted phi_d.
// Nothing here runs for a scene that asks for none of it.
#pragma once

#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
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

// One analysed snapshot's numbers (over its time window), as summary.json lists them.
struct AnalysisRow {
  double x = 0.0;  // m of travel
  bool band_found = false;
  double theta = NAN;        // rad, the shear band's angle ...
  double theta_sigma = NAN;  // ... and its standard error
  double band_contrast = NAN;
  double h = NAN;  // m, pile height
  bool has_repose = false;
  double repose = NAN;        // rad, alpha_r of the window-averaged front ...
  double repose_sigma = NAN;  // ... and its standard error
  double wedge_mass = NAN;    // kg/m
  double log_force_ratio = NAN;
  double quasi_static = NAN;      // share of the bed with I < 1e-3 (InertialNumberCensus) ...
  double far_quasi_static = NAN;  // ... and of the bed more than 10 d from the plate
};

// A number measured over a run's snapshots: the mean over the second half of the travel
// (where the pile has grown; all of it when that half has fewer than two), with the
// standard error of that mean (sd / sqrt(n); when n = 1, that snapshot's own error where it
// has one, a fit's, and none for a share).
struct Measured {
  double value = NAN, sigma = NAN;
  int samples = 0;
  bool ok() const { return samples > 0 && std::isfinite(value); }
};

// The inertial number at x = 6 d (the paper's Fig. 8): how much of the bed is
// quasi-static (I < 1e-3), near the plate and away from it.
struct InertialNumberCensus {
  double x = NAN;            // m of travel of the analysed snapshot
  double window = 0.0;       // s the velocities were taken over
  int cells = 0;             // cells with material (a finite I)
  double median = NAN;       // median I over them
  double below = NAN;        // share of them with I < 1e-3
  int near_cells = 0;        // cells within 2 d of the plate's face, in front of it
  double near_above = NAN;   // share of those with I > 1e-3 (dense flow)
  double near_median = NAN;  // median I over those
  int far_cells = 0;         // cells more than 10 d from the plate
  double far_below = NAN;    // share of those with I < 1e-3
  // The same by distance from the plate, in bands of kCensusBandEdges mean diameters
  // (the last band open): how far the flow reaches.
  struct Band {
    double from_d = 0.0, to_d = 0.0;  // mean grain diameters; to_d infinite for the last
    int cells = 0;
    double below = NAN;   // share with I < 1e-3
    double median = NAN;  // median I
  };
  std::vector<Band> bands;  // those with cells, nearest first
  // The distance (d) from which every band is mostly quasi-static (below > 1/2): where
  // the quasi-static bed begins; NaN when even the farthest band is not.
  double quasi_static_from_d = NAN;
};

// The band edges of InertialNumberCensus::bands, mean grain diameters.
inline constexpr double kCensusBandEdges[] = {0, 2, 5, 10, 15, 20, 30, 40, 60, 80, 120};

// Plate displacement of the paper's Fig. 8: six mean grain diameters.
double Figure8Displacement(const Model& model);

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
  Measured repose, band_angle;              // alpha_r and theta over the run
  Measured quasi_static, far_quasi_static;  // shares of the bed with I < 1e-3 over the run
  double model_band_angle = NAN;            // rad, Eq. (5) at the end of travel with alpha_r
  std::optional<InertialNumberCensus> figure8;
  std::optional<WedgeSummary> wedge;  // when the model asks for the wedge model or the fit
};

// The "analysis" object of summary.json.
nlohmann::json ToJson(const AnalysisSummary& summary);

class RunAnalysis {
 public:
  explicit RunAnalysis(const Model& model);

  // Fields, band and pile of one snapshot, as the model asks.
  SnapshotAnalysis Analyse(const Snapshot& snapshot);
  // The same over a window of snapshots (analysis.time_window): velocities from the
  // grains' displacements over it, stresses and the pile's surface averaged over it; the
  // numbers belong to the window's first snapshot, the one saved.
  SnapshotAnalysis Analyse(const std::vector<Snapshot>& window);

  // The measured table over the snapshots, the wedge model with alpha_r measured, the
  // fit of phi_d to the force curve.
  AnalysisSummary Summarise(const std::vector<ForceLogRow>& rows) const;

  // The wedge model's band angle at plate displacement x (for the frames' dashed line),
  // once a repose angle is known; the paper's Table 1 value is not assumed.
  std::optional<double> ModelBandAngle(double x) const;

  // alpha_r and theta measured so far (Measured).
  Measured MeasuredRepose() const;
  Measured MeasuredBandAngle() const;

  // The census of the first analysed snapshot at x >= 6 d, once there is one.
  const std::optional<InertialNumberCensus>& figure8() const { return figure8_; }

 private:
  SnapshotAnalysis Measure(std::span<const Snapshot* const> window,
                           std::optional<CoarseFields> fields);
  Measured OverTheRun(double AnalysisRow::*value, double AnalysisRow::*sigma) const;

  Model model_;
  std::optional<CoarseGrainer> grainer_;
  std::vector<AnalysisRow> table_;
  std::optional<InertialNumberCensus> figure8_;
};

// The census of a field's inertial number around the plate (the snapshot's).
InertialNumberCensus CensusOfInertialNumber(const CoarseFields& fields, const Snapshot& snapshot,
                                            double window);

// The named fields of `f` with their units, for run.h5 (/fields/<snapshot>/<name>).
struct NamedField {
  const char* name;
  const std::vector<double>* values;
  const char* units;
};
// The fields of `f` that are also in `saved` (OutputModel::saved_fields).
std::vector<NamedField> FieldsToSave(const CoarseFields& f, FieldMask saved);

}  // namespace furrow
