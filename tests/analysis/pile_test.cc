#include "engine/analysis/pile.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "engine/errors.h"
#include "engine/units.h"

namespace furrow {
namespace {

using ::testing::HasSubstr;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kR = 0.005;
constexpr double kSurface = 0.15;  // m, undisturbed surface
constexpr double kRhoG = 2550.0;

void AddGrain(Snapshot* s, double x, double y, double r = kR) {
  s->x.push_back(x);
  s->y.push_back(y);
  s->radius.push_back(r);
  s->mass.push_back(kRhoG * kPi * r * r);
}

// A plate at 45 deg with its lower edge 8 cm below the surface at x = 0.2 m.
PlatePose Plate45() { return MakePlatePose(45 * kDeg, 0.2, kSurface - 0.08, 0.2, 0.002); }

// A synthetic heap against the plate: apex at height h above the surface on the face,
// front slope at alpha down to the toe, flat beyond. A layer of touching grains lies on
// the surface (centres one radius below it, plus uniform vertical jitter of +-jitter),
// a hexagonal lattice fills the bed below, a diameter clear of that layer; grains on
// the plate's back side too (which the front profile must ignore).
Snapshot Heap(double h, double alpha, double jitter, uint64_t seed) {
  Snapshot s;
  s.container_width = 0.6;
  s.container_height = 0.3;
  s.grain_density = kRhoG;
  s.free_surface = kSurface;
  s.has_plate = true;
  s.plate = Plate45();
  const double apex_x = s.plate.lower_x + (kSurface + h - s.plate.lower_y) / std::tan(45 * kDeg);
  const double toe_x = apex_x + h / std::tan(alpha);
  auto top = [&](double x) {
    if (x < apex_x) return kSurface + h;
    if (x < toe_x) return kSurface + h - (x - apex_x) * std::tan(alpha);
    return kSurface;
  };
  auto front = [&](double x, double y) {
    return (x - s.plate.lower_x) * std::sin(45 * kDeg) -
           (y - s.plate.lower_y) * std::cos(45 * kDeg);
  };
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  // Surface layer along the slope (touching along it) and along the flat.
  for (double x = apex_x + kR; x < toe_x; x += 2 * kR * std::cos(alpha))
    AddGrain(&s, x, top(x) - kR / std::cos(alpha) + u(rng));
  for (double x = toe_x + kR; x < 0.6 - kR; x += 2 * kR) AddGrain(&s, x, kSurface - kR + u(rng));
  // Lattice below, in front of the face, a diameter under the surface layer; and behind
  // the plate a flat bed up to the surface.
  for (int k = 0; k < 40; ++k) {
    for (int c = 0; c < 60; ++c) {
      const double x = kR + 2 * kR * c + (k % 2 ? kR : 0.0), y = kR + k * std::sqrt(3.0) * kR;
      if (front(x, y) > kR) {
        if (y + kR <= top(x) - 2 * kR) AddGrain(&s, x, y);
      } else if (front(x, y) < -kR - 0.002 && y + kR <= kSurface) {
        AddGrain(&s, x, y);
      }
    }
  }
  // A grain lying on the plate's back, above the pile's apex: not part of the pile.
  AddGrain(&s, s.plate.lower_x + 0.15, s.plate.lower_y + 0.15 + 0.01);
  return s;
}

TEST(PileTest, SyntheticHeapHasItsReposeAngle) {
  for (double alpha : {20.0, 25.0, 32.0}) {
    // Exact surface: the top grains' centres lie r / cos(alpha) below the slope line, so
    // their tops y + r lie on a parallel line r (1 / cos(alpha) - 1) below it, and the fit
    // goes through the top grains' own x: the slope is exact to rounding.
    {
      const Snapshot s = Heap(0.05, alpha * kDeg, 0.0, 1);
      const PileAnalysis a = AnalysePile(s, std::nan(""));
      ASSERT_TRUE(a.has_repose) << a.message;
      EXPECT_NEAR(Degrees(a.repose), alpha, 1e-6);
      EXPECT_GE(a.fit_points, 4);
    }
    // Jitter of +-0.5 mm on the top layer: ~7 points over ~6 cm give a slope error of
    // ~0.3 deg (1 sigma), so the 1 deg is > 3 sigma. (A real DEM surface is
    // rougher, ~ one radius: average alpha_r over snapshots.)
    const Snapshot s = Heap(0.05, alpha * kDeg, 0.0005, 2);
    const PileAnalysis a = AnalysePile(s, std::nan(""));
    ASSERT_TRUE(a.has_repose) << a.message;
    EXPECT_NEAR(Degrees(a.repose), alpha, 1.0);
    // The apex grain sits a radius ahead of the apex, its top r (1 / cos - 1) under the
    // line: h = 0.05 - r tan(alpha) - r (1 / cos(alpha) - 1), +- the 0.5 mm jitter.
    const double t = alpha * kDeg;
    EXPECT_NEAR(a.height, 0.05 - kR * std::tan(t) - kR * (1.0 / std::cos(t) - 1.0), 0.0005);
    // The toe of the fitted slope: h / tan(alpha) ahead of the apex, to ~ a diameter.
    const double apex_x = 0.2 + 0.13;
    EXPECT_NEAR(a.toe_x, apex_x + 0.05 / std::tan(alpha * kDeg), 0.01);
  }
}

// The repose angle's standard error (from the slope fit's scatter) matches how far the
// angle scatters over rough copies of one heap; averaging the profile over a window of
// snapshots (five rough copies, the plate not moving) shrinks both, as sqrt(5) would.
TEST(PileTest, TheReposeAnglesErrorMatchesItsScatterAndAveragingShrinksIt) {
  const double alpha = 25.0, jitter = 0.002;  // a rough surface: +-2 mm, ~ half a radius
  auto spread_and_sigma = [&](int window) {
    std::vector<double> angles, sigmas;
    for (uint64_t seed = 1; seed <= 40; ++seed) {
      std::vector<Snapshot> copies;
      for (int k = 0; k < window; ++k) {
        copies.push_back(Heap(0.05, alpha * kDeg, jitter, 100 * seed + k));
      }
      std::vector<const Snapshot*> pointers;
      for (const Snapshot& c : copies) pointers.push_back(&c);
      const PileAnalysis a = AnalysePile(pointers, std::nan(""));
      EXPECT_TRUE(a.has_repose) << a.message;
      if (!a.has_repose) continue;
      angles.push_back(Degrees(a.repose));
      sigmas.push_back(Degrees(a.repose_sigma));
    }
    double mean = 0.0, mean_sigma = 0.0, var = 0.0;
    for (size_t k = 0; k < angles.size(); ++k) {
      mean += angles[k] / angles.size();
      mean_sigma += sigmas[k] / sigmas.size();
    }
    for (double v : angles) var += (v - mean) * (v - mean) / (angles.size() - 1);
    return std::array<double, 3>{std::sqrt(var), mean_sigma, mean};
  };
  const auto [spread1, sigma1, mean1] = spread_and_sigma(1);
  const auto [spread5, sigma5, mean5] = spread_and_sigma(5);
  RecordProperty("spread1", std::to_string(spread1));
  RecordProperty("sigma1", std::to_string(sigma1));
  RecordProperty("spread5", std::to_string(spread5));
  RecordProperty("sigma5", std::to_string(sigma5));
  for (auto [spread, sigma] : {std::pair{spread1, sigma1}, {spread5, sigma5}}) {
    EXPECT_GT(sigma, 0.5 * spread);
    EXPECT_LT(sigma, 2.0 * spread);
  }
  EXPECT_LT(spread5, 0.7 * spread1);  // sqrt(5) would be 0.45
  EXPECT_NEAR(mean1, alpha, 1.0);
  EXPECT_NEAR(mean5, alpha, 1.0);
}

TEST(PileTest, FlatBedHasNoPile) {
  const Snapshot s = Heap(0.0, 25 * kDeg, 0.0, 1);
  const PileAnalysis a = AnalysePile(s, std::nan(""));
  EXPECT_FALSE(a.has_repose);
  EXPECT_THAT(a.message, HasSubstr("below the"));
  EXPECT_NEAR(a.height, 0.0, 1e-9);
  EXPECT_EQ(a.pile_mass, 0.0);
}

TEST(PileTest, ProfileIsTheHighestGrainTopPerColumn) {
  Snapshot s;
  s.container_width = 0.03;
  AddGrain(&s, 0.004, 0.1);
  AddGrain(&s, 0.006, 0.12, 0.004);
  AddGrain(&s, 0.025, 0.05);
  const SurfaceProfile p = FreeSurfaceProfile(s, 0.01);
  ASSERT_EQ(p.height.size(), 3u);
  EXPECT_DOUBLE_EQ(p.height[0], 0.124);
  EXPECT_DOUBLE_EQ(p.top_x[0], 0.006);
  EXPECT_TRUE(std::isnan(p.height[1]));
  EXPECT_DOUBLE_EQ(p.height[2], 0.055);
}

// Five grains placed by hand around a plate at 45 deg (lower edge (0.2, 0.07), surface
// 0.15) and a band at 20 deg from the lower edge:
//   a (0.33, 0.17): in front of the face, above the surface          -> pile and wedge
//   b (0.30, 0.12): in front, below the surface, above the band line  -> wedge
//       (band height at x = 0.30: 0.07 + 0.1 tan 20 = 0.1064 < 0.12)
//   c (0.30, 0.09): in front, below the band line (0.1064)            -> neither
//   d (0.15, 0.16): behind the face                                   -> neither
//   e (0.50, 0.16): far ahead but above the surface                   -> pile and wedge
TEST(PileTest, WedgeMassCountsTheGrainsBetweenFaceBandAndSurface) {
  Snapshot s;
  s.container_width = 0.6;
  s.free_surface = kSurface;
  s.has_plate = true;
  s.plate = Plate45();
  s.drag = 30.0;
  s.lift = 20.0;
  const double xs[] = {0.33, 0.30, 0.30, 0.15, 0.50}, ys[] = {0.17, 0.12, 0.09, 0.16, 0.16};
  const double masses[] = {1.0, 2.0, 4.0, 8.0, 16.0};
  for (int k = 0; k < 5; ++k) {
    AddGrain(&s, xs[k], ys[k]);
    s.mass.back() = masses[k];
  }
  const double g = 9.81;
  PileAnalysis a = AnalysePile(s, 20 * kDeg, g);
  EXPECT_DOUBLE_EQ(a.pile_mass, 1.0 + 16.0);
  EXPECT_DOUBLE_EQ(a.wedge_mass, 1.0 + 2.0 + 16.0);
  EXPECT_EQ(a.wedge_grains, 3);
  EXPECT_NEAR(a.log_drag_ratio, std::log(30.0 / (19.0 * g)), 1e-12);
  EXPECT_NEAR(a.log_lift_ratio, std::log(20.0 / (19.0 * g)), 1e-12);
  EXPECT_NEAR(a.log_force_ratio, std::log(std::hypot(30.0, 20.0) / (19.0 * g)), 1e-12);
  // Without a band: the pile alone.
  a = AnalysePile(s, std::nan(""), g);
  EXPECT_DOUBLE_EQ(a.wedge_mass, 17.0);
  // Negative lift (a plate pulled down) has no log.
  s.lift = -5.0;
  EXPECT_TRUE(std::isnan(AnalysePile(s, 20 * kDeg, g).log_lift_ratio));
}

TEST(PileTest, BadInputIsRefused) {
  Snapshot s;
  EXPECT_THROW(AnalysePile(s, 0.3), InputError);
  s = Heap(0.05, 25 * kDeg, 0.0, 1);
  s.free_surface = 0.0;
  EXPECT_THAT([&] { AnalysePile(s, 0.3); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("undisturbed surface")));
  s = Heap(0.05, 25 * kDeg, 0.0, 1);
  s.plate.length = 0.0;
  EXPECT_THAT([&] { AnalysePile(s, 0.3); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("zero length")));
}

}  // namespace
}  // namespace furrow
