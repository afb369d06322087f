// Velocity Verlet, split around the force computation:
//   KickDrift: v += dt/2 a(t); x += dt v          (then forces at t + dt)
//   Kick:      v += dt/2 a(t + dt)
// on the grains' motion in State::kinematics (engine/state.h).
// Symplectic and second order; rotation is integrated the same way.
#pragma once

#include "engine/model.h"
#include "engine/parallel.h"
#include "engine/state.h"

namespace furrow {

// On the grains of `slice` (engine/parallel.h), with their forces in Grains or in `forces`;
// KickDrift without a slice, on all of them. It returns the largest squared displacement since
// the lists were built (m^2), for NeedsRebuild.
double KickDrift(const Model& model, State& state, Range slice);
double KickDrift(const Model& model, State& state);
double KickDrift(const Model& model, State& state, Range slice, const GrainForces& forces);
void Kick(const Model& model, State& state, Range slice, const GrainForces& forces);
// Kick, then the next step's KickDrift, in one pass over the grains, with their forces in
// `forces`.
double KickKickDrift(const Model& model, State& state, Range slice, const GrainForces& forces);
// Moves the plate along its imposed velocity by one step.
void AdvancePlate(const Model& model, Plate& plate);

}  // namespace furrow
