// The coarse-grained fields of a real settled bed from the engine (not a synthetic one),
// as a run sees it: prepared, stored in the bed cache, read back and started from with no
// re-seat. Pressure close to the weight of the grains above, and an inertial number far
// below the dense-flow threshold (paper Fig. 8: I > 1e-3 is dense flow), both from one
// snapshot and over a time window (velocities from displacements).
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <vector>

#include "app/bed_cache.h"
#include "engine/analysis/coarse_grain.h"
#include "engine/bed.h"
#include "engine/model.h"
#include "engine/simulation.h"

namespace furrow {
namespace {

// I in the bulk: away from the walls (10 cm) and from the floor and surface (3 cm, three
// kernel widths), sorted.
std::vector<double> BulkInertialNumbers(const CoarseFields& f, double surface) {
  std::vector<double> inertial;
  for (int j = 0; j < f.grid.ny; ++j) {
    for (int i = 0; i < f.grid.nx; ++i) {
      const double x = f.grid.CellX(i), y = f.grid.CellY(j);
      const double value = f.inertial_number[f.grid.Index(i, j)];
      if (x > 0.1 && x < 0.5 && y > 0.03 && y < surface - 0.03 && std::isfinite(value)) {
        inertial.push_back(value);
      }
    }
  }
  std::sort(inertial.begin(), inertial.end());
  return inertial;
}

TEST(SettledBed, ABedFromTheCacheIsAtRestWithThePressureOfTheWeightAbove) {
  omp_set_num_threads(1);  // barriers on a loaded 2-core machine would dominate
  Scene scene;             // the paper's bed
  scene.time.dt = 6.2e-5;
  const Model model = CompileModel(scene);
  const PreparedBed prepared = PrepareBed(model);
  ASSERT_TRUE(prepared.settled) << prepared.note;
  const std::string dir = ::testing::TempDir() + "/furrow_settled_bed_cache";
  std::filesystem::remove_all(dir);
  const std::string key = BedCacheKey(scene);
  std::ostringstream warnings;
  ASSERT_TRUE(SaveCachedBed(dir, key, prepared, BedCacheCanonicalText(scene), warnings))
      << warnings.str();
  const std::optional<PreparedBed> bed = LoadCachedBed(dir, key, warnings);
  ASSERT_TRUE(bed.has_value()) << warnings.str();
  ASSERT_FALSE(bed->history.empty());
  EXPECT_EQ(bed->history.size(), prepared.history.size());

  // Started from as a run does: no re-seat.
  Simulation sim(model, bed->grains, bed->history);
  std::vector<Snapshot> window;
  // One grain diameter of travel at the paper's V = 0.1 m/s: 0.1 s, five samples.
  const int every = int(std::lround(0.025 / model.dt));
  for (int k = 0; k < 5; ++k) {
    if (k > 0) sim.Advance(every);
    window.push_back(sim.TakeSnapshot(true));
    window.back().free_surface = bed->free_surface;
    window.back().time = sim.state().time;  // a snapshot's own clock starts with the plate
  }
  CoarseGrainer grainer;
  const CoarseFields f = grainer.Compute(window.front());
  std::vector<const Snapshot*> pointers;
  for (const Snapshot& s : window) pointers.push_back(&s);
  const CoarseFields averaged = grainer.ComputeAverage(pointers);
  // The cache leaves the packing fraction to its reader (as ObtainBed does).
  const double phi =
      BulkPackingFraction(bed->grains, model.width, model.grains.mean_radius, bed->free_surface);
  EXPECT_NEAR(phi, prepared.packing_fraction, 1e-12);
  const double rho_bulk = phi * scene.grains.density;

  // P = rho* g z holds for a bed whose horizontal stress equals the vertical one; a
  // settled frictional bed has sigma_xx = K sigma_yy with K below 1 (about 0.75 here), so
  // P = (1 + K)/2 rho* g z sits some 10 % low: 15 % is the bound.
  for (double depth : {0.03, 0.06, 0.10, 0.15}) {
    double sum = 0.0;
    int cells = 0;
    const int j = int((bed->free_surface - depth - f.grid.y0) / f.grid.cell);
    for (int i = 0; i < f.grid.nx; ++i) {
      const double x = f.grid.CellX(i);
      if (x < 0.1 || x > 0.5 || !std::isfinite(f.pressure[f.grid.Index(i, j)])) continue;
      sum += f.pressure[f.grid.Index(i, j)];
      ++cells;
    }
    ASSERT_GT(cells, 50) << depth;
    const double ratio = sum / cells / (rho_bulk * 9.81 * depth);
    SCOPED_TRACE(depth);
    EXPECT_NEAR(ratio, 1.0, 0.15);
  }
  // Every bulk cell, not a median: the bed at rest is quasi-static everywhere, at an
  // instant and over the window.
  for (const CoarseFields* fields : {&f, &averaged}) {
    const std::vector<double> inertial = BulkInertialNumbers(*fields, bed->free_surface);
    ASSERT_GT(inertial.size(), 1000u);
    EXPECT_LT(inertial.back(), 1e-5) << fields->snapshots << " snapshot(s)";
    ::testing::Test::RecordProperty(fields->snapshots > 1 ? "largest_I_window" : "largest_I",
                                    std::to_string(inertial.back()));
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace furrow
