// Velocity Verlet with contacts: energy conservation without dissipation, linear
// momentum, and the sliding-then-rolling disk of elementary mechanics.
#include "engine/integrator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "engine/bed.h"
#include "engine/model.h"
#include "engine/simulation.h"
#include "engine/time_step.h"
#include "tests/engine/engine_test_util.h"

namespace furrow {
namespace {

using testing::Disk;
using testing::MakeDisks;

double TotalEnergy(const Diagnostics& d) {
  return d.kinetic_energy + d.potential_energy + d.elastic_energy;
}

TEST(Integrator, ConservesEnergyWithoutDampingOrFriction) {
  // ~250 grains dropped from a loose lattice into the box: an elastic granular gas
  // under gravity, thousands of grain-grain and grain-wall impacts over the run.
  Scene scene;
  scene.container.width = 0.4;
  scene.bed.depth = 0.06;
  scene.contact.restitution = 1.0;
  scene.contact.friction = 0.0;
  // K_n 10x the paper's keeps the drop's impacts (~1.5 m/s) at overlaps ~0.15 r; the
  // step is the same fraction of t_c, so omega dt is the paper's.
  scene.contact.normal_stiffness = 1e6;
  // No plate in this scene: t_c from the grain contact itself, dt = 7 % of it.
  scene.plate.stiffness_factor = 1.0;
  scene.time.dt_fraction = 0.07;
  const Snapshot loose = LooseGrains(CompileModel(scene));
  ASSERT_GT(loose.x.size(), 200u);
  Simulation sim(CompileModel(scene), loose);
  double lowest_potential = 0.0;
  for (size_t k = 0; k < loose.x.size(); ++k) {
    lowest_potential +=
        testing::DiskMass(scene.grains.density, loose.radius[k]) * kGravity * loose.radius[k];
  }
  const double e0 = TotalEnergy(sim.Diagnose());
  // The energy that can move: all of it above every grain resting on the floor.
  const double available = e0 - lowest_potential;
  double worst = 0.0;
  for (int step = 1; step <= 100000; ++step) {
    sim.Step();
    if (step % 100 == 0) worst = std::max(worst, std::abs(TotalEnergy(sim.Diagnose()) - e0));
  }
  ASSERT_FALSE(sim.instability()) << sim.instability()->Message();
  // Verlet's energy error is bounded (symplectic) at ~(omega dt)^2 = 4e-3 of the
  // energy stored in the contacts at any moment, plus O((omega dt)^2) per impact from
  // the kink of the force at first touch; 0.5 % of the total, and of the part that can
  // move, holds with room for the per-impact errors' random walk.
  EXPECT_LT(worst, 0.005 * e0);
  EXPECT_LT(worst, 0.005 * available);
  RecordProperty("worst_relative_energy_error", testing::Sci(worst / available));
}

TEST(Integrator, ConservesLinearMomentumInAFreeCluster) {
  // 60 grains with overlaps and random velocities, far from every wall, no gravity,
  // with damping and friction: every pair force acts equally and oppositely.
  Scene scene;
  scene.container.width = 2.0;
  scene.container.height = 2.0;
  scene.contact.restitution = 0.3;
  scene.contact.friction = 0.5;
  Random random(7);
  std::vector<Disk> disks;
  for (int row = 0; row < 6; ++row) {
    for (int col = 0; col < 10; ++col) {
      disks.push_back({1.0 + 0.011 * col, 1.0 + 0.011 * row, random.Uniform(0.004, 0.006),
                       random.Uniform(-0.3, 0.3), random.Uniform(-0.3, 0.3),
                       random.Uniform(-20.0, 20.0)});
    }
  }
  Simulation sim(testing::Weightless(scene), MakeDisks(disks));
  const Grains& g = sim.state().grains;
  auto momentum = [&](double& px, double& py, double& scale) {
    px = py = scale = 0.0;
    for (size_t k = 0; k < g.size(); ++k) {
      px += g.Mass(k) * g.vx[k];
      py += g.Mass(k) * g.vy[k];
      scale += g.Mass(k) * std::hypot(g.vx[k], g.vy[k]);
    }
  };
  double px0, py0, scale;
  momentum(px0, py0, scale);
  for (int step = 0; step < 20000; ++step) sim.Step();
  ASSERT_TRUE(sim.state().walls.grain.empty());
  double px, py, unused;
  momentum(px, py, unused);
  // Round-off only: each kick rounds m (f dt / 2m) once per grain, ~1e-16 of sum m|v|
  // per step, a random walk over 2e4 steps stays far below 1e-12.
  EXPECT_NEAR(px, px0, 1e-12 * scale);
  EXPECT_NEAR(py, py0, 1e-12 * scale);
}

struct FloorDisk {
  Scene scene;
  double r = 0.005, m = 0.0;
};

// A disk resting on the floor at its static overlap m g / K_n, so that the normal force
// starts at m g with no bounce.
FloorDisk MakeFloorDisk(double mu) {
  FloorDisk f;
  f.scene.container.width = 1.0;
  f.scene.grains.polydispersity = 0.0;
  f.scene.contact.friction = mu;
  f.m = testing::DiskMass(f.scene.grains.density, f.r);
  return f;
}

TEST(Integrator, SlidingDiskDeceleratesAtMuGThenRolls) {
  const double mu = 0.3, v0 = 0.5;
  FloorDisk f = MakeFloorDisk(mu);
  const double y0 = f.r - f.m * kGravity / f.scene.contact.normal_stiffness;
  Simulation sim(CompileModel(f.scene), MakeDisks({{0.3, y0, f.r, v0, 0.0, 0.0}}));
  const Grains& g = sim.state().grains;
  const double dt = sim.model().dt;
  // While sliding: dv/dt = -mu g, d(omega r)/dt = 2 mu g (I = m r^2 / 2), so rolling
  // starts at t* = v0 / (3 mu g) with v* = 2 v0 / 3.
  const double t_star = v0 / (3.0 * mu * kGravity), v_star = 2.0 * v0 / 3.0;
  auto run_to = [&](double t) {
    while (sim.state().time < t - 0.5 * dt) sim.Step();
  };
  const double t1 = 0.2 * t_star, t2 = 0.8 * t_star;
  run_to(t1);
  const double v1 = g.vx[0], time1 = sim.state().time;
  run_to(t2);
  const double v2 = g.vx[0], time2 = sim.state().time;
  const double deceleration = (v1 - v2) / (time2 - time1);
  // 1 %: during sliding the Coulomb force is exactly mu F_n and F_n = m g to the
  // normal spring's (unexcited) oscillation; what is left is round-off.
  EXPECT_NEAR(deceleration, mu * kGravity, 0.01 * mu * kGravity);
  EXPECT_LT(-g.omega[0] * f.r, g.vx[0]);  // still slipping at 0.8 t*

  // Rolling: the undamped tangential spring (the paper's law has no tangential
  // dashpot) keeps ringing after the stick, at omega_t = sqrt(3 K_s / m) (effective
  // tangential mass m/3 for a disk) with the force within the Coulomb cap, so the slip
  // speed stays below mu m g / K_s * omega_t = mu g sqrt(3 m / K_s).
  run_to(t_star + 0.02);
  const double ks = f.scene.contact.normal_stiffness * f.scene.contact.tangential_stiffness_ratio;
  const double max_slip = mu * kGravity * std::sqrt(3.0 * f.m / ks);
  double sum_v = 0.0, sum_slip = 0.0, worst_slip = 0.0;
  int samples = 0;
  const double t_end = sim.state().time + 0.05;  // ~10 periods of the tangential ringing
  while (sim.state().time < t_end) {
    sim.Step();
    const double slip = g.vx[0] + g.omega[0] * f.r;
    worst_slip = std::max(worst_slip, std::abs(slip));
    sum_slip += slip;
    sum_v += g.vx[0];
    ++samples;
  }
  EXPECT_LE(worst_slip, 1.05 * max_slip);
  // Averages over ~10 periods: the ringing leaves at most its amplitude over
  // omega_t T ~ 60 in the mean, 1e-4 m/s.
  EXPECT_NEAR(sum_slip / samples, 0.0, 0.005 * v_star);
  EXPECT_NEAR(sum_v / samples, v_star, 0.01 * v_star);
}

TEST(Integrator, StickingTangentialSpringConservesEnergy) {
  // A disk on the floor given 5 mm/s, too slow to slip (see neighbor_list_test.cc): its
  // contact rings on the undamped tangential spring while it rolls on. With e = 1 the
  // normal force stays at m g, and kinetic (translation and rotation) plus the spring's
  // 0.5 K_s xi^2 must stay constant: this checks the spring's torque sign and its
  // energy in Diagnose as well as the integration.
  const double v0 = 0.005;
  FloorDisk f = MakeFloorDisk(0.5);
  f.scene.contact.restitution = 1.0;
  const double y0 = f.r - f.m * kGravity / f.scene.contact.normal_stiffness;
  Simulation sim(CompileModel(f.scene), MakeDisks({{0.3, y0, f.r, v0, 0.0, 0.0}}));
  const double e0 = TotalEnergy(sim.Diagnose());
  const double ringing = 0.5 * f.m * v0 * v0;
  double worst = 0.0, largest_xi = 0.0;
  for (int step = 0; step < 4000; ++step) {  // 0.06 s, ~12 periods
    sim.Step();
    worst = std::max(worst, std::abs(TotalEnergy(sim.Diagnose()) - e0));
    largest_xi = std::max(largest_xi, std::abs(sim.state().walls.xi[0]));
  }
  const double ks = f.scene.contact.normal_stiffness * f.scene.contact.tangential_stiffness_ratio;
  const double omega_t = std::sqrt(3.0 * ks / f.m);
  // The spring really works: the slip starts at v0 and rings about zero, so the
  // stretch's amplitude is v0 / omega_t (4 um), below the Coulomb cap mu m g / K_s
  // (10 um).
  EXPECT_NEAR(largest_xi, v0 / omega_t, 0.05 * v0 / omega_t);
  EXPECT_LT(largest_xi, 0.5 * f.m * kGravity / ks);
  RecordProperty("worst_over_ringing", testing::Sci(worst / ringing));
  // Verlet's bounded energy error, ~(omega_t dt)^2 = 6e-4 of the ringing energy
  // (measured 5e-5).
  EXPECT_LT(worst, 4e-3 * ringing);
}

TEST(Integrator, DiskRollingWithoutSlipKeepsItsSpeed) {
  const double v0 = 0.2;
  FloorDisk f = MakeFloorDisk(0.46);
  const double y0 = f.r - f.m * kGravity / f.scene.contact.normal_stiffness;
  Simulation sim(CompileModel(f.scene), MakeDisks({{0.1, y0, f.r, v0, 0.0, -v0 / f.r}}));
  const Grains& g = sim.state().grains;
  // 1 s, 0.2 m of rolling.
  while (sim.state().time < 1.0) sim.Step();
  ASSERT_FALSE(sim.instability());
  // No rolling resistance in this law and no slip to excite the tangential spring: the
  // only tangential input is the round-off of v + omega r (~1e-17 m/s per step).
  EXPECT_NEAR(g.vx[0], v0, 1e-9 * v0);
  EXPECT_NEAR(g.vx[0] + g.omega[0] * f.r, 0.0, 1e-9 * v0);
  EXPECT_NEAR(g.x[0], 0.1 + v0 * sim.state().time, 1e-9);
}

}  // namespace
}  // namespace furrow
