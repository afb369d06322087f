// The critical time step of paper Sec. "Method": t_c = 2 sqrt(m / k) / pi, from the
// lightest grain and the stiffest contact of a scene.
#pragma once

#include "engine/scene.h"

namespace furrow {

// Above this fraction of t_c a scene is refused: explicit integration of the stiffest
// contact (the plate, 10 K_n) stops resolving the collision and the run blows up.
inline constexpr double kMaxStableTimeStepFraction = 0.5;

double CriticalTimeStep(double mass, double stiffness);  // s
double LightestGrainMass(const GrainSpec& grains);       // kg (disk of length 1 m)
double StiffestContact(const Scene& scene);              // N/m
double SceneCriticalTimeStep(const Scene& scene);        // s, t_c for the scene
double SceneTimeStep(const Scene& scene);                // s, dt the run will use

}  // namespace furrow
