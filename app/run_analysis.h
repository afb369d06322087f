// The analysis a scene asks for, on the snapshots of a run: coarse-grained fields,
// the shear band, the pile, and at the end the wedge model with its fitted phi_d.
// Nothing here runs for a scene that asks for none of it.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "app/force_log_row.h"
#include "app/frame_builder.h"
#include "engine/analysis/coarse_grain.h"
#include "engine/analysis/pile.h"
#include "engine/analysis/shear_band.h"
#include "engine/analysis/wedge_model.h"
#include "engine/scene.h"
#include "engine/snapshot.h"

namespace furrow {

// Which coarse-grained fields a scene needs: those it lists, plus the shear rate for a
// shear band, plus the inertial number for the inertial-number layer.
FieldMask FieldsNeeded(const Scene& scene);
// Anything at all to analyse at the snapshots?
bool AnalysisWanted(const Scene& scene);

struct SnapshotAnalysis {
  double plate_displacement = 0.0;  // m
  std::optional<CoarseFields> fields;
  std::optional<ShearBand> band;
  std::optional<PileAnalysis> pile;
};

// What a frame draws of one snapshot's analysis (the wedge model's band is added apart).
FrameOverlays OverlaysOf(const SnapshotAnalysis& analysis);

// The wedge model of a scene's plate and bed, with the angle of repose given (rad); the
// form of Eq. (6) as the scene asks.
WedgeModelParams WedgeModelFor(const Scene& scene, double repose);

// The total force |(drag, lift)| against plate displacement, from the moving rows.
void TotalForceCurve(const std::vector<ForceLogRow>& rows, std::vector<double>* x,
                     std::vector<double>* force);

class RunAnalysis {
 public:
  explicit RunAnalysis(const Scene& scene);

  // Fields, band and pile of one snapshot, as the scene asks.
  SnapshotAnalysis Analyse(const Snapshot& snapshot);
  // The same with the fields averaged over a window of snapshots (analysis.time_window);
  // the band and the pile are those of the window's first snapshot, the one saved.
  SnapshotAnalysis Analyse(const std::vector<Snapshot>& window);

  // The measured table over the snapshots, the wedge model with alpha_r measured, the
  // fit of phi_d to the force curve: the "analysis" object of summary.json.
  nlohmann::json Summary(const std::vector<ForceLogRow>& rows) const;

  // The wedge model's band angle at plate displacement x (for the frames' dashed line),
  // once a repose angle and phi_d are known (after the run); the paper's Table 1 value
  // is not assumed.
  std::optional<double> ModelBandAngle(double x) const;

  // alpha_r measured so far: the median over the second half of the travel when it has
  // measurements, else over all of them; nothing when no pile had a repose angle.
  std::optional<double> MeasuredRepose() const;

 private:
  SnapshotAnalysis Measure(const Snapshot& s, std::optional<CoarseFields> fields);

  Scene scene_;
  std::optional<CoarseGrainer> grainer_;
  struct Row {
    double x, theta, band_contrast, h, repose, wedge_mass, log_force_ratio;
    bool band_found, has_repose;
  };
  std::vector<Row> table_;
};

// The named fields of `f` with their units, for run.h5 (/fields/<snapshot>/<name>).
struct NamedField {
  const char* name;
  const std::vector<double>* values;
  const char* units;
};
std::vector<NamedField> FieldsToSave(const CoarseFields& f);

}  // namespace furrow
