// The wedge model over the grains: the triangle of Eqs. (3)-(5) where the plate is, its
// area Eq. (4)'s S, its band at Eq. (5)'s theta, cut at the walls.
#include "app/wedge_overlay.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/units.h"

namespace furrow {
namespace {

double Area(const std::vector<Point>& p) {
  double twice = 0.0;
  for (size_t i = 0; i < p.size(); ++i) {
    const Point& a = p[i];
    const Point& b = p[(i + 1) % p.size()];
    twice += a.x * b.y - b.x * a.y;
  }
  return 0.5 * std::fabs(twice);
}

WedgeModelParams Params() {
  WedgeModelParams p;
  p.angle = Radians(60.0);
  p.depth = 0.08;
  p.repose = Radians(25.0);
  return p;
}

TEST(WedgeOverlay, TheTriangleIsTheModelsWedge) {
  const WedgeModelParams p = Params();
  const double surface = 0.2, x = 0.05;
  const PlatePose plate = MakePlatePose(p.angle, 0.2, surface - p.depth, 0.2, 0.002);
  const WedgeOutline w = WedgeOutlineAt(p, plate, surface, x);
  EXPECT_NEAR(w.h, PileHeight(p, x), 1e-12);
  EXPECT_NEAR(w.top.y - surface, w.h, 1e-12);
  // The top is on the plate's face, the toe on the surface.
  EXPECT_NEAR((w.top.y - plate.lower_y) / (w.top.x - plate.lower_x), std::tan(p.angle), 1e-9);
  EXPECT_NEAR(w.toe.y, surface, 1e-12);
  // The band from the lower edge to the toe rises at Eq. (5)'s theta; the area is Eq. (4)'s.
  EXPECT_NEAR(std::atan2(w.toe.y - w.lower.y, w.toe.x - w.lower.x), BandAngle(p, x), 1e-9);
  EXPECT_NEAR(Area({w.lower, w.toe, w.top}), WedgeArea(p, x), 1e-12);
}

TEST(WedgeOverlay, TheFramesTriangleIsCutAtTheWall) {
  WedgeModelParams p = Params();
  p.repose = Radians(3.0);  // a flat pile: the toe far beyond the box
  Snapshot s;
  s.has_plate = true;
  s.plate_displacement = 0.1;
  s.free_surface = 0.2;
  s.container_width = 0.6;
  s.plate = MakePlatePose(p.angle, 0.3, 0.12, 0.2, 0.002);
  Frame f;
  AddWedgeModel(p, s, &f);
  ASSERT_EQ(f.polygons.size(), 1u);
  EXPECT_EQ(f.polygons[0].points.size(), 4u);  // the triangle's tip cut off
  for (const Point& q : f.polygons[0].points) EXPECT_LE(q.x, 0.6 + 1e-12);
  EXPECT_NE(f.polygons[0].label.find("wedge model"), std::string::npos);
  // No wedge before the plate moves.
  s.plate_displacement = 0.0;
  Frame none;
  AddWedgeModel(p, s, &none);
  EXPECT_TRUE(none.polygons.empty());
}

TEST(WedgeOverlay, TheStillSaysWhatIsDrawn) {
  EXPECT_NE(WedgeStillNote(Radians(27.0)).find("α_r = 27°"), std::string::npos);
  EXPECT_NE(WedgeStillNote(std::nullopt).find("analysis.pile = true"), std::string::npos);
}

}  // namespace
}  // namespace furrow
