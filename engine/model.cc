#include "engine/model.h"

#include "engine/time_step.h"

namespace furrow {

// A skin of ~0.35 r (1.75 mm for the paper's grains) keeps the half list short while
// rebuilds stay rare (every ~100 steps in the plow phase).
constexpr double kSkinPerRadius = 0.35;

Model MakeModel(const Scene& scene) {
  Model m;
  m.dt = SceneTimeStep(scene);
  m.beta = DampingRatio(scene.contact.restitution);
  m.kn = scene.contact.normal_stiffness;
  m.ks = m.kn * scene.contact.tangential_stiffness_ratio;
  m.tangential_damping = scene.contact.tangential_damping;
  m.plate_kn = m.kn * scene.plate.stiffness_factor;
  m.plate_ks = m.ks * scene.plate.stiffness_factor;
  m.plate_friction = scene.plate.friction;
  m.width = scene.container.width;
  m.height = scene.container.height;
  m.mean_radius = scene.grains.mean_radius;
  m.max_radius = scene.grains.mean_radius * (1.0 + scene.grains.polydispersity);
  m.skin = kSkinPerRadius * scene.grains.mean_radius;
  m.grain_density = scene.grains.density;
  return m;
}

}  // namespace furrow
