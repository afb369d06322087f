// The coarse-grained fields of a real settled bed from the engine (not a synthetic one):
// pressure close to the weight of the grains above, and an inertial number far below the
// dense-flow threshold (paper Fig. 8: I > 1e-3 is dense flow).
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/analysis/coarse_grain.h"
#include "engine/bed.h"
#include "engine/model.h"
#include "engine/simulation.h"

namespace furrow {
namespace {

TEST(SettledBed, PressureIsTheWeightAboveAndTheBedIsQuasiStatic) {
  omp_set_num_threads(1);  // barriers on a loaded 2-core machine would dominate
  Scene scene;             // the paper's bed
  scene.time.dt = 6.2e-5;
  const PreparedBed bed = PrepareBed(CompileModel(scene));
  ASSERT_TRUE(bed.settled) << bed.note;
  Simulation sim(CompileModel(scene), bed.grains);
  ReseatBed(sim);  // as a run does before the plate goes in
  Snapshot s = sim.TakeSnapshot(true);
  s.free_surface = bed.free_surface;
  const CoarseFields f = CoarseGrainer().Compute(s);
  const double rho_bulk = bed.packing_fraction * scene.grains.density;

  // P = rho* g z holds for a bed whose horizontal stress equals the vertical one; a
  // settled frictional bed has sigma_xx = K sigma_yy with K below 1 (about 0.75 here), so
  // P = (1 + K)/2 rho* g z sits some 10 % low: 15 % is the bound. Away from the
  // walls (10 cm) and from the floor and surface (3 cm, three kernel widths).
  std::vector<double> inertial;
  for (double depth : {0.03, 0.06, 0.10, 0.15}) {
    double sum = 0.0;
    int cells = 0;
    const int j = int((bed.free_surface - depth - f.grid.y0) / f.grid.cell);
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
  for (int j = 0; j < f.grid.ny; ++j) {
    for (int i = 0; i < f.grid.nx; ++i) {
      const double x = f.grid.CellX(i), y = f.grid.CellY(j);
      const double value = f.inertial_number[f.grid.Index(i, j)];
      if (x > 0.1 && x < 0.5 && y > 0.03 && y < bed.free_surface - 0.03 && std::isfinite(value)) {
        inertial.push_back(value);
      }
    }
  }
  ASSERT_GT(inertial.size(), 1000u);
  std::sort(inertial.begin(), inertial.end());
  // Every bulk cell, not a median: the bed at rest is quasi-static everywhere.
  EXPECT_LT(inertial.back(), 1e-5);
}

}  // namespace
}  // namespace furrow
