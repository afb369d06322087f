// The contact law against analytic results: restitution of a binary collision, the
// Coulomb cap, and the wall as the infinite-radius, infinite-mass limit of a grain.
#include "engine/contact_law.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "engine/model.h"
#include "engine/neighbor_list.h"
#include "engine/simulation.h"
#include "tests/engine/engine_test_util.h"

namespace furrow {
namespace {

using testing::Disk;
using testing::MakeDisks;

TEST(ContactLaw, DampingRatioGivesBackRestitution) {
  // A linear spring-dashpot of damping ratio beta rebounds with
  // e = exp(-pi beta / sqrt(1 - beta^2)); beta(e) must invert it to round-off.
  for (double e : {0.05, 0.1, 0.5, 0.9, 0.999}) {
    const double beta = DampingRatio(e);
    ASSERT_GT(beta, 0.0);
    ASSERT_LT(beta, 1.0);
    EXPECT_NEAR(std::exp(-std::numbers::pi * beta / std::sqrt(1.0 - beta * beta)), e, 1e-14);
  }
  EXPECT_EQ(DampingRatio(1.0), 0.0);
}

TEST(ContactLaw, CoulombCapAndStickingSpring) {
  const double kn = 1e5, ks = 5e4, mu = 0.4, dt = 1e-5;
  // The paper's law: no tangential dashpot.
  const ContactLawParams law = MakeContactLaw(kn, ks, mu, 0.0);
  const double overlap = 1e-4, rate = 0.01, damping = 20.0;
  const double fn_expected = kn * overlap + damping * rate;

  // Below the cap the spring stretches by slip * dt and pushes back with K_s xi.
  double xi = 1e-7, fs = 0.0;
  double fn = LinearContactForce(law, damping, overlap, rate, 0.002, dt, xi, fs);
  EXPECT_DOUBLE_EQ(fn, fn_expected);
  EXPECT_DOUBLE_EQ(xi, 1e-7 + 0.002 * dt);
  EXPECT_DOUBLE_EQ(fs, ks * xi);

  // A large slip saturates: |F_s| = mu F_n exactly (both signs).
  for (double slip : {50.0, -50.0}) {
    xi = 0.0;
    fn = LinearContactForce(law, damping, overlap, rate, slip, dt, xi, fs);
    EXPECT_NEAR(std::abs(fs), mu * fn, 1e-14 * mu * fn);
    EXPECT_EQ(std::signbit(fs), std::signbit(slip));
  }

  // A tensile normal force (the dashpot pulling at the end of a contact) allows no
  // friction at all.
  xi = 1e-6;
  fn = LinearContactForce(law, damping, 1e-7, -10.0, 1.0, dt, xi, fs);
  EXPECT_LT(fn, 0.0);
  EXPECT_EQ(fs, 0.0);

  // Apart: no force and the history is forgotten.
  xi = 1e-6;
  fn = LinearContactForce(law, damping, -1e-5, 0.1, 1.0, dt, xi, fs);
  EXPECT_EQ(fn, 0.0);
  EXPECT_EQ(xi, 0.0);
  EXPECT_EQ(fs, 0.0);
}

TEST(ContactLaw, TangentialDashpotInsideTheCoulombCap) {
  const double kn = 1e5, ks = 5e4, mu = 0.4, dt = 1e-5, ratio = 0.5;
  const ContactLawParams law = MakeContactLaw(kn, ks, mu, ratio);
  const double overlap = 1e-4, rate = 0.0, damping = 20.0, slip = 0.002;
  // Below the cap: F_s = K_s xi + c_t slip with c_t = ratio c_n; the spring stretches as
  // without the dashpot.
  double xi = 1e-7, fs = 0.0;
  const double fn = LinearContactForce(law, damping, overlap, rate, slip, dt, xi, fs);
  const double xi_expected = 1e-7 + slip * dt;
  EXPECT_NEAR(xi, xi_expected, 1e-15 * xi_expected);
  EXPECT_NEAR(fs, ks * xi_expected + ratio * damping * slip, 1e-12);
  // Sliding: the cap holds spring + dashpot together, the spring alone stays within it.
  xi = 0.0;
  LinearContactForce(law, damping, overlap, rate, 50.0, dt, xi, fs);
  EXPECT_NEAR(fs, mu * fn, 1e-12 * mu * fn);
  EXPECT_LE(std::abs(ks * xi), mu * fn * (1.0 + 1e-12));
  // Frictionless: neither the spring nor the dashpot acts, and no history builds up.
  const ContactLawParams smooth = MakeContactLaw(kn, ks, 0.0, ratio);
  xi = 0.0;
  LinearContactForce(smooth, damping, overlap, rate, 1.0, dt, xi, fs);
  EXPECT_EQ(fs, 0.0);
  EXPECT_EQ(xi, 0.0);
}

// Two equal disks in the middle of a wide box (no wall within reach), no gravity.
// Returns the ratio of the relative normal velocity after separation to before.
double HeadOnRestitution(double e, const std::string& damping_mass = "reduced") {
  Scene scene;
  scene.contact.damping_mass = damping_mass;
  scene.container.width = 1.0;
  scene.container.height = 1.0;
  scene.contact.restitution = e;
  scene.grains.polydispersity = 0.0;
  // omega dt = sqrt(2 K_n / m) dt ~ 1e-3: the Verlet and dashpot-lag errors, and the
  // part of a step by which the end of the contact is missed, are all O(omega dt).
  scene.time.dt = 1e-6;
  const double r = 0.005, v = 0.1;
  Simulation sim(testing::Weightless(scene), MakeDisks({{0.5 - r - 1e-5, 0.5, r, v, 0.0, 0.0},
                                                        {0.5 + r + 1e-5, 0.5, r, -v, 0.0, 0.0}}));
  const Grains& g = sim.state().grains;
  bool touched = false;
  for (int step = 0; step < 100000; ++step) {
    sim.Step();
    const double gap = (g.x[1] - g.x[0]) - 2.0 * r;
    if (gap < 0.0) touched = true;
    if (touched && gap > 1e-5) break;
  }
  EXPECT_TRUE(touched);
  EXPECT_FALSE(sim.instability());
  EXPECT_EQ(g.vy[0], 0.0);
  return (g.vx[1] - g.vx[0]) / (2.0 * v);
}

TEST(ContactLaw, HeadOnCollisionGivesBackRestitution) {
  for (double e : {0.1, 0.5, 0.9}) {
    SCOPED_TRACE(e);
    // 1 %: the discretisation errors above are ~1e-3 of the velocity.
    EXPECT_NEAR(HeadOnRestitution(e), e, 0.01 * e);
  }
}

// The paper's m* = (m1 + m2) / 2 is twice the reduced mass of two equal disks, so c_n is
// sqrt(2) larger: the damping ratio of the pair's relative motion is sqrt(2) beta, and
// the collision gives back exp(-pi b / sqrt(1 - b^2)) with b = sqrt(2) beta, not e.
TEST(ContactLaw, TheAverageMassDampsEqualDisksAsASqrtTwoLargerBeta) {
  for (double e : {0.5, 0.9}) {
    SCOPED_TRACE(e);
    const double b = std::sqrt(2.0) * DampingRatio(e);
    const double expected = std::exp(-std::numbers::pi * b / std::sqrt(1.0 - b * b));
    EXPECT_NEAR(HeadOnRestitution(e, "average"), expected, 0.01 * expected);
    EXPECT_GT(std::abs(expected - e), 0.03 * e);  // the test tells the two masses apart
  }
  EXPECT_DOUBLE_EQ(PairDampingMass(2.0, 6.0, false), 1.5);
  EXPECT_DOUBLE_EQ(PairDampingMass(2.0, 6.0, true), 4.0);
}

struct Impact {
  double restitution = 0.0;  // rebound speed / impact speed of the small disk
  double peak_force = 0.0;   // N, largest |F_y| on the small disk
};

// A disk of radius r falls (no gravity, given speed) on the floor, or on a disk of
// radius ratio * r and density ratio * rho placed far from every wall.
Impact DropOn(bool on_floor, double ratio, double e, double dt) {
  const double r = 0.005, v = 0.1, big = ratio * r;
  Scene scene;
  scene.grains.polydispersity = 0.0;
  // The neighbour grid is cut for the largest grain of the scene; skin 0.35 big.
  scene.grains.mean_radius = big;
  scene.container.width = 6.0 * big;
  scene.container.height = 10.0 * big;
  scene.contact.restitution = e;
  scene.time.dt = dt;
  const double cx = 3.0 * big, cy = 3.0 * big;
  std::vector<Disk> disks;
  if (on_floor) {
    disks.push_back({cx, r + 1e-5, r, 0.0, -v, 0.0});
  } else {
    disks.push_back({cx, cy + big + r + 1e-5, r, 0.0, -v, 0.0});
    disks.push_back({cx, cy, big, 0.0, 0.0, 0.0});
  }
  Simulation sim(testing::Weightless(scene), MakeDisks(disks));
  Grains& g = sim.mutable_state().grains;
  if (!on_floor) {
    // Density ratio * rho: the engine gives every grain the scene's density.
    g.inv_mass[1] /= ratio;
    g.inv_inertia[1] /= ratio;
  }
  // A new list, so that the pair's damping uses the new reduced mass (a rebuild keeps the
  // damping of the pairs it had: a grain's mass is set once, with the grain).
  sim.mutable_state().pairs = PairList{};
  BuildNeighborLists(sim.model(), sim.mutable_state());
  Impact impact;
  bool touched = false;
  for (int step = 0; step < 1000000; ++step) {
    sim.Step();
    impact.peak_force = std::max(impact.peak_force, std::abs(g.fy[0]));
    if (g.fy[0] != 0.0) touched = true;
    if (touched && g.fy[0] == 0.0 && g.vy[0] > 0.0) break;
  }
  EXPECT_TRUE(touched);
  EXPECT_FALSE(sim.instability());
  impact.restitution = g.vy[0] / v;
  return impact;
}

// Mass ratio M/m = ratio^3 (area ratio^2, density ratio). The relative velocity
// rebounds with the same e for any masses (the dashpot uses the reduced mass), so the
// small disk's own rebound is (e - m/M) / (1 + m/M) = e - (1 + e) m/M + ..., and the
// peak force scales with sqrt(m_eff): 1 - m/(2M) + ...
TEST(ContactLaw, WallIsTheLimitOfAnInfiniteGrainElastic) {
  // e = 1: the force vanishes continuously at separation, so the step's error is
  // O((omega dt)^2) = 1e-8 at dt = 1.4e-7 and the m/M terms stand out down to 1e-6.
  const double dt = 1.4e-7;
  const Impact floor = DropOn(true, 1.0, 1.0, dt);
  EXPECT_NEAR(floor.restitution, 1.0, 1e-6);
  double previous_gap = 1.0;
  for (double ratio : {10.0, 100.0}) {
    SCOPED_TRACE(ratio);
    const Impact grain = DropOn(false, ratio, 1.0, dt);
    const double m_over_big = 1.0 / (ratio * ratio * ratio);
    const double rest_gap = std::abs(grain.restitution - floor.restitution);
    const double force_gap = std::abs(grain.peak_force / floor.peak_force - 1.0);
    // Leading terms 2 m/M and m/(2M), with 20 % room for the next order and 5e-8 for
    // the step's error.
    EXPECT_NEAR(rest_gap, 2.0 * m_over_big, 0.2 * 2.0 * m_over_big + 5e-8);
    EXPECT_NEAR(force_gap, 0.5 * m_over_big, 0.2 * 0.5 * m_over_big + 5e-8);
    EXPECT_LT(rest_gap, previous_gap);
    previous_gap = rest_gap;
  }
}

TEST(ContactLaw, WallIsTheLimitOfAnInfiniteGrainDamped) {
  // e = 0.5: the dashpot's force is c d(delta)/dt != 0 when the overlap reaches zero, so
  // the last step of a contact applies up to a whole step of it: an O(dt) error of up
  // to c dt / m_eff = 2 beta omega dt (3e-4 here) in the rebound, whose sign depends on
  // where the contact ends within a step. The wall's damping uses the grain's mass,
  // the pair's the reduced mass: their difference (1 + e) m/M stands out of that noise
  // at ratio 10 only; at ratio 100 the two agree within the step's error.
  const double e = 0.5, dt = 1e-6;
  const double omega = std::sqrt(1e5 / testing::DiskMass(2550.0, 0.005));
  const double step_error = 2.0 * DampingRatio(e) * omega * dt;
  const Impact floor = DropOn(true, 1.0, e, dt);
  EXPECT_NEAR(floor.restitution, e, step_error * e);
  for (double ratio : {10.0, 100.0}) {
    SCOPED_TRACE(ratio);
    const Impact grain = DropOn(false, ratio, e, dt);
    const double m_over_big = 1.0 / (ratio * ratio * ratio);
    // Each side's error is up to step_error (the first step of the contact, where the
    // dashpot force jumps to c v, shifts the peak force by as much).
    EXPECT_NEAR(grain.restitution - floor.restitution, -(1.0 + e) * m_over_big,
                2.0 * step_error * e);
    EXPECT_NEAR(grain.peak_force / floor.peak_force - 1.0, -0.5 * m_over_big, 2.0 * step_error);
  }
}

}  // namespace
}  // namespace furrow
