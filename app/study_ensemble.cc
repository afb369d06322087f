#include "app/study_ensemble.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "app/summary_json.h"

namespace furrow {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

constexpr EnsembleQuantityInfo kQuantities[kEnsembleQuantities] = {
    {"drag", "N/m", "N_per_m",
     "horizontal force on the plate per m of cylinder length, opposing its motion, positive "
     "when the grains resist"},
    {"lift", "N/m", "N_per_m", "vertical force on the plate per m of cylinder length, positive up"},
    {"pile_height", "m", "m", "height h of the pile ahead of the plate above the free surface"},
    {"repose", "degrees", "deg", "angle of repose alpha_r of the pile's free slope"},
    {"theta", "degrees", "deg", "angle theta of the shear band from the horizontal"},
    {"wedge_mass", "kg/m", "kg_per_m", "mass of the wedge of grains pushed by the plate, per m"},
};

}  // namespace

const EnsembleQuantityInfo& QuantityInfo(int quantity) { return kQuantities[quantity]; }

BinStats MeanAndStandardError(const std::vector<double>& values) {
  BinStats stats;
  double sum = 0.0;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    sum += v;
    ++stats.n;
  }
  if (stats.n == 0) return stats;
  stats.mean = sum / static_cast<double>(stats.n);
  if (stats.n == 1) return stats;
  // Two passes: the squared deviations from the mean, not sum(v^2) - n mean^2, which cancels.
  double squares = 0.0;
  for (double v : values) {
    if (std::isfinite(v)) squares += (v - stats.mean) * (v - stats.mean);
  }
  const double n = static_cast<double>(stats.n);
  stats.se = std::sqrt(squares / (n - 1.0)) / std::sqrt(n);
  return stats;
}

int TravelBin(double x, double travel, int bins) {
  if (!(travel > 0.0) || !std::isfinite(travel)) {
    throw std::invalid_argument("travel bins: travel must be > 0 m");
  }
  if (bins < 1) throw std::invalid_argument("travel bins: need at least one bin");
  if (!(x >= 0.0 && x <= travel)) return -1;
  // As ComputeTravelWindows (app/summary_json.cc): floor, then guard against rounding.
  const double width = travel / bins;
  int k = static_cast<int>(std::floor(x / width));
  if (k >= bins) k = bins - 1;
  while (k > 0 && x < k * width) --k;
  while (k + 1 < bins && x >= (k + 1) * width) ++k;
  return k;
}

std::array<std::vector<double>, kEnsembleQuantities> RunBinMeans(const EnsembleRun& run,
                                                                 double travel, int bins) {
  std::array<std::vector<double>, kEnsembleQuantities> means;
  for (auto& m : means) m.assign(static_cast<size_t>(bins), kNaN);
  // Forces: the travel windows of summary.json, with `bins` windows.
  const TravelAverages forces = ComputeTravelWindows(run.rows, travel, bins, 0.0);
  for (int k = 0; k < bins; ++k) {
    means[kDrag][k] = forces.windows[k].mean_drag;
    means[kLift][k] = forces.windows[k].mean_lift;
  }
  // Snapshot measures: each quantity averaged over the snapshots of the bin that have it.
  constexpr int kFirstSnapshotQuantity = kPileHeight;
  std::array<std::vector<double>, kEnsembleQuantities> sums, counts;
  for (int q = kFirstSnapshotQuantity; q < kEnsembleQuantities; ++q) {
    sums[q].assign(static_cast<size_t>(bins), 0.0);
    counts[q].assign(static_cast<size_t>(bins), 0.0);
  }
  for (const SnapshotMeasures& s : run.snapshots) {
    // The last snapshot is taken when the travel is done, up to a step past it: it belongs to
    // the last bin (every snapshot of a run lies within its travel).
    const int k = TravelBin(std::min(s.x, travel), travel, bins);
    if (k < 0) continue;
    const double values[kEnsembleQuantities] = {kNaN,     kNaN,    s.pile_height,
                                                s.repose, s.theta, s.wedge_mass};
    for (int q = kFirstSnapshotQuantity; q < kEnsembleQuantities; ++q) {
      if (!std::isfinite(values[q])) continue;
      sums[q][k] += values[q];
      counts[q][k] += 1.0;
    }
  }
  for (int q = kFirstSnapshotQuantity; q < kEnsembleQuantities; ++q) {
    for (int k = 0; k < bins; ++k) {
      if (counts[q][k] > 0.0) means[q][k] = sums[q][k] / counts[q][k];
    }
  }
  return means;
}

BinnedEnsemble ComputeBinnedEnsemble(const std::vector<EnsembleRun>& runs, double travel,
                                     int bins) {
  BinnedEnsemble out;
  const double width = travel / bins;
  for (int k = 0; k < bins; ++k) {
    out.x_begin.push_back(k * width);
    out.x_end.push_back(k + 1 == bins ? travel : (k + 1) * width);
  }
  // per_run[r][q][k]
  std::vector<std::array<std::vector<double>, kEnsembleQuantities>> per_run;
  per_run.reserve(runs.size());
  for (const EnsembleRun& run : runs) per_run.push_back(RunBinMeans(run, travel, bins));
  std::vector<double> values(runs.size());
  for (int q = 0; q < kEnsembleQuantities; ++q) {
    out.stats[q].resize(static_cast<size_t>(bins));
    for (int k = 0; k < bins; ++k) {
      for (size_t r = 0; r < runs.size(); ++r) values[r] = per_run[r][q][k];
      out.stats[q][k] = MeanAndStandardError(values);
    }
  }
  return out;
}

int CurveBins(double travel, double bin_width) {
  const double bins = std::round(travel / bin_width);
  return bins < 1.0 ? 1 : static_cast<int>(std::min(bins, 1e6));
}

}  // namespace furrow
