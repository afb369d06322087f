// Properties of whole runs: determinism, thread-count invariance, invariance under a
// reordering of the input, and dissipation that never creates energy.
#include "engine/simulation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include "engine/model.h"

#ifdef _OPENMP
#include <omp.h>
#endif

#include "engine/bed.h"
#include "tests/engine/engine_test_util.h"

namespace furrow {
namespace {

struct ForceSeries {
  std::vector<double> drag, lift;
  uint64_t final_hash = 0;
};

// Bed, plate inserted and relaxed, then `steps` steps of plow.
ForceSeries PlowRun(const Scene& scene, const PreparedBed& bed, int steps) {
  Simulation sim(CompileModel(scene), bed.grains);
  sim.InsertPlate(bed.free_surface);
  for (int step = 0; step < scene.plate.relax_steps; ++step) sim.Step();
  sim.StartPlate();
  ForceSeries series;
  for (int step = 0; step < steps; ++step) {
    sim.Step();
    series.drag.push_back(sim.drag());
    series.lift.push_back(sim.lift());
  }
  EXPECT_FALSE(sim.instability());
  series.final_hash = testing::HashState(sim.state());
  return series;
}

TEST(Simulation, SameSeedGivesBitIdenticalForceSeries) {
  const Scene scene = testing::SmallBedScene();
  const ForceSeries a = PlowRun(scene, PrepareBed(CompileModel(scene)), 2000);
  const ForceSeries b = PlowRun(scene, PrepareBed(CompileModel(scene)), 2000);
  EXPECT_EQ(a.drag, b.drag);
  EXPECT_EQ(a.lift, b.lift);
  EXPECT_EQ(a.final_hash, b.final_hash);
  // Not a series of zeros: the plate is in contact.
  EXPECT_GT(*std::max_element(a.drag.begin(), a.drag.end()), 1.0);
}

#ifdef _OPENMP
TEST(Simulation, ThreadCountDoesNotChangeTheResult) {
  // ~250 grains, ~600 pairs: three blocks of the pair loop to share out, and every
  // per-grain loop split between the threads.
  Scene scene = testing::SmallBedScene();
  scene.container.width = 0.3;
  omp_set_num_threads(1);
  const PreparedBed bed1 = PrepareBed(CompileModel(scene));
  const ForceSeries one = PlowRun(scene, bed1, 500);
  omp_set_num_threads(2);
  const PreparedBed bed2 = PrepareBed(CompileModel(scene));
  const ForceSeries two = PlowRun(scene, bed2, 500);
  omp_set_num_threads(1);
  EXPECT_EQ(bed1.grains.x, bed2.grains.x);
  EXPECT_EQ(bed1.grains.y, bed2.grains.y);
  EXPECT_EQ(one.drag, two.drag);
  EXPECT_EQ(one.final_hash, two.final_hash);
}
#endif

TEST(Simulation, ReorderingTheGrainsChangesOnlyRoundOff) {
  const Scene scene = testing::SmallBedScene();
  const Snapshot bed = PrepareBed(CompileModel(scene)).grains;
  const size_t n = bed.x.size();
  // A fixed random permutation, applied to every array and to the ids together.
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  Random random(5);
  for (size_t k = n - 1; k > 0; --k) std::swap(order[k], order[random.Next() % (k + 1)]);
  Snapshot shuffled = bed;
  auto permute = [&](auto& out, const auto& in) {
    for (size_t k = 0; k < n; ++k) out[k] = in[order[k]];
  };
  permute(shuffled.id, bed.id);
  permute(shuffled.x, bed.x);
  permute(shuffled.y, bed.y);
  permute(shuffled.vx, bed.vx);
  permute(shuffled.vy, bed.vy);
  permute(shuffled.omega, bed.omega);
  permute(shuffled.radius, bed.radius);

  Simulation a(CompileModel(scene), bed), b(CompileModel(scene), shuffled);
  const int steps = 200;
  for (int step = 0; step < steps; ++step) {
    a.Step();
    b.Step();
  }
  std::map<uint32_t, size_t> index_b;
  for (size_t k = 0; k < n; ++k) index_b[b.state().grains.id[k]] = k;
  double worst = 0.0;
  const Grains& ga = a.state().grains;
  const Grains& gb = b.state().grains;
  for (size_t k = 0; k < n; ++k) {
    const size_t j = index_b.at(ga.id[k]);
    worst = std::max({worst, std::abs(ga.x[k] - gb.x[j]), std::abs(ga.y[k] - gb.y[j])});
  }
  RecordProperty("worst_position_difference", testing::Sci(worst));
  // The reordering changes only the order of each grain's force sum: 1 ulp of a
  // force per step. A settled bed is nearly static (speeds ~1e-4 m/s), so over 200 steps
  // (12 ms) such differences stay near round-off of the positions (1e-17 m); 1e-12 m
  // (2e-10 radius) leaves room for their growth through the contact network (measured
  // 1.4e-17 m), and a real dependence on the order would be far above it.
  EXPECT_LT(worst, 1e-12);
}

TEST(Simulation, DampingNeverAddsEnergy) {
  // Grains poured into the box (restitution 0.5, friction 0.46, no plate): the total
  // energy may only fall.
  Scene scene = testing::SmallBedScene();
  const Snapshot loose = LooseGrains(CompileModel(scene));
  Simulation sim(CompileModel(scene), loose);
  const auto energy = [&] {
    const Diagnostics d = sim.Diagnose();
    return d.kinetic_energy + d.potential_energy + d.elastic_energy;
  };
  const double e0 = energy();
  double previous = e0, worst_rise = 0.0;
  const int steps = 8000;  // 0.5 s: the pour lands and most of it comes to rest
  for (int step = 0; step < steps; ++step) {
    sim.Step();
    const double e = energy();
    worst_rise = std::max(worst_rise, e - previous);
    previous = e;
  }
  ASSERT_FALSE(sim.instability());
  const double lost = e0 - previous;
  EXPECT_GT(lost, 0.0);
  RecordProperty("worst_rise_over_lost", testing::Sci(worst_rise / lost));
  // Step to step, Verlet's energy need not be exactly monotone: an undamped tangential
  // spring stores and returns energy with an O((omega dt)^2) error. Measured: the
  // largest rise is round-off, 1e-15 of what the run dissipated; 1e-6 allows for the
  // springs' share while a dashpot or a Coulomb slip that added energy would rise by a
  // finite fraction of a collision's energy (~1e-3 of the total lost, per impact).
  EXPECT_LT(worst_rise, 1e-6 * lost);
}

}  // namespace
}  // namespace furrow
