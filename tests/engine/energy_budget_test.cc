// The energy budget (engine/diagnostics.h): the plate's work goes into the grains'
// kinetic, gravitational and elastic energy and into the dissipation channels the steps
// add up (engine/contact_law.h, ContactDissipation), with a balance error that measures
// the integrator's and the ledger's error. Checked against exact values where there are
// some: an elastic collision dissipates nothing; a damped one dissipates (1 - e^2) of
// its relative kinetic energy, all of it in the normal dashpot; a disk sliding into
// rolling loses a third of its kinetic energy, all of it to Coulomb sliding.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/diagnostics.h"
#include "engine/model.h"
#include "engine/simulation.h"
#include "tests/engine/engine_test_util.h"

namespace furrow {
namespace {

using testing::MakeDisks;

EnergyBudget Budget(const Simulation& sim, const EnergyMark& mark) {
  return BudgetSince(mark, sim.Diagnose(), sim.state());
}

// Two equal disks head on, no gravity, far from every wall, until they separate.
EnergyBudget HeadOn(double restitution, double friction, double* kinetic_before) {
  Scene scene;
  scene.container.width = 1.0;
  scene.container.height = 1.0;
  scene.contact.restitution = restitution;
  scene.contact.friction = friction;
  scene.grains.polydispersity = 0.0;
  scene.time.dt = 1e-6;  // omega dt ~ 1e-3
  const double r = 0.005, v = 0.1;
  // A glancing impact (offset 2 mm) with spin, so that the tangential channels act too.
  Simulation sim(testing::Weightless(scene),
                 MakeDisks({{0.5 - r - 1e-5, 0.5, r, v, 0.0, 30.0},
                            {0.5 + r + 1e-5, 0.502, r, -v, 0.0, -10.0}}));
  const EnergyMark mark = MarkEnergy(sim.Diagnose(), sim.state());
  *kinetic_before = mark.kinetic;
  const Grains& g = sim.state().grains;
  bool touched = false;
  for (int step = 0; step < 200000; ++step) {
    sim.Step();
    const double gap = std::hypot(g.x[1] - g.x[0], g.y[1] - g.y[0]) - 2.0 * r;
    if (gap < 0.0) touched = true;
    if (touched && gap > 1e-5) break;
  }
  EXPECT_TRUE(touched);
  EXPECT_FALSE(sim.instability());
  return Budget(sim, mark);
}

TEST(EnergyBudget, AnElasticCollisionBalancesAndDissipatesNothing) {
  double kinetic = 0.0;
  const EnergyBudget b = HeadOn(1.0, 0.0, &kinetic);
  EXPECT_EQ(b.dissipated(), 0.0);
  EXPECT_EQ(b.plate_work, 0.0);
  // Velocity Verlet keeps the energy of a linear spring to O((omega dt)^2) = 1e-6.
  EXPECT_LT(std::abs(b.balance_error()), 1e-6 * kinetic);
  EXPECT_LT(std::abs(b.kinetic), 1e-6 * kinetic);
}

TEST(EnergyBudget, EveryChannelOfAGlancingDampedFrictionalCollisionIsCounted) {
  double kinetic = 0.0;
  const EnergyBudget b = HeadOn(0.5, 0.3, &kinetic);
  EXPECT_GT(b.normal_damping, 0.0);
  EXPECT_GT(b.tangential_damping + b.sliding, 0.0);
  EXPECT_EQ(b.drag, 0.0);
  // What the grains lost is what the channels took, to O(omega dt).
  EXPECT_NEAR(-b.kinetic, b.dissipated(), 2e-3 * kinetic);
  EXPECT_LT(std::abs(b.balance_error()), 2e-3 * kinetic);
  RecordProperty("balance_error_over_kinetic", testing::Sci(b.balance_error() / kinetic));
}

// A head-on impact at restitution e with the given step: the budget after separation.
EnergyBudget DampedHeadOn(double e, double dt, double* kinetic_before) {
  Scene scene;
  scene.container.width = 1.0;
  scene.container.height = 1.0;
  scene.contact.restitution = e;
  scene.contact.friction = 0.0;
  scene.grains.polydispersity = 0.0;
  scene.time.dt = dt;
  const double r = 0.005, v = 0.1;
  Simulation sim(testing::Weightless(scene), MakeDisks({{0.5 - r - 1e-5, 0.5, r, v, 0.0, 0.0},
                                                        {0.5 + r + 1e-5, 0.5, r, -v, 0.0, 0.0}}));
  const EnergyMark mark = MarkEnergy(sim.Diagnose(), sim.state());
  *kinetic_before = mark.kinetic;
  const Grains& g = sim.state().grains;
  bool touched = false;
  for (int step = 0; step < 400000; ++step) {
    sim.Step();
    const double gap = (g.x[1] - g.x[0]) - 2.0 * r;
    if (gap < 0.0) touched = true;
    if (touched && gap > 1e-5) break;
  }
  EXPECT_TRUE(touched);
  return Budget(sim, mark);
}

TEST(EnergyBudget, ANormalDashpotTakesOneMinusESquaredOfTheImpact) {
  for (double e : {0.2, 0.5, 0.9}) {
    SCOPED_TRACE(e);
    double kinetic = 0.0;
    const EnergyBudget b = DampedHeadOn(e, 1e-6, &kinetic);
    // The dashpot was tuned to give back e (engine/contact_law.h, O(omega dt)).
    EXPECT_NEAR(b.normal_damping, (1.0 - e * e) * kinetic, 0.01 * kinetic);
    EXPECT_EQ(b.tangential_damping + b.sliding, 0.0);
    // The dashpot's power is taken at the half-step velocity the force is computed
    // with: O(omega dt) = 1e-3 of the impact's energy (measured 4.4e-4 at e = 0.2).
    EXPECT_LT(std::abs(b.balance_error()), 1e-3 * kinetic);
  }
}

// That remainder is the scheme's first-order error, not a missing channel: it halves
// with the step.
TEST(EnergyBudget, TheBalanceErrorOfADampedImpactIsFirstOrderInTheStep) {
  double kinetic = 0.0;
  const double coarse = DampedHeadOn(0.2, 2e-6, &kinetic).balance_error();
  const double fine = DampedHeadOn(0.2, 1e-6, &kinetic).balance_error();
  RecordProperty("coarse_over_fine", testing::Sci(coarse / fine));
  EXPECT_NEAR(coarse / fine, 2.0, 0.3);
}

TEST(EnergyBudget, ADiskSlidingIntoRollingLosesAThirdToSliding) {
  Scene scene;
  scene.container.width = 1.0;
  scene.grains.polydispersity = 0.0;
  scene.contact.friction = 0.3;
  scene.contact.tangential_damping = 0.0;  // sliding alone
  scene.time.dt = 1e-6;
  const double r = 0.005, v0 = 0.5;
  const double m = testing::DiskMass(scene.grains.density, r);
  // Resting at its static overlap, so that the normal force starts at m g, no bounce.
  const double y0 = r - m * kGravity / scene.contact.normal_stiffness;
  Simulation sim(CompileModel(scene), MakeDisks({{0.3, y0, r, v0, 0.0, 0.0}}));
  const EnergyMark mark = MarkEnergy(sim.Diagnose(), sim.state());
  // Rolling starts at t* = v0 / (3 mu g) with v* = 2 v0 / 3; then the kinetic energy is
  // (m / 2 + I / 2 r^2) v*^2 = (3/4) m (2 v0 / 3)^2 = (2/3) (m v0^2 / 2).
  const double t_star = v0 / (3.0 * 0.3 * kGravity);
  while (sim.state().time < 1.2 * t_star) sim.Step();
  const EnergyBudget b = Budget(sim, mark);
  const double sliding_loss = 0.5 * m * v0 * v0 / 3.0;
  EXPECT_NEAR(b.sliding, sliding_loss, 1e-3 * sliding_loss);
  EXPECT_NEAR(-b.kinetic, sliding_loss, 2e-3 * sliding_loss);
  EXPECT_LT(std::abs(b.balance_error()), 1e-3 * sliding_loss);
}

// A settled bed at rest: nothing goes in, nothing moves, nothing is left over.
TEST(EnergyBudget, ASettledBedBalances) {
  const Scene scene = testing::SmallBedScene();
  const Model model = CompileModel(scene);
  const PreparedBed bed = PrepareBed(model);
  ASSERT_TRUE(bed.settled) << bed.note;
  Simulation sim(model, bed.grains, bed.history);
  const Diagnostics d0 = sim.Diagnose();
  const EnergyMark mark = MarkEnergy(d0, sim.state());
  sim.Advance(int64_t(0.2 / model.dt));
  const EnergyBudget b = Budget(sim, mark);
  // The bed's own scale: its elastic energy (its weight on the soft contacts).
  const double scale = d0.elastic_energy;
  RecordProperty("balance_error_over_elastic", testing::Sci(b.balance_error() / scale));
  RecordProperty("dissipated_over_elastic", testing::Sci(b.dissipated() / scale));
  EXPECT_LT(std::abs(b.balance_error()), 1e-3 * scale);
  EXPECT_LT(std::abs(b.potential), 1e-2 * scale);
  EXPECT_LT(b.dissipated(), 1e-2 * scale);
}

}  // namespace
}  // namespace furrow
