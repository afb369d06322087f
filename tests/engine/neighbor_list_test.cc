// The neighbour lists: complete against a brute-force search, and the tangential
// history of every contact carried across rebuilds.
#include "engine/neighbor_list.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <utility>

#include "engine/bed.h"
#include "engine/model.h"
#include "engine/pair_kernel.h"
#include "engine/simulation.h"
#include "tests/engine/engine_test_util.h"

namespace furrow {
namespace {

using testing::Disk;
using testing::MakeDisks;

TEST(NeighborList, FindsEveryPairAndWallContactWithinReach) {
  Scene scene;
  scene.container.width = 0.3;
  Random random(11);
  std::vector<Disk> disks;
  for (int k = 0; k < 600; ++k) {
    const double r = random.Uniform(0.004, 0.006);
    // Overlapping freely, some below the floor or past the walls' faces.
    disks.push_back({random.Uniform(0.0, 0.3), random.Uniform(-0.002, 0.15), r});
  }
  Simulation sim(testing::Weightless(scene), MakeDisks(disks));
  const State& s = sim.state();
  const Grains& g = s.grains;
  const double skin = sim.model().skin;

  std::set<std::pair<int32_t, int32_t>> expected, found;
  for (size_t a = 0; a < g.size(); ++a) {
    for (size_t b = a + 1; b < g.size(); ++b) {
      if (std::hypot(g.x[b] - g.x[a], g.y[b] - g.y[a]) < g.radius[a] + g.radius[b] + skin) {
        expected.insert({int32_t(a), int32_t(b)});
      }
    }
  }
  for (size_t p = 0; p < s.pairs.size(); ++p) {
    ASSERT_LT(s.pairs.i[p], s.pairs.j[p]);
    if (p > 0) {
      // Sorted by (i, j): the merge walk that carries history depends on it.
      ASSERT_LT(std::make_pair(s.pairs.i[p - 1], s.pairs.j[p - 1]),
                std::make_pair(s.pairs.i[p], s.pairs.j[p]));
    }
    found.insert({s.pairs.i[p], s.pairs.j[p]});
  }
  EXPECT_EQ(found, expected);
  ASSERT_GT(expected.size(), 500u);

  // Every pair is gathered once by each of its grains: as i from a range of the list,
  // as j from the j list, in pair order.
  std::vector<int> seen(s.pairs.size(), 0);
  for (size_t k = 0; k < g.size(); ++k) {
    for (int32_t p = s.pairs.i_start[k]; p < s.pairs.i_start[k + 1]; ++p) {
      ASSERT_EQ(s.pairs.i[p], int32_t(k));
      ++seen[p];
    }
    for (int32_t e = s.pairs.j_start[k]; e < s.pairs.j_start[k + 1]; ++e) {
      const int32_t p = s.pairs.j_pair[e];
      ASSERT_EQ(s.pairs.j[p], int32_t(k));
      if (e > s.pairs.j_start[k]) {
        EXPECT_LT(s.pairs.j_pair[e - 1], p);
      }
      ++seen[p];
    }
  }
  EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int c) { return c == 2; }));

  std::set<std::pair<int32_t, int32_t>> walls_expected, walls_found;
  for (size_t k = 0; k < g.size(); ++k) {
    const double reach = g.radius[k] + skin;
    if (g.x[k] < reach) walls_expected.insert({int32_t(k), kWallLeft});
    if (0.3 - g.x[k] < reach) walls_expected.insert({int32_t(k), kWallRight});
    if (g.y[k] < reach) walls_expected.insert({int32_t(k), kWallBottom});
  }
  for (size_t c = 0; c < s.walls.grain.size(); ++c) {
    walls_found.insert({s.walls.grain[c], s.walls.wall[c]});
  }
  EXPECT_EQ(walls_found, walls_expected);
}

// The group index against its definition (engine/state.h), on a list of 2.5 blocks whose
// largest j falls in the middle of the second: each block's bound is the largest j of every
// pair before it, and the span the furthest any pair's force is needed ahead of it.
TEST(NeighborList, GroupIndexIsTheLargestJBeforeEachBlock) {
  PairList pairs;
  const int32_t n = 1000;
  for (int32_t i = 0; i + 1 < n && pairs.i.size() < size_t(2.5 * kPairBlock); ++i) {
    for (const int32_t d : {1, 3, 7}) {
      pairs.i.push_back(i);
      pairs.j.push_back(std::min(i + d, n - 1));
    }
  }
  const size_t far = kPairBlock + kPairBlock / 2;
  pairs.j[far] = n - 1;  // a j at the last grain, from a pair mid-list
  pairs.i_start.assign(size_t(n) + 1, 0);
  for (const int32_t i : pairs.i) ++pairs.i_start[size_t(i) + 1];
  for (int32_t k = 1; k <= n; ++k) pairs.i_start[size_t(k)] += pairs.i_start[size_t(k) - 1];
  IndexPairGroups(pairs);
  const size_t m = pairs.size(), blocks = (m + kPairBlock - 1) / kPairBlock;
  ASSERT_EQ(pairs.max_j_before.size(), blocks + 1);
  int64_t span = 0;
  for (size_t p = 0; p < m; ++p) {
    span = std::max(span, int64_t(pairs.i_start[size_t(pairs.j[p]) + 1]) - int64_t(p));
  }
  EXPECT_EQ(pairs.force_span, span);
  EXPECT_EQ(pairs.force_span, int64_t(m - far));  // the far pair's j is i of no pair: m - p
  for (size_t b = 0; b <= blocks; ++b) {
    int32_t largest = -1;
    for (size_t p = 0; p < std::min(m, b * kPairBlock); ++p)
      largest = std::max(largest, pairs.j[p]);
    EXPECT_EQ(pairs.max_j_before[b], largest) << "block " << b;
  }
  // Block 0 holds pairs 0-255, 3 a grain: its largest j is grain 84's i + 7 (pair 254).
  static_assert(kPairBlock == 256);
  EXPECT_EQ(pairs.max_j_before[1], 84 + 7);
  EXPECT_EQ(pairs.max_j_before[2], n - 1);
}

// A list that grows a little at every rebuild (here a skin 10 % wider each time) keeps its
// arrays within an eighth of its size and some slack: std::vector's own growth doubles them.
TEST(NeighborList, AGrowingListKeepsItsArraysNearItsSize) {
  const Model base = CompileModel(testing::SmallBedScene());
  const PreparedBed bed = PrepareBed(base);
  Simulation sim(base, bed.grains, bed.history);
  State& state = sim.mutable_state();
  Model model = base;
  const size_t first = state.pairs.size();
  for (int k = 0; k < 20; ++k) {
    model.skin *= 1.1;
    BuildNeighborLists(model, state);
  }
  const PairList& pairs = state.pairs;
  ASSERT_GT(pairs.size(), first + first / 4);  // the list grew, rebuild by rebuild
  const auto near_size = [&](size_t capacity) {
    return double(capacity) <= 1.125 * double(pairs.size()) + 64.0;
  };
  EXPECT_TRUE(near_size(pairs.i.capacity())) << pairs.i.capacity() << " for " << pairs.size();
  EXPECT_TRUE(near_size(pairs.j.capacity()));
  EXPECT_TRUE(near_size(pairs.damping.capacity()));
  EXPECT_TRUE(near_size(pairs.xi.capacity()));
  EXPECT_TRUE(near_size(pairs.j_pair.capacity()));
  size_t pieces = 0;
  for (const ListPiece& piece : state.list_build.pieces) pieces += piece.i.capacity();
  EXPECT_LE(double(pieces),
            1.125 * double(pairs.size()) + 64.0 * double(state.list_build.pieces.size()));
}

TEST(NeighborList, ContactsFromBeyondTheSkinAreFoundInTime) {
  // Two disks 5 cm apart (28 skins) closing at 2 m/s, and a vertical plate driven at
  // 0.1 m/s into a disk 12 cm ahead: the lists must be rebuilt before either contact
  // starts, or the overlap would jump far past a step's worth (v dt) before any force.
  Scene scene;
  scene.container.width = 0.6;
  scene.grains.polydispersity = 0.0;
  scene.time.dt = 2e-5;
  scene.plate.angle = std::numbers::pi / 2.0;
  scene.plate.rear_gap = 0.12;
  scene.plate.depth = 0.048;  // lowest point 2 mm above the floor for a surface at 5 cm
  scene.plate.height_above_surface = 0.02;
  const double r = 0.005;
  Simulation sim(
      testing::Weightless(scene),
      MakeDisks({{0.3, 0.25, r, 1.0, 0.0, 0.0}, {0.35, 0.25, r, -1.0, 0.0, 0.0}, {0.25, r, r}}));
  sim.InsertPlate(0.05);
  sim.StartPlate();
  const Grains& g = sim.state().grains;
  double worst_ratio = 0.0;
  auto step = [&] {
    sim.Step();
    worst_ratio = std::max(worst_ratio, sim.Diagnose().max_overlap_ratio);
  };
  // The pair bounces: each disk ends up moving away from the other.
  for (int k = 0; k < 10000 && !(g.vx[0] < 0.0 && g.vx[1] > 0.0); ++k) step();
  EXPECT_LT(g.vx[0], 0.0);
  EXPECT_GT(g.vx[1], 0.0);
  // The plate reaches the lone disk and pushes it.
  for (int k = 0; k < 80000 && g.vx[2] < 0.05; ++k) step();
  EXPECT_GT(g.vx[2], 0.05);
  ASSERT_FALSE(sim.instability()) << sim.instability()->Message();
  // Impact overlaps: 2 m/s closing, m_eff = m/2 => v sqrt(m_eff / K_n) = 2 mm = 0.4 r
  // undamped, 0.3 r with e = 0.5 (measured 0.295); the plate's 0.1 m/s at 10 K_n =>
  // 0.1 * sqrt(m / 1e6) = 45 um. A contact found late would start at an overlap of up
  // to a skin (0.35 r) and peak well above 0.45.
  EXPECT_LT(worst_ratio, 0.45);
  RecordProperty("worst_overlap_ratio", testing::Sci(worst_ratio));
  EXPECT_GT(sim.state().rebuilds, 2);
}

// A three-disk pyramid on the floor (the top disk wedges the bottom two apart; floor
// and pair friction hold them) and a lone disk given 5 mm/s along the floor: too slow
// to break the static friction (the spring's amplitude v0 / omega_t, omega_t =
// sqrt(3 K_s / m), stays below mu m g / K_s), so it rings on its stretched spring.
struct StickingScene {
  Scene scene;
  Snapshot disks;
};

StickingScene MakeStickingScene() {
  StickingScene s;
  s.scene.container.width = 0.5;
  s.scene.grains.polydispersity = 0.0;
  s.scene.contact.friction = 0.5;
  const double r = 0.005, m = testing::DiskMass(s.scene.grains.density, r);
  const double sag = m * kGravity / s.scene.contact.normal_stiffness;
  s.disks = MakeDisks({{0.1, r - sag, r},
                       {0.1 + 2.0 * r, r - sag, r},
                       {0.1 + r, r + std::sqrt(3.0) * r, r},
                       {0.3, r - sag, r, 0.005, 0.0, 0.0}});
  return s;
}

enum class Rebuilds { kOnlyWhenNeeded, kEveryStep, kEveryStepForgetting };

Simulation RunSticking(Rebuilds rebuilds, int steps) {
  const StickingScene setup = MakeStickingScene();
  Simulation sim(CompileModel(setup.scene), setup.disks);
  for (int step = 0; step < steps; ++step) {
    sim.Step();
    if (rebuilds == Rebuilds::kOnlyWhenNeeded) continue;
    State& state = sim.mutable_state();
    if (rebuilds == Rebuilds::kEveryStepForgetting) {
      std::fill(state.pairs.xi.begin(), state.pairs.xi.end(), 0.0);
      std::fill(state.walls.xi.begin(), state.walls.xi.end(), 0.0);
    }
    BuildNeighborLists(sim.model(), state);
  }
  return sim;
}

TEST(NeighborList, TangentialHistorySurvivesRebuilds) {
  const int steps = 6000;  // 0.1 s, ~20 periods of the tangential ringing
  const Simulation plain = RunSticking(Rebuilds::kOnlyWhenNeeded, steps);
  const Simulation rebuilt = RunSticking(Rebuilds::kEveryStep, steps);
  const Simulation forgetting = RunSticking(Rebuilds::kEveryStepForgetting, steps);
  const State& a = plain.state();
  const State& b = rebuilt.state();
  ASSERT_FALSE(plain.instability());
  EXPECT_GE(b.rebuilds, steps);
  EXPECT_LT(a.rebuilds, 10);

  // The springs are stretched and holding: history exists to be carried.
  const Grains& g = a.grains;
  int stretched = 0;
  for (double xi : a.pairs.xi) stretched += xi != 0.0;
  for (double xi : a.walls.xi) stretched += xi != 0.0;
  EXPECT_GE(stretched, 4);
  // Sticking: the pyramid stays within microns of where it started: the top's weight
  // pushes each foot out with m g tan(30 deg) / 2 = 0.57 N, which the springs hold at a
  // stretch below 0.57 N / K_s = 5.7 um (measured: 1.2 um; 7.8 mm in the control
  // below). (The lone disk sticks at its contact point but rolls on: no rolling
  // resistance in this law.)
  const StickingScene setup = MakeStickingScene();
  auto spread = [&](const Grains& grains) {
    return std::max(std::abs(grains.x[0] - setup.disks.x[0]),
                    std::abs(grains.x[1] - setup.disks.x[1]));
  };
  EXPECT_LT(spread(g), 5.7e-6);
  EXPECT_NEAR(g.x[2], setup.disks.x[2], 5.7e-6);
  // The lone disk's contact holds: its slip speed v + omega r rings below v0.
  EXPECT_LT(std::abs(g.vx[3] + g.omega[3] * g.radius[3]), 0.005);

  // Bit for bit the same with a rebuild after every step.
  EXPECT_EQ(a.pairs.xi, b.pairs.xi);
  EXPECT_EQ(a.walls.xi, b.walls.xi);
  EXPECT_EQ(a.grains.x, b.grains.x);
  EXPECT_EQ(a.grains.vx, b.grains.vx);
  EXPECT_EQ(a.grains.omega, b.grains.omega);
  EXPECT_EQ(testing::HashState(a), testing::HashState(b));

  // Control: forgetting the history at each rebuild leaves only one step's slip in
  // each spring, so the comparison above can fail: the pyramid's feet slide apart.
  const Grains& f = forgetting.state().grains;
  EXPECT_NE(testing::HashState(forgetting.state()), testing::HashState(a));
  EXPECT_GT(spread(f), 10.0 * spread(g));
}

// A rebuild keeps a pair's damping with it, as it keeps its spring, and computes it for the
// pairs new to the list: after a plow with dozens of rebuilds, and the grains under the plate
// removed, every pair's damping is still 2 beta sqrt(m* K_n) of its two grains, exactly; and
// every wall's and plate's contact has its grain's.
TEST(NeighborList, EveryContactHasTheDampingOfItsBodies) {
  const Scene scene = testing::SmallBedScene();
  const Model model = CompileModel(scene);
  const PreparedBed bed = PrepareBed(model);
  Simulation sim(model, bed.grains, bed.history);
  sim.InsertPlate(bed.free_surface);
  sim.StartPlate();
  const int64_t before = sim.state().rebuilds;
  sim.Advance(3000);
  ASSERT_FALSE(sim.instability());
  const State& s = sim.state();
  ASSERT_GE(s.rebuilds - before, 20);
  const Grains& g = s.grains;
  for (size_t p = 0; p < s.pairs.size(); ++p) {
    const double ma = 1.0 / g.inv_mass[size_t(s.pairs.i[p])];
    const double mb = 1.0 / g.inv_mass[size_t(s.pairs.j[p])];
    const double reduced = ma * mb / (ma + mb);
    ASSERT_EQ(s.pairs.damping[p], 2.0 * model.contact.beta * std::sqrt(reduced * model.contact.kn))
        << "pair " << p;
  }
  // A wall's and the plate's contacts: the grain's own mass, the wall's or the plate's K_n.
  ASSERT_GT(s.walls.grain.size(), 0u);
  ASSERT_GT(s.plate_contacts.grain.size(), 0u);
  for (const BoundaryList* list : {&s.walls, &s.plate_contacts}) {
    ASSERT_EQ(list->damping.size(), list->grain.size());
    for (size_t c = 0; c < list->grain.size(); ++c) {
      const double m = 1.0 / g.inv_mass[size_t(list->grain[c])];
      const double kn = list == &s.walls ? model.contact.kn : model.plate.kn;
      ASSERT_EQ(list->damping[c], 2.0 * model.contact.beta * std::sqrt(m * kn)) << "entry " << c;
    }
  }
}

}  // namespace
}  // namespace furrow
