// The plate the scene checks validate is the plate the engine simulates: one placement
// function (engine/plate.h, PlacePlate), called by validation over the target surface
// bed.depth and by the engine over the settled bed's measured surface.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "app/scene_file.h"
#include "engine/model.h"
#include "engine/pipeline.h"
#include "engine/plate.h"

namespace furrow {
namespace {

using ::testing::HasSubstr;

SceneLoad TinyScene(const std::vector<std::string>& overrides = {}) {
  std::vector<std::string> all = {"bed.cache=false"};
  all.insert(all.end(), overrides.begin(), overrides.end());
  return LoadSceneFile(std::string(FURROW_TEST_DATA) + "/scenes/tiny.toml", all);
}

TEST(PlatePlacement, TheValidatedPlateIsTheSimulatedPlate) {
  // A bulldozer blade (120 deg) needs the room ahead of its lower edge: a wider box.
  for (const std::vector<std::string>& set : std::vector<std::vector<std::string>>{
           {"plate.angle=30"}, {"plate.angle=90"}, {"plate.angle=120", "container.width=0.3"}}) {
    SCOPED_TRACE(set[0]);
    const SceneLoad load = TinyScene(set);
    ASSERT_TRUE(load.scene) << load.errors[0].Format();
    const Scene& scene = *load.scene;
    const Model model = CompileModel(scene);
    const PlatePose validated = PlacePlate(model.plate.shape, scene.bed.depth);

    Pipeline pipeline(model);
    ASSERT_EQ(pipeline.Run(Phase::kInsert).status, RunStatus::kComplete);
    const PlatePose simulated = pipeline.simulation().state().plate.pose;
    const double surface = pipeline.bed().free_surface;

    // Same shape and the same horizontal place, exactly ...
    EXPECT_EQ(simulated.angle, validated.angle);
    EXPECT_EQ(simulated.ux, validated.ux);
    EXPECT_EQ(simulated.half_thickness, validated.half_thickness);
    EXPECT_NEAR(simulated.length, validated.length, 1e-15);
    EXPECT_NEAR(simulated.rear_x(), validated.rear_x(), 1e-15);
    // ... the lowest point Z below the surface each was placed from, so the two differ
    // only by the settled surface's offset from bed.depth, which is under a grain size.
    EXPECT_NEAR(simulated.lowest_y(), surface - scene.plate.depth, 1e-12);
    EXPECT_NEAR(simulated.lower_y - validated.lower_y, surface - scene.bed.depth, 1e-12);
    EXPECT_LT(std::abs(surface - scene.bed.depth), 2.0 * scene.grains.mean_radius);
  }
}

// The box checks refuse a plate that PlacePlate puts past the right wall, and only then.
TEST(PlatePlacement, ValidationRefusesExactlyWhereThePlacedPlateLeavesTheBox) {
  const SceneLoad load = TinyScene();
  ASSERT_TRUE(load.scene);
  const Scene& scene = *load.scene;
  const PlatePose at_rest = PlacePlate(PlateShapeOf(scene.plate), scene.bed.depth);
  // The front edge (cap included) at the end of travel touches the right wall when the
  // travel is this long; validation's own wedge check is stricter, so check the start.
  const double room = scene.container.width - at_rest.front_x();
  const double gap = scene.plate.rear_gap;
  const std::string inside = "plate.rear_gap=" + std::to_string(gap + room - 1e-6);
  const std::string outside = "plate.rear_gap=" + std::to_string(gap + room + 1e-6);
  const std::string path = std::string(FURROW_TEST_DATA) + "/scenes/tiny.toml";
  SceneLoad in = LoadSceneFile(path, {inside, "plate.travel=1e-6"});
  SceneLoad out = LoadSceneFile(path, {outside, "plate.travel=1e-6"});
  bool in_refused_for_box = false;
  for (const SceneIssue& e : in.errors) {
    in_refused_for_box |= e.message.find("plate outside the box") != std::string::npos;
  }
  EXPECT_FALSE(in_refused_for_box);
  ASSERT_FALSE(out.errors.empty());
  bool out_refused_for_box = false;
  for (const SceneIssue& e : out.errors) {
    out_refused_for_box |= e.message.find("plate outside the box") != std::string::npos;
  }
  EXPECT_TRUE(out_refused_for_box);
}

}  // namespace
}  // namespace furrow
