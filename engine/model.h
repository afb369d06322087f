// Constants of one run derived from its Scene once (like MuJoCo's mjModel): what the
// hot loops read. Never changed by a step.
#pragma once

#include "engine/contact_law.h"
#include "engine/scene.h"

namespace furrow {

inline constexpr double kGravity = 9.81;  // m/s^2

struct Model {
  double dt = 0.0;              // s
  double gravity = kGravity;    // m/s^2, along -y
  double beta = 0.0;            // damping ratio from e
  double kn = 0.0, ks = 0.0;    // N/m, grain-grain and grain-wall
  double tangential_damping = 0.0;  // c_t / c_n
  double plate_kn = 0.0;        // N/m
  double plate_ks = 0.0;        // N/m
  double plate_friction = 0.0;
  double width = 0.0, height = 0.0;  // m, container
  double mean_radius = 0.0, max_radius = 0.0;  // m
  double skin = 0.0;            // m, Verlet list skin
  double grain_density = 0.0;   // kg/m^3
  double background_damping = 0.0;  // 1/s, drag -gamma m v on every grain (bed
                                    // preparation only: it keeps the pour gentle)
};

Model MakeModel(const Scene& scene);

}  // namespace furrow
