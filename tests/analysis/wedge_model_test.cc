#include "engine/analysis/wedge_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include "engine/errors.h"

namespace furrow {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

WedgeModelParams Case45() {
  WedgeModelParams p;
  p.angle = 45 * kDeg;
  p.depth = 0.08;
  p.repose = 25 * kDeg;
  p.friction_angle = 12 * kDeg;
  p.bulk_density = 0.84 * 2550.0;  // 2142 kg/m^3
  p.gravity = 9.81;
  return p;
}

// Hand computation, A = 45 deg, Z = 0.08 m, alpha_r = 25 deg, phi_d = 12 deg,
// rho* = 2142 kg/m^3, g = 9.81 m/s^2, at x = 0.06 m (values to 7 digits, so 1e-6
// relative is the rounding of the hand values):
//   cot A + cot alpha_r = 1 + 2.144507 = 3.144507
//   Eq. (3): h = sqrt(2 * 0.06 * 0.08 / 3.144507) = sqrt(3.052943e-3) = 0.05525344 m
//   Eq. (4): S = 0.05525344 / 2 * (0.05525344 + 0.08) * 3.144507 = 0.01174979 m^2
//   Eq. (5): tan theta = 0.08 / (0.05525344 * 3.144507 + 0.08 * 1) = 0.08 / 0.2537448
//            = 0.3152773, theta = 17.49888 deg
//   W = S rho* g = 0.01174979 * 2142 * 9.81 = 246.8986 N/m
//   mu = tan 12 deg = 0.2125566
//   numerator sin theta + mu cos theta = 0.3006749 + 0.2125566 * 0.9537369 = 0.5034073
//   derived bracket: sin A (cos theta - mu sin theta) - cos A * numerator
//     = 0.7071068 * (0.9537369 - 0.06391032) - 0.7071068 * 0.5034073 = 0.2732278
//   printed bracket: 0.7071068 * (0.9537369 + 0.06391032) - 0.7071068 * 0.5034073 = 0.3636145
//   Eq. (6) derived: F = 246.8986 * 0.5034073 / 0.2732278 = 454.8971 N/m
//           printed: F = 246.8986 * 0.5034073 / 0.3636145 = 341.8196 N/m
//   Eqs. (7), (8): drag = lift = F / sqrt 2 = 321.6609 N/m (derived)
TEST(WedgeModelTest, ReproducesTheHandComputationInBothForms) {
  WedgeModelParams p = Case45();
  const WedgePoint w = EvaluateWedge(p, 0.06);
  EXPECT_NEAR(w.h, 0.05525344, 1e-6 * 0.05525344);
  EXPECT_NEAR(w.area, 0.01174979, 1e-6 * 0.01174979);
  EXPECT_NEAR(w.theta / kDeg, 17.49888, 1e-6 * 17.49888);
  EXPECT_NEAR(w.force, 454.8971, 1e-6 * 454.8971);
  EXPECT_NEAR(w.drag, 321.6609, 1e-6 * 321.6609);
  EXPECT_NEAR(w.lift, 321.6609, 1e-6 * 321.6609);
  p.form = WedgeForm::kPrinted;
  EXPECT_NEAR(TotalForce(p, 0.06), 341.8196, 1e-6 * 341.8196);
}

TEST(WedgeModelTest, DerivedFormIsTheClosedFormOfTheEquilibrium) {
  // F = W sin(theta + phi_d) / sin(A - theta - phi_d), an independent form of the same
  // balance, over angles, frictions and displacements (exact up to rounding).
  for (double a : {30.0, 45.0, 60.0, 90.0, 120.0}) {
    for (double phi : {5.0, 12.0, 20.0}) {
      for (double x : {0.03, 0.06, 0.1}) {
        WedgeModelParams p = Case45();
        p.angle = a * kDeg;
        p.friction_angle = phi * kDeg;
        const double t = BandAngle(p, x), w = WedgeArea(p, x) * p.bulk_density * p.gravity;
        const double d = std::sin(p.angle - t - p.friction_angle);
        const double f = TotalForce(p, x);
        if (d <= 0.0) {
          EXPECT_TRUE(std::isnan(f)) << a << " " << phi << " " << x;
          continue;
        }
        EXPECT_NEAR(f, w * std::sin(t + p.friction_angle) / d, 1e-12 * f) << a << " " << phi;
      }
    }
  }
}

// At A = 90 deg the derived Eq. (6) must be the paper's Eq. (1),
// F = m g (sin theta + mu cos theta) / (cos theta - mu sin theta), with m = S rho*; the
// printed Eq. (6) is not (it has cos theta + mu sin theta below).
TEST(WedgeModelTest, VerticalPlateReducesToEquationOne) {
  WedgeModelParams p = Case45();
  p.angle = 90 * kDeg;
  for (double x : {0.02, 0.05, 0.1}) {
    const double t = BandAngle(p, x), mu = std::tan(p.friction_angle);
    const double m = WedgeArea(p, x) * p.bulk_density;
    const double eq1 =
        m * p.gravity * (std::sin(t) + mu * std::cos(t)) / (std::cos(t) - mu * std::sin(t));
    p.form = WedgeForm::kDerived;
    EXPECT_NEAR(TotalForce(p, x), eq1, 1e-12 * eq1);
    p.form = WedgeForm::kPrinted;
    EXPECT_LT(TotalForce(p, x), 0.9 * eq1);
    // At A = 90 the geometry is the plain one: h = sqrt(2 x Z tan alpha_r) and
    // tan theta = Z / (h cot alpha_r).
    EXPECT_NEAR(PileHeight(p, x), std::sqrt(2 * x * p.depth * std::tan(p.repose)), 1e-12);
    EXPECT_NEAR(std::tan(t), p.depth / (PileHeight(p, x) / std::tan(p.repose)), 1e-9);
  }
}

TEST(WedgeModelTest, PileHoldsTheSweptArea) {
  // The pile triangle h^2 (cot A + cot alpha_r) / 2 is the area x Z the plate swept.
  const WedgeModelParams p = Case45();
  for (double x : {0.01, 0.05, 0.12}) {
    const double h = PileHeight(p, x);
    EXPECT_NEAR(0.5 * h * h * (1.0 + 1.0 / std::tan(p.repose)), x * p.depth, 1e-15);
  }
  EXPECT_EQ(TotalForce(p, 0.0), 0.0);
}

TEST(WedgeModelTest, LockedWedgeHasNoForce) {
  // Early on theta is close to A, so theta + phi_d >= A: no sliding wedge, no answer.
  const WedgeModelParams p = Case45();
  EXPECT_TRUE(std::isnan(TotalForce(p, 0.002)));
  EXPECT_TRUE(std::isfinite(TotalForce(p, 0.01)));
}

TEST(WedgeModelTest, CurveAndCsv) {
  const std::vector<WedgePoint> curve = WedgeModelCurve(Case45(), 0.1, 11);
  ASSERT_EQ(curve.size(), 11u);
  EXPECT_EQ(curve.front().x, 0.0);
  EXPECT_EQ(curve.back().x, 0.1);
  EXPECT_NEAR(curve[6].force, 454.8971, 1e-6 * 454.8971);  // x = 0.06
  const std::string csv = FormatWedgeCurveCsv(curve);
  EXPECT_THAT(csv, StartsWith("x_m,h_m,S_m2,theta_deg,F_N,drag_N,lift_N\n"));
  std::istringstream in(csv);
  std::string line;
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 12);
  EXPECT_THAT(csv, HasSubstr("0.06,0.0552534422,0.0117497933,17.4988831,454.897143,"));
}

TEST(WedgeModelTest, BadParametersAreRefused) {
  WedgeModelParams p = Case45();
  p.angle = 190 * kDeg;
  EXPECT_THAT([&] { ValidateWedgeModel(p); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("angle A")));
  p = Case45();
  p.depth = -1.0;
  EXPECT_THAT([&] { WedgeModelCurve(p, 0.1); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("depth Z")));
  p = Case45();
  p.repose = 95 * kDeg;
  EXPECT_THAT([&] { ValidateWedgeModel(p); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("repose")));
  p = Case45();
  p.angle = 170 * kDeg;  // cot 170 + cot 25 < 0
  EXPECT_THAT([&] { ValidateWedgeModel(p); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("no pile")));
  EXPECT_THAT([&] { WedgeModelCurve(Case45(), 0.0); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("travel")));
}

TEST(WedgeModelTest, PassiveWedgeAngleIsCoulombs) {
  constexpr double kPi = std::numbers::pi;
  // theta0 = 45 deg - phi / 2: frictionless 45 deg, phi = 30 deg gives 30 deg.
  EXPECT_NEAR(PassiveWedgeAngle(0.0), kPi / 4.0, 1e-12);
  EXPECT_NEAR(PassiveWedgeAngle(std::tan(kPi / 6.0)), kPi / 6.0, 1e-12);
  // Reach Z / tan(theta0): Z at 45 deg, Z sqrt(3) at 30 deg; the paper's mu = 0.46 gives
  // phi = 24.70 deg, theta0 = 32.65 deg, tan(theta0) = 0.6407.
  EXPECT_NEAR(PassiveWedgeReach(0.08, 0.0), 0.08, 1e-12);
  EXPECT_NEAR(PassiveWedgeReach(0.08, std::tan(kPi / 6.0)), 0.08 * std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(PassiveWedgeReach(0.08, 0.46), 0.1249, 1e-4);
}

}  // namespace
}  // namespace furrow
