// The plate: its placement, the removal of the grains it overlaps, and the direction
// of a frictionless plate's force.
#include "engine/plate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <utility>

#include "engine/bed.h"
#include "engine/forces.h"
#include "engine/model.h"
#include "engine/neighbor_list.h"
#include "engine/pipeline.h"
#include "engine/simulation.h"
#include "engine/units.h"
#include "tests/engine/engine_test_util.h"

namespace furrow {
namespace {

TEST(Plate, PlacementMeetsDepthHeightAndRearGap) {
  for (double degrees : {30.0, 60.0, 90.0, 120.0}) {
    SCOPED_TRACE(degrees);
    PlateSpec spec;
    spec.angle = Radians(degrees);
    const double surface = 0.2;
    const PlatePose p = PlacePlate(PlateShapeOf(spec), surface);
    EXPECT_NEAR(p.ux, std::cos(spec.angle), 1e-15);
    EXPECT_NEAR(p.uy, std::sin(spec.angle), 1e-15);
    EXPECT_NEAR(p.upper_x, p.lower_x + p.length * p.ux, 1e-15);
    EXPECT_NEAR(p.upper_y, p.lower_y + p.length * p.uy, 1e-15);
    EXPECT_LT(p.lower_y, p.upper_y);
    // The face's normal looks forward (+x), down for A < 90 deg.
    EXPECT_NEAR(p.normal_x(), std::sin(spec.angle), 1e-15);
    EXPECT_NEAR(p.normal_y(), -std::cos(spec.angle), 1e-15);
    // The capsule's lowest point is depth below the surface, its highest
    // height_above_surface above it, its rearmost rear_gap from the left wall.
    EXPECT_NEAR(p.lowest_y(), surface - spec.depth, 1e-12);
    EXPECT_NEAR(p.highest_y(), surface + spec.height_above_surface, 1e-12);
    EXPECT_NEAR(p.rear_x(), spec.rear_gap, 1e-12);
    // Moved, it keeps its shape.
    const PlatePose q = p.Shifted(0.05);
    EXPECT_NEAR(q.rear_x(), spec.rear_gap + 0.05, 1e-12);
    EXPECT_EQ(q.lower_y, p.lower_y);
  }
}

// The paper's plate: Z = 0.08 m, 0.10 m above the surface, 0.12 m from the left wall.
PlateShape PaperShape(double degrees) {
  PlateSpec spec;
  spec.angle = Radians(degrees);
  spec.thickness = 0.0;  // the centre line alone, for the hand values below
  return PlateShapeOf(spec);
}

TEST(Plate, VerticalPlateStandsAtTheRearGap) {
  const PlatePose p = PlacePlate(PaperShape(90), 0.2);
  EXPECT_NEAR(p.lower_x, 0.12, 1e-12);
  EXPECT_NEAR(p.upper_x, 0.12, 1e-12);
  EXPECT_NEAR(p.lower_y, 0.2 - 0.08, 1e-12);
  EXPECT_NEAR(p.upper_y, 0.2 + 0.10, 1e-12);
}

TEST(Plate, BelowNinetyDegreesTheTopLeadsAboveItTrails) {
  // At 45 degrees the horizontal run equals the vertical span 0.18 m.
  const PlatePose a = PlacePlate(PaperShape(45), 0.2);
  EXPECT_NEAR(a.lower_x, 0.12, 1e-12);
  EXPECT_NEAR(a.upper_x, 0.12 + 0.18, 1e-12);
  const PlatePose b = PlacePlate(PaperShape(135), 0.2);
  EXPECT_NEAR(b.upper_x, 0.12, 1e-12);
  EXPECT_NEAR(b.lower_x, 0.12 + 0.18, 1e-12);
  const PlatePose c = PlacePlate(PaperShape(60), 0.2);
  EXPECT_NEAR(c.length, 0.18 / std::sin(Radians(60)), 1e-12);
}

TEST(Plate, RemovingGrainsKeepsTheOthersHistory) {
  const Scene scene = testing::SmallBedScene();
  Simulation sim(CompileModel(scene), PrepareBed(CompileModel(scene)).grains);
  // A few steps at the run's friction so that springs are stretched.
  sim.SetFriction(scene.contact.friction);
  for (int step = 0; step < 50; ++step) sim.Step();
  State& s = sim.mutable_state();
  std::map<std::pair<uint32_t, uint32_t>, double> before;
  for (size_t p = 0; p < s.pairs.size(); ++p) {
    before[{s.grains.id[s.pairs.i[p]], s.grains.id[s.pairs.j[p]]}] = s.pairs.xi[p];
  }
  std::vector<bool> remove(s.grains.size());
  for (size_t k = 0; k < remove.size(); k += 3) remove[k] = true;
  const size_t n = s.grains.size();
  RemoveGrains(s, remove);
  EXPECT_EQ(s.grains.size(), n - (n + 2) / 3);
  EXPECT_EQ(s.x_build.size(), s.grains.size());
  size_t stretched = 0;
  for (size_t p = 0; p < s.pairs.size(); ++p) {
    ASSERT_LT(size_t(s.pairs.j[p]), s.grains.size());
    const uint32_t a = s.grains.id[s.pairs.i[p]], b = s.grains.id[s.pairs.j[p]];
    ASSERT_NE(a % 3, 0u);
    ASSERT_NE(b % 3, 0u);
    EXPECT_EQ(s.pairs.xi[p], before.at({a, b}));
    stretched += s.pairs.xi[p] != 0.0;
  }
  EXPECT_GT(stretched, 10u);
}

// One grain at rest touching the plate (gravity off, no damping: a static overlap).
struct PlateContact {
  double fx = 0.0, fy = 0.0;  // N, force of the plate on the grain
  bool at_edge = false;
};

// The plate of the default scene at angle A over a surface at 0.2 m.
PlatePose PoseAt(double degrees) {
  Scene scene;
  scene.plate.angle = Radians(degrees);
  return PlacePlate(CompileModel(scene).plate.shape, 0.2);
}

PlateContact TouchPlate(double degrees, double gx, double gy, double radius) {
  Scene scene;
  scene.plate.angle = Radians(degrees);
  Model model = testing::Weightless(scene);
  Simulation sim(model, testing::MakeDisks({{gx, gy, radius}}));
  State& state = sim.mutable_state();
  state.plate.present = true;
  state.plate.pose = PoseAt(degrees);
  BuildNeighborLists(model, state);
  GatherForces(model, state);
  AddBoundaryForces(model, state);
  PlateContact c;
  c.fx = state.plate_contacts.fx.at(0);
  c.fy = state.plate_contacts.fy.at(0);
  c.at_edge = state.plate_contacts.at_edge.at(0) != 0;
  return c;
}

// A grain facing the flat face is pushed exactly along the face normal, by K delta.
TEST(Plate, AGrainOnTheFaceIsPushedAlongTheFaceNormal) {
  for (double degrees : {30.0, 60.0, 90.0, 135.0}) {
    SCOPED_TRACE(degrees);
    const PlatePose pose = PoseAt(degrees);
    const double r = 0.005, overlap = 2e-4;
    // Halfway up the face, on its pushing side, overlap 0.2 mm.
    const double s = 0.5 * pose.length, d = r + pose.half_thickness - overlap;
    const double gx = pose.lower_x + s * pose.ux + d * pose.normal_x();
    const double gy = pose.lower_y + s * pose.uy + d * pose.normal_y();
    const PlateContact c = TouchPlate(degrees, gx, gy, r);
    EXPECT_FALSE(c.at_edge);
    const double k_plate = 10.0 * 1e5;
    EXPECT_NEAR(c.fx, k_plate * overlap * pose.normal_x(), 1e-9 * k_plate * overlap);
    EXPECT_NEAR(c.fy, k_plate * overlap * pose.normal_y(), 1e-9 * k_plate * overlap);
    // Along the normal to round-off: the force has no component along the face.
    EXPECT_LT(std::abs(c.fx * pose.ux + c.fy * pose.uy), 1e-15 * std::hypot(c.fx, c.fy));
  }
}

// A grain at a rounded edge is pushed along the line from the edge's centre to its own,
// by K delta: not along the face normal.
TEST(Plate, AGrainAtTheEdgeIsPushedRadially) {
  for (double beyond : {0.3, 1.0, 2.0}) {  // rad past the face normal, around the lower edge
    SCOPED_TRACE(beyond);
    const PlatePose pose = PoseAt(60.0);
    const double r = 0.005, overlap = 3e-4, d = r + pose.half_thickness - overlap;
    // Rotate the face normal towards -u (below the lower edge) by `beyond`.
    const double c = std::cos(beyond), sn = std::sin(beyond);
    const double ex = c * pose.normal_x() - sn * pose.ux;
    const double ey = c * pose.normal_y() - sn * pose.uy;
    const PlateContact contact = TouchPlate(60.0, pose.lower_x + d * ex, pose.lower_y + d * ey, r);
    EXPECT_TRUE(contact.at_edge);
    const double k_plate = 10.0 * 1e5;
    EXPECT_NEAR(contact.fx, k_plate * overlap * ex, 1e-9 * k_plate * overlap);
    EXPECT_NEAR(contact.fy, k_plate * overlap * ey, 1e-9 * k_plate * overlap);
  }
}

// In a real plow the face's share of the force is along the face normal, so its ratio is
// tan A to round-off, while the edges' share pushes the total off it: drag / lift is a
// measurement. A plate with friction breaks the face's share too (the control).
TEST(Plate, TheFacesForceHasTheRatioTanAAndTheEdgesMoveTheTotalOffIt) {
  Scene scene = testing::SmallBedScene();
  const PreparedBed bed = PrepareBed(CompileModel(scene));
  ASSERT_TRUE(bed.settled) << bed.note;
  for (double friction : {0.0, 0.3}) {
    SCOPED_TRACE(friction);
    scene.plate.angle = Radians(60.0);
    scene.plate.friction = friction;
    Pipeline pipeline(CompileModel(scene),
                      [&bed](const Model&, const SettleProgress&) { return bed; });
    ASSERT_EQ(pipeline.Run(Phase::kRelax).status, RunStatus::kComplete);
    Simulation& sim = pipeline.simulation();
    sim.StartPlate();
    double drag = 0, lift = 0, edge_drag = 0, edge_lift = 0, worst_face = 0;
    const double tan_a = std::tan(scene.plate.angle);
    for (int step = 0; step < 3000; ++step) {
      sim.Step();
      const Plate& p = sim.state().plate;
      drag += -p.fx;
      lift += p.fy;
      edge_drag += -p.edge_fx;
      edge_lift += p.edge_fy;
      const double face_drag = -(p.fx - p.edge_fx), face_lift = p.fy - p.edge_fy;
      if (face_lift > 1e-3) {
        worst_face = std::max(worst_face, std::abs(face_drag / face_lift / tan_a - 1.0));
      }
    }
    ASSERT_FALSE(sim.instability());
    EXPECT_GT(drag, 0.0);
    EXPECT_GT(lift, 0.0);
    RecordProperty("ratio_over_tan_a_mu_" + std::to_string(int(10 * friction)),
                   testing::Sci(drag / lift / tan_a));
    RecordProperty("edge_share_mu_" + std::to_string(int(10 * friction)),
                   testing::Sci(std::hypot(edge_drag, edge_lift) / std::hypot(drag, lift)));
    if (friction == 0.0) {
      EXPECT_LT(worst_face, 1e-9);  // round-off of the sums
      EXPECT_GT(std::hypot(edge_drag, edge_lift), 0.01 * std::hypot(drag, lift))
          << "the edge carries load";
      EXPECT_GT(std::abs(drag / lift / tan_a - 1.0), 1e-4) << "the edge moves the ratio";
    } else {
      EXPECT_GT(worst_face, 0.01);
    }
  }
}

}  // namespace
}  // namespace furrow
