// What `furrow report` reads of a study folder, as plain data: each case's plate angle and
// speed, its ensemble curves (mean and standard error over seeds per travel bin, from
// study.h5, and the total force from the runs' force logs), its per-run numbers averaged
// over the seeds, and the paper's Fig. 8 maps averaged over the seeds. The claims and the
// figures read this alone, so tests can hand them synthetic ensembles.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "app/study_ensemble.h"  // BinStats
#include "engine/analysis/field_grid.h"
#include "engine/analysis/wedge_model.h"
#include "engine/model.h"
#include "engine/snapshot.h"

namespace furrow {

// A case's numbers over its complete runs: mean and standard error over seeds.
enum CaseMeasure {
  kMeasureDrag,          // N/m, mean over the whole travel
  kMeasureLift,          // N/m
  kMeasureDragOverLift,  // 1, each run's whole-travel drag / lift
  kMeasureRepose,        // degrees, alpha_r over the travel's second half
  kMeasureTheta,         // degrees, the measured shear band
  kMeasureWedgeMass,     // kg/m, at the end of the travel
  kMeasurePhiD,          // degrees, fitted to each run's total force
  kMeasureBedBelow,      // share of the bed with I < 1e-3 at x = 6 d
  kMeasureFarBelow,      // the same, more than 10 d from the plate
  kMeasureNearAbove,     // share within 2 d of the plate's face with I > 1e-3
  kMeasureNearI,         // median I within 2 d of the plate's face
  kMeasureQuasiFrom,     // mean diameters: where the bed turns mostly quasi-static (x = 6 d)
  kCaseMeasures
};

struct CaseMeasureInfo {
  const char* name;   // "drag", for messages
  const char* units;  // "N/m"
};
const CaseMeasureInfo& MeasureInfo(int measure);

// An ensemble curve over travel bins: x at the bins' centres, one BinStats per bin.
struct EnsembleCurve {
  std::vector<double> x;  // m
  std::vector<BinStats> stats;
};

struct ReportCase {
  int index = 0;
  std::string label;       // "plate.angle=30 plate.speed=0.02"
  std::string dir;         // "case-000"
  double angle_deg = 0.0;  // A
  double speed = 0.0;      // V, m/s
  double travel = 0.0;     // m
  int64_t runs = 0, complete = 0;
  EnsembleCurve drag, lift, total_force, pile_height;
  std::array<BinStats, kCaseMeasures> measures;
  // The case's plate and bed for the wedge model (alpha_r and phi_d are set per use).
  std::optional<WedgeModelParams> wedge;
};

// The inertial number at x = 6 d of one case, averaged over its seeds (Fig. 8): the mean of
// log10 I in each cell over the runs with a value there (NaN where fewer than half have
// one), drawn with the first run's plate and box.
struct InertialMap {
  int case_index = 0;
  FieldGrid grid;
  std::vector<double> mean_i;  // 10^(mean log10 I), [iy * nx + ix]
  int runs = 0;                // runs averaged
  double x = 0.0;              // m, plate travel of the snapshot
  double window = 0.0;         // s, the velocities' time window
  Snapshot snapshot;           // the first run's, for the plate and the box
  Model model;                 // the case's, for the frame's caption
  // The share of the bed below I = 1e-3 by distance from the plate (the census's bands,
  // kCensusBandEdges), mean and SE over the runs that reach each band.
  std::vector<double> band_from_d, band_to_d;
  std::vector<BinStats> band_below;
};

struct ReportData {
  std::string study_dir;
  std::string name, study_hash, version;
  std::vector<std::string> axes;
  std::vector<uint64_t> seeds;
  std::vector<ReportCase> cases;
  std::vector<InertialMap> maps;   // the paper's Fig. 8 cases that the study holds
  std::vector<std::string> notes;  // what is missing or could not be read, for the reader
};

// The case with plate angle A (deg) and speed V (m/s), or nullptr.
const ReportCase* FindCase(const ReportData& data, double angle_deg, double speed);

// The paper's grid of cases (Table 1): A = 30, 45, 60 deg; V = 0.2, 0.1, 0.02 m/s; and its
// phi_d (degrees) for each, [speed][angle].
inline constexpr double kPaperAngles[3] = {30.0, 45.0, 60.0};
inline constexpr double kPaperSpeeds[3] = {0.2, 0.1, 0.02};
inline constexpr double kPaperPhiD[3][3] = {{10, 16, 20}, {8, 12, 15}, {5, 6, 8}};
// Fig. 8's cases: (A, V) = (60, 0.2), (45, 0.1), (30, 0.02).
inline constexpr double kFigure8Cases[3][2] = {{60.0, 0.2}, {45.0, 0.1}, {30.0, 0.02}};

}  // namespace furrow
