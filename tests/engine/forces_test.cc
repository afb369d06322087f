// Golden numbers (the LAMMPS unittest/force-styles way): the forces on 20 disks of a
// small fixed scene, at step 0 and after 100 steps, against stored values.
//
// Regenerate after an intended change of the physics (and say why in the commit):
//   FURROW_UPDATE_ENGINE_GOLDEN=1 build/tests/engine_tests --gtest_filter='Forces.Golden*'
// which rewrites tests/data/engine/golden_forces.txt.
#include "engine/forces.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "engine/model.h"
#include "engine/simulation.h"
#include "tests/engine/engine_test_util.h"

namespace furrow {
namespace {

const char* const kGoldenPath = FURROW_TEST_DATA "/engine/golden_forces.txt";

struct Row {
  int step = 0, grain = 0;
  double fx = 0.0, fy = 0.0, torque = 0.0;
};

// 5 x 4 disks of radii 4.5-5.5 mm in a 5 cm box, overlapping each other, the floor and
// the right wall, with velocities and spins so that dashpots and springs all act.
Simulation GoldenScene() {
  Scene scene;
  scene.container.width = 0.05;
  scene.time.dt = 2e-5;  // fixed: the golden numbers do not follow the t_c formula
  std::vector<testing::Disk> disks;
  for (int k = 0; k < 20; ++k) {
    const int row = k / 5, col = k % 5;
    disks.push_back({0.0055 + 0.0098 * col + 0.0008 * (row % 2), 0.0052 + 0.0095 * row,
                     0.0045 + 0.001 * std::fmod(0.37 * k, 1.0), 0.05 * std::sin(k),
                     0.03 * std::cos(k), 5.0 * std::sin(3.0 * k)});
  }
  return Simulation(CompileModel(scene), testing::MakeDisks(disks));
}

std::vector<Row> ComputeRows() {
  Simulation sim = GoldenScene();
  std::vector<Row> rows;
  auto record = [&] {
    const Grains& g = sim.state().grains;
    for (size_t k = 0; k < g.size(); ++k) {
      rows.push_back({int(sim.state().step), int(k), g.fx[k], g.fy[k], g.torque[k]});
    }
  };
  record();
  for (int step = 0; step < 100; ++step) sim.Step();
  record();
  EXPECT_FALSE(sim.instability());
  return rows;
}

std::vector<Row> ReadRows(const std::string& path) {
  std::ifstream in(path);
  std::vector<Row> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    Row r;
    fields >> r.step >> r.grain >> r.fx >> r.fy >> r.torque;
    if (!fields) {
      ADD_FAILURE() << path << ": unreadable line: " << line;
      break;
    }
    rows.push_back(r);
  }
  return rows;
}

void WriteRows(const std::string& path, const std::vector<Row>& rows) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr) << "cannot write " << path;
  std::fprintf(f,
               "# furrow engine golden forces (tests/engine/forces_test.cc, GoldenScene)\n"
               "# regenerate: FURROW_UPDATE_ENGINE_GOLDEN=1 build/tests/engine_tests "
               "--gtest_filter='Forces.Golden*'\n"
               "# step grain fx[N] fy[N] torque[N m]\n");
  for (const Row& r : rows) {
    std::fprintf(f, "%d %d %.17g %.17g %.17g\n", r.step, r.grain, r.fx, r.fy, r.torque);
  }
  std::fclose(f);
}

TEST(Forces, GoldenForcesOfASmallScene) {
  const std::vector<Row> rows = ComputeRows();
  const char* update = std::getenv("FURROW_UPDATE_ENGINE_GOLDEN");
  if (update && std::string(update) == "1") {
    WriteRows(kGoldenPath, rows);
    std::printf("rewrote %s\n", kGoldenPath);
  }
  const std::vector<Row> golden = ReadRows(kGoldenPath);
  ASSERT_EQ(golden.size(), rows.size())
      << kGoldenPath << " is missing or stale; regenerate with FURROW_UPDATE_ENGINE_GOLDEN=1";
  // Scales below which a difference is absolute: the weight of a 5 mm grain (2 N) and
  // its weight times its radius. 1e-12 relative: the build uses x86-64-v3 (FMA) where
  // it can, and a baseline x86-64 build of the same sources gives forces that differ
  // from these by at most 3.3e-14 at step 0 and 3.5e-14 at step 100 (contact sums
  // cancel ~30 N to ~2 N); any change of the law moves them by 1e-6 and more.
  const double force_scale = testing::DiskMass(2550.0, 0.005) * 9.81;
  const double torque_scale = force_scale * 0.005;
  int checked = 0, nonzero_torques = 0;
  for (size_t k = 0; k < rows.size(); ++k) {
    const Row& a = rows[k];
    const Row& b = golden[k];
    ASSERT_EQ(a.step, b.step);
    ASSERT_EQ(a.grain, b.grain);
    SCOPED_TRACE("step " + std::to_string(a.step) + " grain " + std::to_string(a.grain));
    EXPECT_NEAR(a.fx, b.fx, 1e-12 * (std::abs(b.fx) + force_scale));
    EXPECT_NEAR(a.fy, b.fy, 1e-12 * (std::abs(b.fy) + force_scale));
    EXPECT_NEAR(a.torque, b.torque, 1e-12 * (std::abs(b.torque) + torque_scale));
    nonzero_torques += b.torque != 0.0;
    ++checked;
  }
  EXPECT_EQ(checked, 40);
  // The scene exercises friction, not only normal forces.
  EXPECT_GT(nonzero_torques, 10);
}

}  // namespace
}  // namespace furrow
