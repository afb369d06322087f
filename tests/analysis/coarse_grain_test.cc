#include "engine/analysis/coarse_grain.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <stdexcept>

#include "engine/errors.h"
#include "tests/analysis/synthetic.h"

namespace furrow {
namespace {

using ::furrow::testing::EquilibriumHexBed;
using ::furrow::testing::HexLattice;
using ::furrow::testing::ImposeVelocity;
using ::furrow::testing::kPi;
using ::testing::HasSubstr;

constexpr double kR = 0.005;      // m, grain radius (the paper's mean)
constexpr double kRhoG = 2550.0;  // kg/m^3
constexpr double kG = 9.81;       // m/s^2
const double kHexPhi = kPi / (2.0 * std::sqrt(3.0));

// A 200 x 100 grid of 3 mm cells over the 0.6 x 0.3 m container.
FieldGrid ContainerGrid() {
  FieldGrid g;
  g.cell = 0.003;
  g.nx = 200;
  g.ny = 100;
  return g;
}

// Calls f(k) for the cells whose centres lie in [x0, x1] x [y0, y1].
template <typename F>
int ForCellsIn(const FieldGrid& g, double x0, double x1, double y0, double y1, F f) {
  int count = 0;
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      const double x = g.CellX(i), y = g.CellY(j);
      if (x < x0 || x > x1 || y < y0 || y > y1) continue;
      f(g.Index(i, j));
      ++count;
    }
  }
  return count;
}

// 60 x 24 rows of 5 mm disks: 0.6 m wide (periodic), ~0.21 m high. "Interior" below is
// at least 4 kernel widths (the kernel's reach, 4 cm) from every edge of the lattice.
Snapshot Lattice() { return HexLattice(60, 24, kR, kRhoG); }
constexpr double kInX0 = 0.1, kInX1 = 0.5, kInY0 = 0.05, kInY1 = 0.15;

TEST(CoarseGrainTest, LatticeAtRestHasItsPackingFractionAndNoShear) {
  const Snapshot s = Lattice();
  for (KernelShape shape : {KernelShape::kGaussian, KernelShape::kLucy}) {
    CoarseGrainOptions o;
    o.kernel = shape;
    o.grid = ContainerGrid();
    o.fields = kFieldPackingFraction | kFieldShearRate;
    const CoarseFields f = CoarseGrainer(o).Compute(s);
    EXPECT_NEAR(f.kernel_width, 2.0 * kR, 1e-12);
    // A lattice sampled by a kernel one spacing wide is uniform to the kernel's aliasing:
    // e^{-8} ~ 3e-4 of the Gaussian lies beyond the 4 w cut, so the ripple is ~1e-4,
    // far inside the 1 % the issue asks for.
    const int n = ForCellsIn(f.grid, kInX0, kInX1, kInY0, kInY1, [&](size_t k) {
      EXPECT_NEAR(f.packing_fraction[k], kHexPhi, 0.01 * kHexPhi) << k;
      // All velocities are exactly 0, so every kernel sum of momentum is exactly 0.
      EXPECT_EQ(f.shear_rate[k], 0.0) << k;
    });
    EXPECT_GT(n, 3000);
  }
}

TEST(CoarseGrainTest, RigidRotationHasNoStrainRateAndVorticityTwiceOmega) {
  Snapshot s = Lattice();
  const double omega = 2.0, cx = 0.3, cy = 0.1;
  ImposeVelocity(&s, [&](double x, double y, double* vx, double* vy) {
    *vx = -omega * (y - cy);
    *vy = omega * (x - cx);
  });
  CoarseGrainOptions o;
  o.grid = ContainerGrid();
  o.fields = kFieldStrainRate | kFieldVorticity | kFieldShearRate;
  const CoarseFields f = CoarseGrainer(o).Compute(s);
  // The coarse velocity of a rigid rotation is Omega x (R(r) - c), R the kernel-weighted
  // mean position, which equals r up to the kernel's aliasing on the lattice. With the
  // Gaussian cut at 4 w we measured strain rates below 6e-4 Omega and vorticity within
  // 0.16 % of 2 Omega on this lattice (a cut at 3 w gives 2 % and 5 %); the bounds below
  // leave a factor ~3 over those and would catch any real error in the gradients (a
  // missing -v grad rho term, say, is of order Omega |r - c| / w >> Omega).
  ForCellsIn(f.grid, kInX0, kInX1, kInY0, kInY1, [&](size_t k) {
    EXPECT_NEAR(f.strain_xx[k], 0.0, 2e-3 * omega) << k;
    EXPECT_NEAR(f.strain_yy[k], 0.0, 2e-3 * omega) << k;
    EXPECT_NEAR(f.strain_xy[k], 0.0, 2e-3 * omega) << k;
    EXPECT_NEAR(f.shear_rate[k], 0.0, 4e-3 * omega) << k;
    EXPECT_NEAR(f.vorticity[k], 2.0 * omega, 5e-3 * 2.0 * omega) << k;
  });
}

TEST(CoarseGrainTest, SimpleShearGivesItsShearRate) {
  Snapshot s = Lattice();
  const double rate = 3.0;
  ImposeVelocity(&s, [&](double, double y, double* vx, double* vy) {
    *vx = rate * (y - 0.1);
    *vy = 0.0;
  });
  for (KernelShape shape : {KernelShape::kGaussian, KernelShape::kLucy}) {
    CoarseGrainOptions o;
    o.kernel = shape;
    o.grid = ContainerGrid();
    o.fields = kFieldShearRate | kFieldVelocity;
    const CoarseFields f = CoarseGrainer(o).Compute(s);
    // Same aliasing argument as the rotation (a shear is a rotation plus a pure strain):
    // ~0.2 % for the Gaussian; Lucy's quartic (support 4 w, smooth to its edge) does as
    // well. Both well inside the 2 %.
    ForCellsIn(f.grid, kInX0, kInX1, kInY0, kInY1, [&](size_t k) {
      EXPECT_NEAR(f.shear_rate[k], rate, 0.02 * rate) << k;
      EXPECT_NEAR(f.vx[k], rate * (f.grid.CellY(static_cast<int>(k / f.grid.nx)) - 0.1),
                  0.002 * rate * 0.05)
          << k;
    });
  }
}

TEST(CoarseGrainTest, EquilibriumBedHelperIsInStaticEquilibrium) {
  const Snapshot s = EquilibriumHexBed(60, 24, kR, kRhoG, kG, 1.0);
  std::vector<double> fx(s.x.size(), 0.0), fy(s.x.size(), 0.0);
  for (const ContactForce& c : s.contacts) {
    fx[c.i] += c.fx;
    fy[c.i] += c.fy;
    if (c.j >= 0) {
      fx[c.j] -= c.fx;
      fy[c.j] -= c.fy;
    }
  }
  const double w = s.mass[0] * kG;
  for (size_t k = 0; k < s.x.size(); ++k) {
    EXPECT_NEAR(fx[k], 0.0, 1e-9 * w) << k;
    EXPECT_NEAR(fy[k] - s.mass[k] * kG, 0.0, 1e-9 * w) << k;
  }
}

// P close to rho* g depth in a bed at rest: the stress of a force network we know
// exactly. Vertical equilibrium fixes sigma_yy = -rho_b g depth whatever the network;
// the horizontal stress is our choice (K = 1 here, hydrostatic, so P = rho_b g depth).
TEST(CoarseGrainTest, SettledBedPressureIsTheWeightAboveAndInertialNumberTiny) {
  Snapshot s = EquilibriumHexBed(60, 24, kR, kRhoG, kG, 1.0);
  // A bed that has settled but not stopped: 1e-6 m/s of random motion.
  testing::AddVelocityNoise(&s, 1e-6, 7);
  CoarseGrainOptions o;
  o.grid = ContainerGrid();
  o.fields = kFieldPressure | kFieldInertialNumber | kFieldStress;
  const CoarseFields f = CoarseGrainer(o).Compute(s);
  const double rho_b = kHexPhi * kRhoG;
  // Away from the bottom (4 w) and the surface (4 w): the coarse-grained momentum balance
  // d sigma_yy / dy = rho g holds exactly for this network and rho is uniform to the
  // aliasing (~1e-4), so sigma_yy is linear in depth to that order. The issue allows 15 %
  // for a real bed; for an exact network 1 % is already loose.
  int n = ForCellsIn(f.grid, kInX0, kInX1, 0.05, s.free_surface - 0.04, [&](size_t k) {
    const double depth = s.free_surface - f.grid.CellY(static_cast<int>(k / f.grid.nx));
    const double p = rho_b * kG * depth;
    EXPECT_NEAR(f.pressure[k], p, 0.01 * p) << k;
    EXPECT_NEAR(f.stress_yy[k], -p, 0.01 * p) << k;
    EXPECT_NEAR(f.stress_xx[k], -p, 0.01 * p) << k;
    // Shear stress vanishes by symmetry; 1e-3 P covers the ripple.
    EXPECT_NEAR(f.stress_xy[k], 0.0, 1e-3 * p) << k;
    ASSERT_TRUE(std::isfinite(f.inertial_number[k])) << k;
    EXPECT_LT(f.inertial_number[k], 1e-5) << k;
  });
  EXPECT_GT(n, 2000);
}

TEST(CoarseGrainTest, BedWithoutHorizontalForcesHasKOfOneThird) {
  const Snapshot s = EquilibriumHexBed(60, 24, kR, kRhoG, kG, 1.0 / 3.0);
  CoarseGrainOptions o;
  o.grid = ContainerGrid();
  o.fields = kFieldPressure;
  const CoarseFields f = CoarseGrainer(o).Compute(s);
  const double rho_b = kHexPhi * kRhoG;
  // sigma_xx = sigma_yy / 3 from the 60-degree contacts alone; P = (2/3) rho_b g depth.
  ForCellsIn(f.grid, kInX0, kInX1, 0.05, s.free_surface - 0.04, [&](size_t k) {
    const double depth = s.free_surface - f.grid.CellY(static_cast<int>(k / f.grid.nx));
    const double sv = rho_b * kG * depth;
    EXPECT_NEAR(f.stress_yy[k], -sv, 0.01 * sv) << k;
    EXPECT_NEAR(f.stress_xx[k], -sv / 3.0, 0.01 * sv) << k;
    EXPECT_NEAR(f.pressure[k], 2.0 / 3.0 * sv, 0.01 * sv) << k;
  });
}

TEST(CoarseGrainTest, PairListedFromBothSidesCountsOnce) {
  const Snapshot once = EquilibriumHexBed(60, 24, kR, kRhoG, kG, 1.0);
  Snapshot twice = once;
  for (const ContactForce& c : once.contacts) {
    if (c.j >= 0) twice.contacts.push_back({c.j, c.i, -c.fx, -c.fy, c.cx, c.cy});
  }
  CoarseGrainOptions o;
  o.grid = ContainerGrid();
  o.fields = kFieldPressure;
  const CoarseFields a = CoarseGrainer(o).Compute(once);
  const CoarseFields b = CoarseGrainer(o).Compute(twice);
  const size_t k = a.grid.Index(100, 30);
  EXPECT_GT(a.pressure[k], 100.0);
  EXPECT_NEAR(b.pressure[k], a.pressure[k], 1e-9 * a.pressure[k]);
}

// Over a grid that holds every branch with the kernel's reach to spare, the stress
// integrates to -sum f (x) l over all contacts, grain-grain (l = r_i - r_j) and boundary
// (l = r_i - c) alike: each contact's kernel integrates to 1 along its branch. The bed's
// bottom-wall and seam contacts test the boundary branches.
TEST(CoarseGrainTest, StressIntegratesToTheContactSum) {
  const Snapshot s = EquilibriumHexBed(60, 24, kR, kRhoG, kG, 1.0);
  double exx = 0, exy = 0, eyx = 0, eyy = 0;
  int boundary = 0;
  for (const ContactForce& c : s.contacts) {
    const double lx = s.x[c.i] - (c.j >= 0 ? s.x[c.j] : c.cx);
    const double ly = s.y[c.i] - (c.j >= 0 ? s.y[c.j] : c.cy);
    exx -= c.fx * lx;
    exy -= c.fx * ly;
    eyx -= c.fy * lx;
    eyy -= c.fy * ly;
    boundary += c.j < 0;
  }
  ASSERT_GT(boundary, 60);
  CoarseGrainOptions o;
  FieldGrid g;
  g.x0 = -0.06;
  g.y0 = -0.06;
  g.cell = 0.003;
  g.nx = 240;
  g.ny = 150;
  o.grid = g;
  o.fields = kFieldStress;
  o.min_packing_fraction = 0.0;  // integrate everywhere, tails included
  const CoarseFields f = CoarseGrainer(o).Compute(s);
  double sxx = 0, sxy = 0, syx = 0, syy = 0;
  for (size_t k = 0; k < g.size(); ++k) {
    if (std::isnan(f.stress_xx[k])) continue;  // no grain mass at all (rho = 0)
    sxx += f.stress_xx[k];
    sxy += f.stress_xy[k];
    syx += f.stress_yx[k];
    syy += f.stress_yy[k];
  }
  const double a = g.cell * g.cell;
  // Cells with rho = 0 can still hold contact stress only beyond every grain's reach,
  // which branches (shorter than a diameter) never reach; the midpoint sum of the 1 cm
  // kernel on 3 mm cells is exact to ~1e-6.
  EXPECT_NEAR(sxx * a, exx, 1e-4 * std::fabs(exx));
  EXPECT_NEAR(syy * a, eyy, 1e-4 * std::fabs(eyy));
  EXPECT_NEAR(sxy * a, exy, 1e-4 * std::fabs(eyy));
  EXPECT_NEAR(syx * a, eyx, 1e-4 * std::fabs(eyy));
}

// The kinetic stress is -sum m v' (x) v' W about the local coarse velocity: zero for a
// uniform translation, and for velocities +-u along x (random signs) sigma_xx =
// -(sum m v v W - rho V V) = -rho (u^2 - V_x^2), sigma_yy = 0.
TEST(CoarseGrainTest, KineticStressIsTheVelocityFluctuation) {
  Snapshot s = Lattice();
  ImposeVelocity(&s, [](double, double, double* vx, double* vy) { *vx = 0.3, *vy = -0.2; });
  CoarseGrainOptions o;
  o.grid = ContainerGrid();
  o.fields = kFieldStress;
  s.contacts.push_back({0, 1, 0.0, 0.0, 0.0, 0.0});  // stress needs a contact list
  CoarseFields f = CoarseGrainer(o).Compute(s);
  const double scale = kHexPhi * kRhoG * 0.09;  // rho U^2
  ForCellsIn(f.grid, kInX0, kInX1, kInY0, kInY1, [&](size_t k) {
    EXPECT_NEAR(f.stress_xx[k], 0.0, 1e-12 * scale) << k;
    EXPECT_NEAR(f.stress_xy[k], 0.0, 1e-12 * scale) << k;
    EXPECT_NEAR(f.stress_yy[k], 0.0, 1e-12 * scale) << k;
  });
  std::mt19937_64 rng(9);
  const double u = 0.5;
  for (size_t k = 0; k < s.x.size(); ++k) {
    s.vx[k] = (rng() & 1) ? u : -u;
    s.vy[k] = 0.0;
  }
  f = CoarseGrainer(o).Compute(s);
  double ratio = 0.0;
  const int n = ForCellsIn(f.grid, kInX0, kInX1, kInY0, kInY1, [&](size_t k) {
    const double expect = -f.density[k] * (u * u - f.vx[k] * f.vx[k]);
    EXPECT_NEAR(f.stress_xx[k], expect, 1e-9 * f.density[k] * u * u) << k;
    EXPECT_NEAR(f.stress_yy[k], 0.0, 1e-12 * f.density[k] * u * u) << k;
    ratio += -f.stress_xx[k] / (f.density[k] * u * u);
  });
  // On average V_x^2 / u^2 = sum_i w_i^2 = A_cell int W^2 = A_cell / (4 pi w^2) for
  // normalised weights w_i (independent signs), A_cell = 2 sqrt(3) r^2 per grain: the
  // kernel averages ~15 grains. Over the ~4,000 correlated cells (~400 kernel areas) the
  // mean is within ~0.01 of that.
  const double expect_ratio = 1.0 - 2.0 * std::sqrt(3.0) * kR * kR / (4.0 * kPi * 4 * kR * kR);
  EXPECT_NEAR(ratio / n, expect_ratio, 0.02);
}

// Random polydisperse grains well inside the grid (more than the kernel's reach from
// its edges), so each kernel lies whole on the grid.
Snapshot RandomGrains(int n, uint64_t seed) {
  Snapshot s;
  s.container_width = 0.6;
  s.container_height = 0.3;
  s.grain_density = kRhoG;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(0.1, 0.5), uy(0.06, 0.22), ur(0.8 * kR, 1.2 * kR);
  for (int k = 0; k < n; ++k) {
    s.x.push_back(ux(rng));
    s.y.push_back(uy(rng));
    s.radius.push_back(ur(rng));
    s.mass.push_back(kRhoG * kPi * s.radius.back() * s.radius.back());
  }
  s.vx.assign(n, 0.0);
  s.vy.assign(n, 0.0);
  return s;
}

double MassOnGrid(const CoarseFields& f) {
  double sum = 0.0;
  for (double r : f.density) sum += r;
  return sum * f.grid.cell * f.grid.cell;
}

TEST(CoarseGrainTest, CoarseMassIntegratesToTheGrainsMass) {
  const Snapshot s = RandomGrains(1250, 3);
  double mass = 0.0;
  for (double m : s.mass) mass += m;
  for (KernelShape shape : {KernelShape::kGaussian, KernelShape::kLucy}) {
    CoarseGrainOptions o;
    o.kernel = shape;
    o.fields = kFieldDensity;
    const CoarseFields f = CoarseGrainer(o).Compute(s);
    // The kernels are normalised in the continuum; the 3 mm grid samples a 1 cm kernel
    // so finely that the midpoint sum errs by far less than 1e-4.
    EXPECT_NEAR(MassOnGrid(f), mass, 0.01 * mass) << static_cast<int>(shape);
    EXPECT_NEAR(MassOnGrid(f), mass, 1e-4 * mass) << static_cast<int>(shape);
  }
}

TEST(CoarseGrainTest, DefaultGridCoversTheContainer) {
  const Snapshot s = RandomGrains(10, 1);
  CoarseGrainOptions o;
  o.fields = kFieldDensity;
  const CoarseFields f = CoarseGrainer(o).Compute(s);
  EXPECT_EQ(f.grid.nx, 200);
  EXPECT_EQ(f.grid.ny, 100);
  EXPECT_DOUBLE_EQ(f.grid.cell, 0.003);
  EXPECT_TRUE(f.vx.empty());  // velocity was not asked for
  EXPECT_EQ(f.packing_fraction.size(), 20000u);
}

TEST(CoarseGrainTest, EmptyCellsAreNaN) {
  Snapshot s = Lattice();
  CoarseGrainOptions o;
  o.grid = ContainerGrid();
  o.fields = kFieldVelocity | kFieldPressure;
  const CoarseFields f = CoarseGrainer(o).Compute(EquilibriumHexBed(60, 24, kR, kRhoG, kG, 1));
  // 5 cm above the surface is beyond the kernel's 4 cm reach: no material at all.
  int i = 100, j = 0;
  ASSERT_TRUE(f.grid.Locate(0.3, s.free_surface + 0.05, &i, &j));
  const size_t k = f.grid.Index(i, j);
  EXPECT_EQ(f.packing_fraction[k], 0.0);
  EXPECT_TRUE(std::isnan(f.vx[k]));
  EXPECT_TRUE(std::isnan(f.pressure[k]));
}

TEST(CoarseGrainTest, TimeWindowAveragesTheKernelSums) {
  Snapshot a = Lattice(), b = Lattice();
  ImposeVelocity(&a, [](double, double, double* vx, double* vy) { *vx = 1.0, *vy = 0.0; });
  ImposeVelocity(&b, [](double, double, double* vx, double* vy) { *vx = 3.0, *vy = 1.0; });
  CoarseGrainOptions o;
  o.grid = ContainerGrid();
  o.fields = kFieldVelocity;
  o.velocity_from_displacement = false;  // the snapshots' own velocities, averaged
  const Snapshot* window[] = {&a, &b};
  const CoarseFields f = CoarseGrainer(o).ComputeAverage(window);
  EXPECT_EQ(f.snapshots, 2);
  const size_t k = f.grid.Index(100, 30);
  // Same grains, so the averaged momentum over the averaged density is the mean velocity.
  EXPECT_NEAR(f.vx[k], 2.0, 1e-12);
  EXPECT_NEAR(f.vy[k], 0.5, 1e-12);
}

// A window of snapshots of a bed whose grains move by `motion` (position at time t of a
// grain that starts at (x, y)), with the snapshots' velocities its time derivative.
std::vector<Snapshot> Window(
    const Snapshot& start, double span, int count,
    const std::function<void(double t, double x, double y, double* px, double* py, double* vx,
                             double* vy)>& motion) {
  std::vector<Snapshot> window;
  for (int k = 0; k < count; ++k) {
    const double t = span * k / (count - 1);
    Snapshot s = start;
    s.time = t;
    for (size_t g = 0; g < s.x.size(); ++g) {
      motion(t, start.x[g], start.y[g], &s.x[g], &s.y[g], &s.vx[g], &s.vy[g]);
    }
    window.push_back(std::move(s));
  }
  return window;
}

CoarseFields OverWindow(const std::vector<Snapshot>& window, bool from_displacement) {
  CoarseGrainOptions o;
  o.grid = ContainerGrid();
  o.fields = kFieldInertialNumber | kFieldVorticity;
  o.velocity_from_displacement = from_displacement;
  std::vector<const Snapshot*> pointers;
  for (const Snapshot& s : window) pointers.push_back(&s);
  return CoarseGrainer(o).ComputeAverage(pointers);
}

// A bed at rest whose grains rattle in their cages (zero-mean, 5 mm/s at ~1 kHz) and do
// not flow: from the snapshots' own velocities that reads as flow; from displacements
// over the window it is near zero, and the nearer the longer the window (a micron of
// rattling over T adds ~1 um / T to the velocity: I falls as 1 / T).
TEST(CoarseGrainTest, AVibratingBedAtRestHasNoInertialNumberOverAWindow) {
  const Snapshot bed = EquilibriumHexBed(60, 24, kR, kRhoG, kG, 1.0);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * kPi), frequency(700.0, 1300.0);
  std::vector<double> ax(bed.x.size()), ay(bed.x.size()), fx(bed.x.size()), fy(bed.x.size()),
      px(bed.x.size()), py(bed.x.size());
  for (size_t g = 0; g < bed.x.size(); ++g) {
    fx[g] = 2.0 * kPi * frequency(rng);
    fy[g] = 2.0 * kPi * frequency(rng);
    ax[g] = 5e-3 / fx[g];  // 5 mm/s velocity amplitude: a micron of motion
    ay[g] = 5e-3 / fy[g];
    px[g] = phase(rng);
    py[g] = phase(rng);
  }
  size_t g_of = 0;
  std::map<std::pair<double, double>, size_t> index;
  for (size_t g = 0; g < bed.x.size(); ++g) index[{bed.x[g], bed.y[g]}] = g;
  auto rattle = [&](double span) {
    return Window(
        bed, span, 5,
        [&](double t, double x, double y, double* px_, double* py_, double* vx, double* vy) {
          g_of = index.at({x, y});
          *px_ = x + ax[g_of] * (std::sin(fx[g_of] * t + px[g_of]) - std::sin(px[g_of]));
          *py_ = y + ay[g_of] * (std::sin(fy[g_of] * t + py[g_of]) - std::sin(py[g_of]));
          *vx = ax[g_of] * fx[g_of] * std::cos(fx[g_of] * t + px[g_of]);
          *vy = ay[g_of] * fy[g_of] * std::cos(fy[g_of] * t + py[g_of]);
        });
  };
  auto worst = [&](const CoarseFields& f) {
    double w = 0.0;
    const int n = ForCellsIn(f.grid, kInX0, kInX1, 0.05, bed.free_surface - 0.04,
                             [&](size_t k) { w = std::max(w, f.inertial_number[k]); });
    EXPECT_GT(n, 1000);
    return w;
  };
  const double instant = worst(OverWindow(rattle(0.02), false));
  const double short_window = worst(OverWindow(rattle(0.02), true));
  const double long_window = worst(OverWindow(rattle(0.2), true));
  RecordProperty("worst_instantaneous", testing::Sci(instant));
  RecordProperty("worst_over_20_ms", testing::Sci(short_window));
  RecordProperty("worst_over_200_ms", testing::Sci(long_window));
  EXPECT_GT(instant, 1e-3);       // the rattling, read as dense flow
  EXPECT_LT(short_window, 1e-4);  // quasi-static, ten times below the threshold
  EXPECT_LT(long_window, 1e-5);   // near zero
  EXPECT_NEAR(short_window / long_window, 10.0, 3.0);  // ~ 1 / T
}

// A simple shear over the window: each grain moves at gamma_dot (y - y0), so its
// displacement over the window is the flow, and the shear rate and inertial number are
// exact (I = gamma_dot d / sqrt(P / rho_g) with the window's pressure).
TEST(CoarseGrainTest, ASimpleShearOverAWindowHasItsExactInertialNumber) {
  const Snapshot bed = EquilibriumHexBed(60, 24, kR, kRhoG, kG, 1.0);
  const double rate = 0.5;  // 1/s: a slow shear, I ~ 1e-2 at 5 cm depth
  const std::vector<Snapshot> window =
      Window(bed, 0.01, 5,
             [&](double t, double x, double y, double* px, double* py, double* vx, double* vy) {
               *px = x + rate * (y - 0.1) * t;
               *py = y;
               *vx = rate * (y - 0.1);
               *vy = 0.0;
             });
  const CoarseFields f = OverWindow(window, true);
  const double d = 2.0 * kR;
  const int n = ForCellsIn(f.grid, kInX0, kInX1, 0.05, bed.free_surface - 0.04, [&](size_t k) {
    // The aliasing error of the lattice, as for the instantaneous shear (2 %).
    EXPECT_NEAR(f.shear_rate[k], rate, 0.02 * rate) << k;
    EXPECT_NEAR(f.inertial_number[k], rate * d / std::sqrt(f.pressure[k] / kRhoG),
                0.02 * f.inertial_number[k])
        << k;
  });
  EXPECT_GT(n, 1000);
}

// A rigid rotation over the window: the displacement is a rotation of each grain about a
// centre, whose gradient is (cos a - 1) I + sin a J: isotropic plus antisymmetric, no
// deviatoric strain, so no shear rate and no inertial number, however fast it turns.
TEST(CoarseGrainTest, ARigidRotationOverAWindowHasNoShearRate) {
  const Snapshot bed = EquilibriumHexBed(60, 24, kR, kRhoG, kG, 1.0);
  const double omega = 2.0, cx = 0.3, cy = 0.1;  // rad/s about (cx, cy)
  const std::vector<Snapshot> window =
      Window(bed, 0.02, 5,
             [&](double t, double x, double y, double* px, double* py, double* vx, double* vy) {
               const double c = std::cos(omega * t), s = std::sin(omega * t);
               *px = cx + c * (x - cx) - s * (y - cy);
               *py = cy + s * (x - cx) + c * (y - cy);
               *vx = -omega * (*py - cy);
               *vy = omega * (*px - cx);
             });
  const CoarseFields f = OverWindow(window, true);
  const int n = ForCellsIn(f.grid, kInX0, kInX1, 0.05, bed.free_surface - 0.04, [&](size_t k) {
    // 0.2 % of omega: the lattice's aliasing, as for the instantaneous rotation.
    EXPECT_LT(f.shear_rate[k], 2e-3 * omega) << k;
    EXPECT_NEAR(f.vorticity[k], 2.0 * std::sin(omega * 0.02) / 0.02, 4e-3 * omega) << k;
  });
  EXPECT_GT(n, 1000);
}

// Exact line integral of the untruncated 2D Gaussian along a segment (erf form).
double ExactBranchIntegral(double w, double px, double py, double ax, double ay, double bx,
                           double by) {
  const double lx = bx - ax, ly = by - ay, len = std::hypot(lx, ly);
  const double ux = lx / len, uy = ly / len;
  const double t = (px - ax) * ux + (py - ay) * uy;
  const double q = -(px - ax) * uy + (py - ay) * ux;
  const double s2w = std::sqrt(2.0) * w;
  return std::exp(-q * q / (2 * w * w)) / (2 * kPi * w * w * len) * w * std::sqrt(kPi / 2) *
         (std::erf(t / s2w) - std::erf((t - len) / s2w));
}

TEST(CoarseGrainTest, BranchQuadratureMatchesTheClosedForm) {
  CoarseGrainOptions o;
  const double w = 0.01;
  // Branches up to 2.4 r_max = 1.2 w long (two of the largest grains), at field points
  // up to 3 w away. The 3-point rule errs by < 3e-5 of the kernel's peak there (the
  // 2-point rule by 1.3e-3); the truncation at 4 w changes the kernel by
  // erf(4/sqrt 2)^-2 - 1 = 1.3e-4. 1e-3 relative, 1e-4 of the peak absolute bound both.
  const double cases[][6] = {{0.0, 0.0, 0.0, 0.0, 0.012, 0.0},
                             {0.006, 0.004, 0.0, 0.0, 0.012, 0.0},
                             {0.02, -0.01, 0.0, 0.0, 0.006, 0.01},
                             {-0.01, 0.025, 0.0, 0.0, -0.008, 0.004},
                             {0.03, 0.0, 0.0, 0.0, 0.006, 0.0}};
  for (const auto& c : cases) {
    const double exact = ExactBranchIntegral(w, c[0], c[1], c[2], c[3], c[4], c[5]);
    const double got = BranchKernelIntegral(o, w, c[0], c[1], c[2], c[3], c[4], c[5]);
    EXPECT_NEAR(got, exact, 1e-3 * exact + 1e-4 / (2 * kPi * w * w)) << c[0] << " " << c[1];
  }
}

TEST(CoarseGrainTest, BadInputIsRefusedWithTheReason) {
  EXPECT_THAT(
      [] {
        CoarseGrainOptions o;
        o.cutoff = 0.5;
        CoarseGrainer g(o);
      },
      ::testing::ThrowsMessage<InputError>(HasSubstr("cut-off")));
  EXPECT_THAT(
      [] {
        CoarseGrainOptions o;
        o.min_packing_fraction = 1.5;
        CoarseGrainer g(o);
      },
      ::testing::ThrowsMessage<InputError>(HasSubstr("minimum packing")));
  CoarseGrainer grainer;
  Snapshot empty;
  empty.container_width = 0.6;
  empty.container_height = 0.3;
  EXPECT_THAT([&] { grainer.Compute(empty); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("no grains")));
  Snapshot s = RandomGrains(10, 2);
  s.mass.pop_back();
  EXPECT_THAT([&] { grainer.Compute(s); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("disagree in size")));
  s = RandomGrains(10, 2);
  EXPECT_THAT([&] { grainer.Compute(s); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("no contacts")));
  s.contacts.push_back({0, 42, 1.0, 0.0, 0.0, 0.0});
  EXPECT_THAT([&] { grainer.Compute(s); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("names grain")));
  s = RandomGrains(10, 2);
  s.x[3] = std::nan("");
  EXPECT_THAT([&] { grainer.Compute(s); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("not finite")));
  s = RandomGrains(10, 2);
  s.container_width = 0.0;
  CoarseGrainOptions density_only;
  density_only.fields = kFieldDensity;
  EXPECT_THAT([&] { CoarseGrainer(density_only).Compute(s); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("container")));
}

}  // namespace
}  // namespace furrow
