#include "app/plate_geometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace furrow {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTight = 1e-12;  // m; pure geometry of 0.1 m lengths, round-off only

Scene PaperScene(double angle_degrees) {
  Scene scene;
  scene.plate.angle = angle_degrees * kPi / 180.0;
  scene.plate.depth = 0.08;
  scene.plate.height_above_surface = 0.10;
  scene.plate.rear_gap = 0.12;
  scene.plate.travel = 0.1;
  scene.bed.depth = 0.2;
  return scene;
}

TEST(PlateGeometryTest, VerticalPlateStandsAtTheRearGap) {
  const PlatePlacement p = PlateAtStart(PaperScene(90));
  EXPECT_NEAR(p.lower_x, 0.12, kTight);
  EXPECT_NEAR(p.upper_x, 0.12, kTight);
  EXPECT_NEAR(p.lower_y, 0.2 - 0.08, kTight);
  EXPECT_NEAR(p.upper_y, 0.2 + 0.10, kTight);
}

TEST(PlateGeometryTest, BelowNinetyDegreesTheTopLeads) {
  // At 45 degrees the horizontal run equals the vertical span 0.18 m.
  const PlatePlacement p = PlateAtStart(PaperScene(45));
  EXPECT_NEAR(p.lower_x, 0.12, kTight);
  EXPECT_NEAR(p.upper_x, 0.12 + 0.18, kTight);
  EXPECT_NEAR(p.RearX(), 0.12, kTight);
  EXPECT_NEAR(p.FrontX(), 0.30, kTight);
}

TEST(PlateGeometryTest, AboveNinetyDegreesTheTopTrails) {
  const PlatePlacement p = PlateAtStart(PaperScene(135));
  EXPECT_NEAR(p.upper_x, 0.12, kTight);
  EXPECT_NEAR(p.lower_x, 0.12 + 0.18, kTight);
  EXPECT_NEAR(p.RearX(), 0.12, kTight);
}

TEST(PlateGeometryTest, LengthIsSpanOverSinA) {
  const PlatePlacement p = PlateAtStart(PaperScene(60));
  const double length = std::hypot(p.upper_x - p.lower_x, p.upper_y - p.lower_y);
  EXPECT_NEAR(length, 0.18 / std::sin(kPi / 3.0), kTight);
}

TEST(PlateGeometryTest, EndIsStartShiftedByTravel) {
  const Scene scene = PaperScene(30);
  const PlatePlacement a = PlateAtStart(scene);
  const PlatePlacement b = PlateAtEnd(scene);
  EXPECT_NEAR(b.lower_x - a.lower_x, 0.1, kTight);
  EXPECT_NEAR(b.upper_x - a.upper_x, 0.1, kTight);
  EXPECT_DOUBLE_EQ(b.lower_y, a.lower_y);
}

TEST(PlateGeometryTest, PassiveWedgeAngleIsCoulombs) {
  // theta0 = 45 deg - phi / 2: frictionless 45 deg, phi = 30 deg gives 30 deg.
  EXPECT_NEAR(PassiveWedgeAngle(0.0), kPi / 4.0, kTight);
  EXPECT_NEAR(PassiveWedgeAngle(std::tan(kPi / 6.0)), kPi / 6.0, kTight);
  // Reach Z / tan(theta0): Z at 45 deg, Z sqrt(3) at 30 deg.
  EXPECT_NEAR(PassiveWedgeReach(0.08, 0.0), 0.08, kTight);
  EXPECT_NEAR(PassiveWedgeReach(0.08, std::tan(kPi / 6.0)), 0.08 * std::sqrt(3.0), kTight);
}

TEST(PlateGeometryTest, WedgeFrontForThePapersFriction) {
  Scene scene = PaperScene(90);
  scene.contact.friction = 0.46;
  // phi = atan(0.46) = 24.70 deg, theta0 = 32.65 deg, tan(theta0) = 0.6407.
  const double theta0 = kPi / 4.0 - std::atan(0.46) / 2.0;
  EXPECT_NEAR(WedgeFrontAtEnd(scene), 0.12 + 0.1 + 0.08 / std::tan(theta0), kTight);
  EXPECT_NEAR(WedgeFrontAtEnd(scene), 0.3449, 1e-4);  // the hand value above
  EXPECT_NEAR(WallClearance(scene), 0.1, kTight);
}

TEST(PlateGeometryTest, GrainCountUsesTheMeanSquaredRadius) {
  Scene scene;
  // Radii uniform in [a, b]: <r^2> = (a^2 + a b + b^2) / 3.
  const double a = 0.004;
  const double b = 0.006;
  const double mean_r2 = (a * a + a * b + b * b) / 3.0;
  const double expected = 0.84 * 0.6 * 0.2 / (kPi * mean_r2);
  EXPECT_NEAR(EstimatedGrainCount(scene), expected, 1e-9 * expected);
  EXPECT_NEAR(EstimatedGrainCount(scene), 1266, 1);  // the paper's bed
}

}  // namespace
}  // namespace furrow
