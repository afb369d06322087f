#include "engine/analysis/shear_band.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "engine/errors.h"
#include "engine/units.h"
#include "tests/analysis/synthetic.h"

namespace furrow {
namespace {

using ::testing::HasSubstr;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kSurface = 0.2;  // m, undisturbed free surface

// The paper's plate: lower edge 8 cm below the surface, at angle A.
PlatePose Plate(double a_deg) {
  return MakePlatePose(a_deg * kDeg, 0.2, kSurface - 0.08, 0.18, 0.002);
}

// A synthetic shear-rate field on the default 200 x 100 grid of 3 mm cells: background
// 1/s, a band of 8/s (Gaussian profile, standard deviation one grain diameter, 1 cm)
// along the line at theta from the lower edge, an equally strong layer along the plate's
// face, a hot spot of 20/s at the edge itself, 20 % multiplicative noise, and no material
// (NaN) above the surface and behind the plate.
CoarseFields BandField(double theta_deg, double a_deg, double band_amplitude, uint64_t seed) {
  CoarseFields f;
  f.grid.cell = 0.003;
  f.grid.nx = 200;
  f.grid.ny = 100;
  f.mean_diameter = 0.01;
  f.computed = kFieldShearRate;
  f.shear_rate.assign(f.grid.size(), std::numeric_limits<double>::quiet_NaN());
  const PlatePose p = Plate(a_deg);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> noise(0.8, 1.2);
  const double t = theta_deg * kDeg, a = a_deg * kDeg, sigma = 0.01;
  for (int j = 0; j < f.grid.ny; ++j) {
    for (int i = 0; i < f.grid.nx; ++i) {
      const double x = f.grid.CellX(i) - p.lower_x, y = f.grid.CellY(j) - p.lower_y;
      if (f.grid.CellY(j) > kSurface) continue;
      // Behind the face (the side the plate comes from): no grains of the wedge.
      if (x * std::sin(a) - y * std::cos(a) < 0.0 && y > 0.0) continue;
      double v = 1.0;
      const double band = -x * std::sin(t) + y * std::cos(t);  // distance across the band
      if (x * std::cos(t) + y * std::sin(t) > 0.0)
        v += band_amplitude * std::exp(-band * band / (2 * sigma * sigma));
      const double face = x * std::sin(a) - y * std::cos(a);
      if (x * std::cos(a) + y * std::sin(a) > 0.0)
        v += 8.0 * std::exp(-face * face / (2 * sigma * sigma));
      v += 20.0 * std::exp(-(x * x + y * y) / (2 * sigma * sigma));
      f.shear_rate[f.grid.Index(i, j)] = v * noise(rng);
    }
  }
  return f;
}

TEST(ShearBandTest, FindsASyntheticBandWithinOneDegree) {
  // The band angles of Eq. (5) for the paper's cases lie between ~10 and ~30 deg.
  for (double a : {30.0, 45.0, 60.0, 90.0}) {
    for (double theta : {10.0, 17.5, 24.0}) {
      if (theta > a - 8.0) continue;  // a band that close to the face is not resolved
      const CoarseFields f = BandField(theta, a, 8.0, 42);
      const ShearBand b = FindShearBand(f, Plate(a), kSurface);
      ASSERT_TRUE(b.found) << b.message << " A " << a << " theta " << theta;
      // The line mean is a smooth function of angle peaking at the band; the noise (20 %
      // per cell, averaged over a line) and the face layer and hot spot pull it by up to
      // 0.5 deg (measured: A = 90, theta = 24), inside the 1 degree.
      EXPECT_NEAR(Degrees(b.angle), theta, 1.0) << "A " << a << " theta " << theta;
      EXPECT_NEAR(b.surface_x, 0.2 + 0.08 / std::tan(b.angle), 1e-12);
      EXPECT_EQ(b.surface_y, kSurface);
      EXPECT_GE(b.contrast, ShearBandOptions().min_contrast);
      // A line delta off the band leaves it linearly with distance, so its mean falls
      // only as ~ 1/delta: the peak is broad (~5-15 deg at half height here) and its half
      // height may lie outside the scan (NaN). Positive when measured.
      if (!std::isnan(b.half_width)) {
        EXPECT_GT(b.half_width, 1.0 * kDeg);
      }
    }
  }
}

// End to end on grains: a hexagonal bed (surface at ~0.21 m) with the wedge of the model
// moving as a rigid block up a band at theta (velocity 0.1 m/s along it), the bed below
// the band at rest, grains behind the plate moving with it (0.1 m/s along x) and none
// where the plate is. Coarse-grained with the defaults, the shear rate peaks on the
// band (smeared over ~ 2 kernel widths) and along the face; the band is found within the
// issue's 1 degree (measured errors up to 0.3 deg).
// The sliding wedge's grains, with random velocity noise of the given amplitude (m/s,
// uniform per component) on every grain: a coarse-grained field whose noise is
// correlated over the kernel, as a real run's is.
CoarseFields SlidingWedge(double a, double theta, double noise, uint64_t seed, PlatePose* plate,
                          double* surface_out) {
  Snapshot s = testing::HexLattice(60, 24, 0.005, 2550.0);
  const double surface = s.free_surface;
  *surface_out = surface;
  const PlatePose p = MakePlatePose(a * kDeg, 0.2, surface - 0.08, 0.15, 0.002);
  *plate = p;
  const double ux = std::cos(a * kDeg), uy = std::sin(a * kDeg);
  const double t = theta * kDeg, v = 0.1;
  Snapshot kept = s;
  kept.x.clear(), kept.y.clear(), kept.radius.clear(), kept.mass.clear();
  kept.vx.clear(), kept.vy.clear();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-noise, noise);
  for (size_t k = 0; k < s.x.size(); ++k) {
    const double x = s.x[k] - p.lower_x, y = s.y[k] - p.lower_y;
    const double along = x * ux + y * uy, across = x * uy - y * ux;              // + in front
    if (along > -0.005 && along < 0.155 && std::fabs(across) < 0.007) continue;  // plate
    double vx = 0.0, vy = 0.0;
    if (across > 0.0 && x * std::sin(t) - y * std::cos(t) < 0.0) {
      vx = v * std::cos(t);  // the wedge slides up the band
      vy = v * std::sin(t);
    } else if (across < 0.0 && y > -0.005) {
      vx = v;  // carried along behind the plate
    }
    kept.x.push_back(s.x[k]);
    kept.y.push_back(s.y[k]);
    kept.radius.push_back(s.radius[k]);
    kept.mass.push_back(s.mass[k]);
    kept.vx.push_back(vx + jitter(rng));
    kept.vy.push_back(vy + jitter(rng));
  }
  CoarseGrainOptions o;
  o.fields = kFieldShearRate;
  return CoarseGrainer(o).Compute(kept);
}

// The band's standard error says how far its angle scatters with the noise: over noisy
// copies of one sliding wedge the reported error covers the spread of the fitted angles
// without overstating it more than threefold (measured: 1.9x; the residuals hold the
// ridge's own bend near the edge as well as the noise, so the error is conservative),
// and their mean is on the truth.
TEST(ShearBandTest, TheAnglesStandardErrorMatchesItsScatter) {
  for (double a : {45.0, 60.0}) {
    const double theta = 20.0;
    std::vector<double> angles, sigmas;
    for (uint64_t seed = 1; seed <= 20; ++seed) {
      PlatePose p;
      double surface = 0.0;
      const CoarseFields f = SlidingWedge(a, theta, 0.03, seed, &p, &surface);
      const ShearBand b = FindShearBand(f, p, surface);
      ASSERT_TRUE(b.found) << b.message;
      ASSERT_TRUE(std::isfinite(b.angle_sigma)) << b.ridge_points << " ridge points";
      angles.push_back(Degrees(b.angle));
      sigmas.push_back(Degrees(b.angle_sigma));
    }
    double mean = 0.0, mean_sigma = 0.0;
    for (size_t k = 0; k < angles.size(); ++k) {
      mean += angles[k] / angles.size();
      mean_sigma += sigmas[k] / sigmas.size();
    }
    double var = 0.0;
    for (double v : angles) var += (v - mean) * (v - mean) / (angles.size() - 1);
    const double spread = std::sqrt(var);
    SCOPED_TRACE(a);
    RecordProperty("spread_deg_" + std::to_string(int(a)), std::to_string(spread));
    RecordProperty("sigma_deg_" + std::to_string(int(a)), std::to_string(mean_sigma));
    RecordProperty("mean_deg_" + std::to_string(int(a)), std::to_string(mean));
    EXPECT_GT(mean_sigma, spread);
    EXPECT_LT(mean_sigma, 3.0 * spread);
    EXPECT_NEAR(mean, theta, 1.0);  // the bound
  }
}

TEST(ShearBandTest, FindsTheBandOfASlidingWedgeOfGrains) {
  for (double a : {45.0, 60.0}) {
    for (double theta : {15.0, 20.0, 25.0}) {
      Snapshot s = testing::HexLattice(60, 24, 0.005, 2550.0);
      const double surface = s.free_surface;
      const PlatePose p = MakePlatePose(a * kDeg, 0.2, surface - 0.08, 0.15, 0.002);
      const double ux = std::cos(a * kDeg), uy = std::sin(a * kDeg);
      const double t = theta * kDeg, v = 0.1;
      Snapshot kept = s;
      kept.x.clear(), kept.y.clear(), kept.radius.clear(), kept.mass.clear();
      kept.vx.clear(), kept.vy.clear();
      for (size_t k = 0; k < s.x.size(); ++k) {
        const double x = s.x[k] - p.lower_x, y = s.y[k] - p.lower_y;
        const double along = x * ux + y * uy, across = x * uy - y * ux;              // + in front
        if (along > -0.005 && along < 0.155 && std::fabs(across) < 0.007) continue;  // plate
        double vx = 0.0, vy = 0.0;
        if (across > 0.0 && x * std::sin(t) - y * std::cos(t) < 0.0) {
          vx = v * std::cos(t);  // the wedge slides up the band
          vy = v * std::sin(t);
        } else if (across < 0.0 && y > -0.005) {
          vx = v;  // carried along behind the plate
        }
        kept.x.push_back(s.x[k]);
        kept.y.push_back(s.y[k]);
        kept.radius.push_back(s.radius[k]);
        kept.mass.push_back(s.mass[k]);
        kept.vx.push_back(vx);
        kept.vy.push_back(vy);
      }
      CoarseGrainOptions o;
      o.fields = kFieldShearRate;
      const CoarseFields f = CoarseGrainer(o).Compute(kept);
      const ShearBand b = FindShearBand(f, p, surface);
      ASSERT_TRUE(b.found) << b.message << " A " << a << " theta " << theta;
      EXPECT_NEAR(Degrees(b.angle), theta, 1.0) << "A " << a;
    }
  }
}

TEST(ShearBandTest, SaysWhenThereIsNoBand) {
  // Only background, the face layer and the edge's hot spot: nothing stands out.
  const CoarseFields f = BandField(17.5, 45.0, 0.0, 1);
  const ShearBand b = FindShearBand(f, Plate(45.0), kSurface);
  EXPECT_FALSE(b.found);
  EXPECT_THAT(b.message, HasSubstr("no shear band"));
}

TEST(ShearBandTest, SaysWhenTheBandIsTooCloseToTheFace) {
  // At 38 deg, 7 deg from a 45 deg face: lines that steep run within one kernel width of
  // the face for more than half their length, so none is measured there (the last one
  // is ~35 deg) and the best measured line lies at the end of the range: not a peak.
  const CoarseFields f = BandField(38.0, 45.0, 8.0, 1);
  const ShearBand b = FindShearBand(f, Plate(45.0), kSurface);
  EXPECT_FALSE(b.found);
  EXPECT_THAT(b.message, HasSubstr("end of the measurable lines"));
}

TEST(ShearBandTest, SaysWhenTheFieldIsEmpty) {
  CoarseFields f = BandField(17.5, 45.0, 8.0, 1);
  for (double& v : f.shear_rate) v = std::numeric_limits<double>::quiet_NaN();
  const ShearBand b = FindShearBand(f, Plate(45.0), kSurface);
  EXPECT_FALSE(b.found);
  EXPECT_THAT(b.message, HasSubstr("cross enough material"));
}

TEST(ShearBandTest, RefusesMissingShearRateAndBadGeometry) {
  CoarseFields none;
  EXPECT_THROW(FindShearBand(none, Plate(45.0), kSurface), InputError);
  const CoarseFields f = BandField(17.5, 45.0, 8.0, 1);
  EXPECT_THROW(FindShearBand(f, Plate(45.0), 0.05), InputError);
  PlatePose dot;
  EXPECT_THROW(FindShearBand(f, dot, kSurface), InputError);
}

}  // namespace
}  // namespace furrow
