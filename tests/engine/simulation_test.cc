// Properties of whole runs: determinism, thread-count invariance, invariance under a
// reordering of the input, and dissipation that never creates energy.
#include "engine/simulation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "engine/dissipation_chunks.h"
#include "engine/model.h"

#ifdef _OPENMP
#include <omp.h>
#endif

#include "engine/bed.h"
#include "engine/pipeline.h"
#include "tests/engine/engine_test_util.h"

namespace furrow {
namespace {

// Disks on a lattice, `columns` by `rows` and `pitch` apart, of radius r, each as `place`
// moves and sets it, in a box that just holds the columns, with 0.1 m of room above the rows.
struct Lattice {
  Scene scene;
  std::vector<testing::Disk> disks;
};
template <typename Place>
Lattice MakeLattice(int columns, int rows, double pitch, double r, const Place& place) {
  Lattice lattice;
  lattice.scene.container.width = columns * pitch;
  lattice.scene.container.height = rows * pitch + 0.1;
  for (int c = 0; c < columns; ++c) {
    for (int row = 0; row < rows; ++row) {
      testing::Disk disk{(c + 0.5) * pitch, (row + 0.5) * pitch, r};
      place(c, row, disk);
      lattice.disks.push_back(disk);
    }
  }
  return lattice;
}

TEST(Simulation, SameSeedGivesBitIdenticalForceSeries) {
  const Scene scene = testing::SmallBedScene();
  const Model model = CompileModel(scene);
  const testing::PlowRecord a = testing::RunPlow(model, PrepareBed(model), 2000);
  const testing::PlowRecord b = testing::RunPlow(model, PrepareBed(model), 2000);
  ASSERT_EQ(a.outcome.status, RunStatus::kComplete) << a.outcome.message;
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
  const Model model = CompileModel(scene);
  omp_set_num_threads(1);
  const PreparedBed bed1 = PrepareBed(model);
  const testing::PlowRecord one = testing::RunPlow(model, bed1, 500);
  omp_set_num_threads(2);
  const PreparedBed bed2 = PrepareBed(model);
  const testing::PlowRecord two = testing::RunPlow(model, bed2, 500);
  // Three threads on two cores: each step's cut of the grains and of the pair blocks
  // follows the threads' times (engine/work_split.h), which swing as they take turns.
  omp_set_num_threads(3);
  const testing::PlowRecord three = testing::RunPlow(model, bed2, 500);
  omp_set_num_threads(1);
  EXPECT_EQ(bed1.grains.x, bed2.grains.x);
  EXPECT_EQ(bed1.grains.y, bed2.grains.y);
  EXPECT_EQ(one.drag, two.drag);
  EXPECT_EQ(one.final_hash, two.final_hash);
  EXPECT_EQ(one.drag, three.drag);
  EXPECT_EQ(one.final_hash, three.final_hash);
}
#endif

#ifdef _OPENMP
// A caller may step several simulations at once, one a thread of its own parallel region:
// each then runs alone (its rebuilds included), with the numbers it has when stepped by
// itself. (Its rebuilds shared their work with the caller's team, and crashed.)
TEST(Simulation, SimulationsSteppedSideBySideInTheCallersThreadsRunAlone) {
  Scene scene = testing::SmallBedScene();
  const Model model = CompileModel(scene);
  omp_set_num_threads(1);
  const PreparedBed bed = PrepareBed(model);
  std::vector<std::unique_ptr<Simulation>> sims;
  for (int k = 0; k < 3; ++k) {
    sims.push_back(std::make_unique<Simulation>(model, bed.grains, bed.history));
    sims.back()->InsertPlate(bed.free_surface);
    sims.back()->StartPlate();
  }
  sims[0]->Advance(400);  // by itself
#pragma omp parallel num_threads(2)
  sims[size_t(1 + omp_get_thread_num())]->Advance(400);
  ASSERT_GT(sims[0]->state().rebuilds, 3);
  for (int k = 1; k < 3; ++k) {
    ASSERT_FALSE(sims[size_t(k)]->instability());
    EXPECT_EQ(sims[size_t(k)]->state().rebuilds, sims[0]->state().rebuilds);
    EXPECT_EQ(sims[size_t(k)]->state().grains.x, sims[0]->state().grains.x);
    EXPECT_EQ(sims[size_t(k)]->drag(), sims[0]->drag());
  }
}
#endif

#ifdef _OPENMP
// A wide bed of 2,400 disks in column order, so that each grain's contacts are near it in
// the list: one thread takes its steps in groups of pair blocks with its pair forces in a
// ring (engine/simulation.cc), two threads in groups too (each its own blocks, the grains
// whose pairs all lie in them finished as they go), and one thread a step at a time takes
// neither the ring nor the next drift early. All the same to the last bit.
TEST(Simulation, StepsInGroupsWithARingOfForcesGiveTheSameNumbers) {
  Scene scene;
  scene.grains.polydispersity = 0.2;
  const double r = 0.005;
  const int columns = 80, rows = 30;
  scene.container.width = columns * 2.0 * r;
  scene.container.height = 0.5;
  scene.time.dt = 6.2e-5;
  std::vector<testing::Disk> disks;
  uint32_t seed = 12345;
  auto uniform = [&seed] {  // the same numbers on every machine
    seed = seed * 1664525u + 1013904223u;
    return double(seed >> 8) / double(1u << 24);
  };
  for (int c = 0; c < columns; ++c) {
    for (int row = 0; row < rows; ++row) {
      // Radii up to 4 % above the lattice's: the grains start pressed together.
      const double radius = r * (0.9 + 0.14 * uniform());
      disks.push_back({(c + 0.5) * 2.0 * r, (row + 0.5) * 2.0 * r, radius, 0.05 * (uniform() - 0.5),
                       0.05 * (uniform() - 0.5), 0.0});
    }
  }
  const Model model = CompileModel(scene);
  const Snapshot start = testing::MakeDisks(disks);
  omp_set_num_threads(1);
  Simulation grouped(model, start);
  grouped.Advance(300);
  ASSERT_FALSE(grouped.instability());
  const State& g = grouped.state();
  // The ring was used, and is shorter than the list.
  EXPECT_GT(g.force_ring.fx.size(), 0u);
  EXPECT_LT(g.force_ring.fx.size(), g.pairs.size());
  Simulation one_by_one(model, start);
  for (int k = 0; k < 300; ++k) one_by_one.Advance(1);
  omp_set_num_threads(2);
  Simulation plain(model, start);
  plain.Advance(300);
  // A state given back whole (as from a checkpoint) with a wrong group index: the
  // simulation derives it again (with no j above each block, a thread would finish grains
  // whose pairs another thread has still to compute).
  Simulation restored(model, start);
  restored.Advance(150);
  State halfway = restored.state();
  halfway.pairs.force_span = 0;
  std::fill(halfway.pairs.max_j_before.begin(), halfway.pairs.max_j_before.end(), -1);
  restored.RestoreState(halfway);
  restored.Advance(150);
  omp_set_num_threads(1);
  EXPECT_EQ(one_by_one.state().force_ring.fx.size(), 0u);
  for (const Simulation* other : {&one_by_one, &plain, &restored}) {
    EXPECT_EQ(g.grains.x, other->state().grains.x);
    EXPECT_EQ(g.grains.vy, other->state().grains.vy);
    EXPECT_EQ(g.grains.omega, other->state().grains.omega);
    EXPECT_EQ(g.pairs.fx, other->state().pairs.fx);
    EXPECT_EQ(testing::HashState(g), testing::HashState(other->state()));
  }
  // Not a bed at rest: the grains moved and pressed on each other.
  EXPECT_NE(g.grains.x, start.x);
  EXPECT_GT(*std::max_element(g.pairs.fx.begin(), g.pairs.fx.end()), 0.1);
}
#endif

#ifdef _OPENMP
// 3,000 grains far apart, the lowest row on the floor: no pairs, so a step finishes all its
// grains at once, in windows of GrainForceWindow::kGrains (engine/state.h) where their
// forces stay; a step at a time keeps them in Grains' own arrays. The same numbers, on one
// thread and on two.
TEST(Simulation, ForcesKeptInWindowsGiveTheNumbersOfGrainsOwnArrays) {
  const double r = 0.004;
  const Lattice lattice = MakeLattice(100, 30, 3.0 * r, r, [r](int c, int row, testing::Disk& d) {
    // The lowest row pressed 1 % into the floor: the walls' forces go to the windows too.
    if (row == 0) d.y = 0.99 * r;
    d.vx = 0.01 * (c % 7 - 3);
    d.omega = 0.1 * (row % 5);
  });
  const Model model = CompileModel(lattice.scene);
  const Snapshot start = testing::MakeDisks(lattice.disks);
  ASSERT_GT(int64_t(start.x.size()), 2 * GrainForceWindow::kGrains);
  omp_set_num_threads(1);
  Simulation windows(model, start);
  windows.Advance(200);
  EXPECT_EQ(windows.state().pairs.size(), 0u);
  Simulation own(model, start);
  for (int k = 0; k < 200; ++k) own.Advance(1);
  omp_set_num_threads(2);
  Simulation two(model, start);
  two.Advance(200);
  omp_set_num_threads(1);
  for (const Simulation* other : {&own, &two}) {
    EXPECT_EQ(windows.state().grains.x, other->state().grains.x);
    EXPECT_EQ(windows.state().grains.vy, other->state().grains.vy);
    EXPECT_EQ(windows.state().grains.omega, other->state().grains.omega);
    EXPECT_EQ(windows.state().grains.fy, other->state().grains.fy);
  }
  // The floor pushed the lowest row up, and gravity pulled the others down.
  EXPECT_GT(windows.state().grains.vy[0], 0.0);
  EXPECT_LT(windows.state().grains.vy[1], -0.5 * 9.81 * 200 * model.dt);
}
#endif

#ifdef _OPENMP
// On several threads each sums the chunks of a step's dissipation that are wholly its own
// (engine/dissipation_chunks.h), the serial end the rest: the ledger is the same to the bit
// on one, two and three threads (three on two cores: the cuts swing from step to step).
TEST(Simulation, TheLedgerIsTheSameOnOneThreadAndOnSeveral) {
  // A pressed lattice (1 % overlaps) shaken: some 7,000 pairs in contact, 28 pair blocks (three
  // chunks), and 120 grains on the floor (eight chunks of wall contacts).
  const double r = 0.004, pitch = 1.98 * r;
  const Lattice lattice = MakeLattice(120, 30, pitch, r, [pitch](int c, int row, testing::Disk& d) {
    d.y -= 0.005 * pitch;
    d.vx = 0.02 * ((c * 7 + row * 3) % 11 - 5);
    d.vy = 0.01 * ((c + row) % 5 - 2);
  });
  const Model model = CompileModel(lattice.scene);
  const Snapshot start = testing::MakeDisks(lattice.disks);
  EnergyLedger ledger[3];
  for (int threads = 1; threads <= 3; ++threads) {
    omp_set_num_threads(threads);
    Simulation sim(model, start);
    sim.Advance(150);
    ledger[threads - 1] = sim.state().energy;
    if (threads == 1) {
      ASSERT_GE(PairBlockCount(sim.state()), 3 * kBlockChunk);
      ASSERT_GE(int64_t(sim.state().walls.grain.size()), 4 * kWallChunk);
    }
  }
  omp_set_num_threads(1);
  EXPECT_GT(ledger[0].normal_damping, 0.0);
  EXPECT_GT(ledger[0].tangential_damping + ledger[0].sliding, 0.0);
  for (int t = 1; t < 3; ++t) {
    EXPECT_EQ(ledger[0].normal_damping, ledger[t].normal_damping) << t + 1 << " threads";
    EXPECT_EQ(ledger[0].tangential_damping, ledger[t].tangential_damping) << t + 1 << " threads";
    EXPECT_EQ(ledger[0].sliding, ledger[t].sliding) << t + 1 << " threads";
  }
}
#endif

// A list that grows between rebuilds gets an eighth more room when it outgrows its arrays,
// not std::vector's double (a million grains' arrays had reached 510 bytes a grain, against
// 443, after a dozen rebuilds; resize on the pairs' force slots did it again).
TEST(Simulation, PairArraysKeepNoMoreThanAnEighthToSpareAsTheListGrows) {
  // Apart at first: the pairs grow as the grains fall onto each other.
  const double r = 0.004, pitch = 2.6 * r;
  const Lattice lattice = MakeLattice(60, 20, pitch, r, [pitch](int, int row, testing::Disk& d) {
    d.x += 0.1 * (row % 2) * pitch;
  });
  const Model model = CompileModel(lattice.scene);
  Simulation sim(model, testing::MakeDisks(lattice.disks));
  const size_t first = sim.state().pairs.size();
  const int64_t rebuilds = sim.state().rebuilds;
  sim.Advance(3000);
  const PairList& pairs = sim.state().pairs;
  ASSERT_GT(pairs.size(), first + first / 2) << "the list should have grown";
  ASSERT_GT(sim.state().rebuilds, rebuilds + 5);
  const size_t room = pairs.size() + pairs.size() / 8 + 64;
  EXPECT_LE(pairs.i.capacity(), room);
  EXPECT_LE(pairs.j.capacity(), room);
  EXPECT_LE(pairs.xi.capacity(), room);
  EXPECT_LE(pairs.damping.capacity(), room);
  EXPECT_LE(pairs.j_pair.capacity(), room);
  EXPECT_LE(pairs.fx.capacity(), room);
  EXPECT_LE(pairs.fy.capacity(), room);
  EXPECT_LE(pairs.fs.capacity(), room);
}

// Inside an Advance the grains move in State::kinematics; Grains gets their motion back
// at its end (and at rebuilds and watchdog looks), and what a caller writes into Grains
// between two Advances is what the next one moves.
TEST(Simulation, GrainsHoldTheMotionBetweenAdvancesAndTheNextStartsFromThem) {
  Scene scene = testing::SmallBedScene();
  const Model model = CompileModel(scene);
  const PreparedBed bed = PrepareBed(model);
  for (int threads : {1, 2}) {
#ifdef _OPENMP
    omp_set_num_threads(threads);
#endif
    Simulation sim(model, bed.grains, bed.history);
    sim.StartPlate();
    sim.Advance(37);  // not a whole number of watchdog intervals (16)
    ASSERT_FALSE(sim.instability());
    const State& s = sim.state();
    ASSERT_GT(s.rebuilds, 1);
    for (size_t k = 0; k < s.grains.size(); ++k) {
      const GrainKinematics& q = s.kinematics[k];
      ASSERT_EQ(s.grains.x[k], q.x) << k;
      ASSERT_EQ(s.grains.y[k], q.y) << k;
      ASSERT_EQ(s.grains.vx[k], q.vx) << k;
      ASSERT_EQ(s.grains.vy[k], q.vy) << k;
      ASSERT_EQ(s.grains.omega[k], q.omega) << k;
    }
  }
#ifdef _OPENMP
  omp_set_num_threads(1);
#endif
  // A lone grain without gravity: one step moves it by dt v exactly, v as the caller set it.
  Simulation lone(testing::Weightless(scene), testing::MakeDisks({{0.1, 0.05, 0.005}}));
  lone.Advance(3);
  lone.mutable_state().grains.vx[0] = 0.25;
  const double x0 = lone.state().grains.x[0];
  lone.Advance(1);
  EXPECT_EQ(lone.state().grains.x[0], x0 + model.dt * 0.25);
  EXPECT_EQ(lone.state().grains.vx[0], 0.25);
}

TEST(Simulation, TheNeighbourSkinChangesNoGrainsMotion) {
  // A pair in the list that does not touch adds an exact 0 to its grains' forces, and the
  // pairs are summed in grain order whatever the list holds: a wider skin only lists more
  // of them and rebuilds less often. Bed and plow come out the same to the last bit (not the
  // state's hash: that holds the pair list itself).
  Scene thin = testing::SmallBedScene();
  thin.neighbors.skin = 0.1;
  Scene wide = thin;
  wide.neighbors.skin = 1.5;
  const Model a = CompileModel(thin), b = CompileModel(wide);
  ASSERT_NE(a.skin, b.skin);
  const PreparedBed bed_a = PrepareBed(a), bed_b = PrepareBed(b);
  EXPECT_EQ(bed_a.grains.x, bed_b.grains.x);
  EXPECT_EQ(bed_a.grains.y, bed_b.grains.y);
  EXPECT_EQ(bed_a.grains.vx, bed_b.grains.vx);
  EXPECT_EQ(bed_a.grains.vy, bed_b.grains.vy);
  EXPECT_EQ(bed_a.grains.omega, bed_b.grains.omega);
  const testing::PlowRecord one = testing::RunPlow(a, bed_a, 2000);
  const testing::PlowRecord two = testing::RunPlow(b, bed_b, 2000);
  ASSERT_EQ(one.outcome.status, RunStatus::kComplete) << one.outcome.message;
  EXPECT_EQ(one.drag, two.drag);
  EXPECT_EQ(one.lift, two.lift);  // 2,000 steps of the plate's forces, to the bit
  EXPECT_GT(*std::max_element(one.drag.begin(), one.drag.end()), 1.0);
}

TEST(Simulation, DiagnoseGivesTheWatchdogsLastLookOnlyWhileItIsTheStates) {
  const Model model = CompileModel(testing::SmallBedScene());
  Simulation sim(model, PrepareBed(model).grains);
  auto same = [](const Diagnostics& a, const Diagnostics& b) {
    return a.kinetic_energy == b.kinetic_energy && a.potential_energy == b.potential_energy &&
           a.elastic_energy == b.elastic_energy && a.contacts == b.contacts &&
           a.max_overlap_ratio == b.max_overlap_ratio;
  };
  sim.Advance(2 * kCheckInterval);  // ends on a look
  EXPECT_TRUE(same(sim.Diagnose(), Diagnose(model, sim.state())));
  sim.Advance(kCheckInterval + 3);  // the look at the last step, off the interval
  EXPECT_TRUE(same(sim.Diagnose(), Diagnose(model, sim.state())));
  // A change made through the state is seen, not the look before it.
  const double before = sim.Diagnose().kinetic_energy;
  sim.mutable_state().grains.vx[0] += 1.0;
  const Diagnostics after = sim.Diagnose();
  EXPECT_GT(after.kinetic_energy, before);
  EXPECT_TRUE(same(after, Diagnose(model, sim.state())));
}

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

// Grains re-sorted in the middle of a plow (as a large bed is, for cache locality) keep
// every contact's tangential history: the run goes on as if nothing happened, to
// round-off (the order of each grain's force sum changes).
TEST(Simulation, ReorderingGrainsMidRunKeepsEveryContactsHistory) {
  const Scene scene = testing::SmallBedScene();
  const Model model = CompileModel(scene);
  const PreparedBed bed = PrepareBed(model);
  Pipeline pipeline(model, [&bed](const Model&, const SettleProgress&) { return bed; });
  ASSERT_EQ(pipeline.Run(Phase::kRelax).status, RunStatus::kComplete);
  Simulation a = pipeline.simulation();
  a.StartPlate();
  for (int step = 0; step < 300; ++step) a.Step();
  Simulation b = a, forgetful = a;
  // Row by row of one grain diameter, left to right: the order a cell sort gives.
  const Grains& g = a.state().grains;
  std::vector<int32_t> order(g.size());
  std::iota(order.begin(), order.end(), 0);
  const double d = 2.0 * scene.grains.mean_radius;
  std::sort(order.begin(), order.end(), [&](int32_t i, int32_t j) {
    const int ri = int(g.y[i] / d), rj = int(g.y[j] / d);
    return ri != rj ? ri < rj : g.x[i] < g.x[j];
  });
  b.Reorder(order);
  // A control that reorders without carrying the history: the test can tell.
  forgetful.Reorder(order);
  State& f = forgetful.mutable_state();
  std::fill(f.pairs.xi.begin(), f.pairs.xi.end(), 0.0);
  std::fill(f.walls.xi.begin(), f.walls.xi.end(), 0.0);

  ASSERT_NE(b.state().grains.id, a.state().grains.id) << "the order did change";
  double worst = 0.0, worst_forgetful = 0.0, scale = 0.0;
  for (int step = 0; step < 200; ++step) {
    a.Step();
    b.Step();
    forgetful.Step();
    worst = std::max({worst, std::abs(a.drag() - b.drag()), std::abs(a.lift() - b.lift())});
    worst_forgetful = std::max(worst_forgetful, std::abs(a.drag() - forgetful.drag()));
    scale = std::max(scale, std::abs(a.drag()));
  }
  ASSERT_FALSE(a.instability());
  ASSERT_GT(scale, 1.0);  // the plate is in the bed
  RecordProperty("worst_force_difference", testing::Sci(worst / scale));
  RecordProperty("worst_force_difference_forgetting", testing::Sci(worst_forgetful / scale));
  // Round-off: a few ulp of the force per step, grown through the contacts over 200
  // steps (measured 3e-16 of the largest drag); forgetting the history moved it by 11 %.
  EXPECT_LT(worst / scale, 1e-9);
  EXPECT_GT(worst_forgetful / scale, 1e-3);
  // Every pair's history is where its two grains are.
  std::map<std::pair<uint32_t, uint32_t>, double> xi_a;
  for (size_t p = 0; p < a.state().pairs.size(); ++p) {
    const auto& s = a.state();
    xi_a[std::minmax(s.grains.id[s.pairs.i[p]], s.grains.id[s.pairs.j[p]])] = s.pairs.xi[p];
  }
  size_t compared = 0;
  for (size_t p = 0; p < b.state().pairs.size(); ++p) {
    const auto& s = b.state();
    const auto it = xi_a.find(std::minmax(s.grains.id[s.pairs.i[p]], s.grains.id[s.pairs.j[p]]));
    if (it == xi_a.end() || it->second == 0.0) continue;
    EXPECT_NEAR(s.pairs.xi[p], it->second, 1e-12 * scene.grains.mean_radius);
    ++compared;
  }
  EXPECT_GT(compared, 100u);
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
