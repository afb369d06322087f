#include "engine/time_step.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace furrow {

double CriticalTimeStep(double mass, double stiffness) {
  return 2.0 * std::sqrt(mass / stiffness) / std::numbers::pi;
}

double LightestGrainMass(const GrainSpec& grains) {
  const double r_min = grains.mean_radius * (1.0 - grains.polydispersity);
  return grains.density * std::numbers::pi * r_min * r_min;
}

double StiffestContact(const Scene& scene) {
  const double kn = scene.contact.normal_stiffness;
  const double ks = kn * scene.contact.tangential_stiffness_ratio;
  return std::max({kn, ks, kn * scene.plate.stiffness_factor});
}

double SceneCriticalTimeStep(const Scene& scene) {
  return CriticalTimeStep(LightestGrainMass(scene.grains), StiffestContact(scene));
}

double SceneTimeStep(const Scene& scene) {
  if (scene.time.dt > 0.0) return scene.time.dt;
  return scene.time.dt_fraction * SceneCriticalTimeStep(scene);
}

}  // namespace furrow
