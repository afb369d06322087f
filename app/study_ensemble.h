// The ensemble of one study case: over bins of the plate's travel, the mean and the standard
// error over seeds of what each run measured. Each run is reduced first (its mean over the
// force-log rows, or the analysed snapshots, that fall in the bin), then the runs: mean =
// sum / n and SE = sd / sqrt(n), sd the sample standard deviation (divisor n - 1), over the n
// runs that have a value in the bin (n = 1: SE is NaN; n = 0: both are NaN). The runs are
// summed in the order given, the study's canonical seed order, so the numbers never depend
// on which process or machine ran what.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "app/force_log.h"

namespace furrow {

enum EnsembleQuantity { kDrag, kLift, kPileHeight, kRepose, kTheta, kWedgeMass };
inline constexpr int kEnsembleQuantities = 6;

struct EnsembleQuantityInfo {
  const char* name;         // dataset and column stem: "drag", "pile_height"
  const char* units;        // "N/m", "m", "degrees", "kg/m"
  const char* unit_suffix;  // for CSV columns: "N_per_m", "m", "deg", "kg_per_m"
  const char* description;
};
const EnsembleQuantityInfo& QuantityInfo(int quantity);

// What the analysis measured on one snapshot of a run (summary.json extra.analysis.snapshots);
// NaN where it measured nothing.
struct SnapshotMeasures {
  double x = 0.0;                                                 // m of travel
  double pile_height = std::numeric_limits<double>::quiet_NaN();  // m
  double repose = std::numeric_limits<double>::quiet_NaN();       // degrees, alpha_r
  double theta = std::numeric_limits<double>::quiet_NaN();        // degrees, shear band
  double wedge_mass = std::numeric_limits<double>::quiet_NaN();   // kg/m
};

// One complete run as the ensemble sees it.
struct EnsembleRun {
  std::vector<ForceLogRow> rows;            // the force log
  std::vector<SnapshotMeasures> snapshots;  // the analysed snapshots, in travel order
};

struct BinStats {
  double mean = std::numeric_limits<double>::quiet_NaN();
  double se = std::numeric_limits<double>::quiet_NaN();  // standard error of the mean
  int64_t n = 0;                                         // runs with a value
};

// [0, travel] cut into `bins` equal bins: bin k holds k w <= x < (k + 1) w with w = travel /
// bins, the last one x = travel too; the rule of summary.json's travel windows.
struct BinnedEnsemble {
  std::vector<double> x_begin;                                   // m
  std::vector<double> x_end;                                     // m
  std::array<std::vector<BinStats>, kEnsembleQuantities> stats;  // [quantity][bin]
};

// Mean and standard error of the finite values (NaN ones are skipped).
BinStats MeanAndStandardError(const std::vector<double>& values);

// The bin of x, or -1 outside [0, travel]. Throws std::invalid_argument if travel <= 0 or
// bins < 1.
int TravelBin(double x, double travel, int bins);

// One run's mean of each quantity in each bin, [quantity][bin]; NaN where it has no value.
// Forces from the rows of the moving plate (time >= 0) within the travel, as summary.json
// averages them; snapshot measures with a snapshot a step past the travel (the last one) in
// the last bin.
std::array<std::vector<double>, kEnsembleQuantities> RunBinMeans(const EnsembleRun& run,
                                                                 double travel, int bins);

BinnedEnsemble ComputeBinnedEnsemble(const std::vector<EnsembleRun>& runs, double travel, int bins);

// The bins of the ensemble's curves: travel / bin_width rounded, at least one.
int CurveBins(double travel, double bin_width);

}  // namespace furrow
