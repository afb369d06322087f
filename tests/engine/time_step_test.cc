// The critical time step of the paper, t_c = 2 sqrt(m / k) / pi, checked against a
// hand computation: other DEM codes have shipped this formula wrong more than once.
#include "engine/time_step.h"

#include <gtest/gtest.h>

#include <numbers>

#include "engine/model.h"

namespace furrow {
namespace {

TEST(TimeStep, CriticalTimeStepOfThePapersGrain) {
  // m = 2550 kg/m^3 * pi * (0.005 m)^2 * 1 m = 0.200277 kg; k = 1e5 N/m;
  // sqrt(m / k) = 1.415191e-3 s; t_c = 2 * 1.415191e-3 / pi = 9.009385e-4 s.
  const double m = 2550.0 * std::numbers::pi * 0.005 * 0.005;
  EXPECT_NEAR(m, 0.200277, 1e-6);
  const double t_c = CriticalTimeStep(m, 1e5);
  EXPECT_NEAR(t_c, 9.009385e-4, 1e-9);
  // The paper's 6.2e-5 s is "7 % of the critical time step": 0.07 t_c = 6.31e-5 s.
  EXPECT_NEAR(0.07 * t_c, 6.2e-5, 0.02 * 6.2e-5);
  // Scaling: t_c ~ sqrt(m / k).
  EXPECT_DOUBLE_EQ(CriticalTimeStep(4.0 * m, 1e5), 2.0 * t_c);
  EXPECT_DOUBLE_EQ(CriticalTimeStep(m, 4e5), 0.5 * t_c);
}

TEST(TimeStep, SceneUsesTheLightestGrainAndTheStiffestContact) {
  Scene scene;  // r = 5 mm +- 20 %, K_n = 1e5, plate at 10 K_n
  // The lightest grain has r = 4 mm: m = 2550 pi 0.004^2 = 0.128177 kg.
  EXPECT_NEAR(LightestGrainMass(scene.grains), 0.128177, 1e-6);
  EXPECT_DOUBLE_EQ(StiffestContact(scene), 1e6);
  // t_c = 2 sqrt(0.128177 / 1e6) / pi = 2.279214e-4 s.
  EXPECT_NEAR(SceneCriticalTimeStep(scene), 2.279214e-4, 1e-9);
  EXPECT_NEAR(SceneTimeStep(scene), 0.07 * 2.279214e-4, 1e-10);

  // A tangential spring stiffer than the plate is the stiffest contact.
  scene.contact.tangential_stiffness_ratio = 20.0;
  EXPECT_DOUBLE_EQ(StiffestContact(scene), 2e6);
  // With a plate softer than the grains, the grain contact.
  scene.contact.tangential_stiffness_ratio = 0.5;
  scene.plate.stiffness_factor = 0.1;
  EXPECT_DOUBLE_EQ(StiffestContact(scene), 1e5);

  // An explicit dt wins over the fraction, and it is what the Model uses.
  scene.time.dt = 6.2e-5;
  EXPECT_EQ(SceneTimeStep(scene), 6.2e-5);
  EXPECT_EQ(CompileModel(scene).dt, 6.2e-5);
}

}  // namespace
}  // namespace furrow
