#include "engine/integrator.h"

#include <algorithm>

#include "engine/forces.h"
#include "engine/parallel.h"

namespace furrow {

namespace {

// `kicks` half kicks with the step's forces, then, when `drift`, a drift. The kick that ends
// a step and the one that starts the next use the same forces: KickKickDrift does both in
// one pass, the same arithmetic as two. Returns the largest squared displacement since the
// lists were built (0 without a drift).
template <int kicks, bool drift>
double KicksThen(const Model& model, State& state, Range slice, const GrainForces& forces) {
  const double half = 0.5 * model.dt, dt = model.dt;
  const double* __restrict fx = forces.fx;
  const double* __restrict fy = forces.fy;
  const double* __restrict t = forces.torque;
  const int64_t o = forces.first;
  GrainKinematics* __restrict kin = state.kinematics.data();
  const double* __restrict xb = state.x_build.data();
  const double* __restrict yb = state.y_build.data();
  double max_d2 = 0.0;
  // On a bed beyond the caches, the build positions the drift compares with, asked for
  // kFetchAheadGrains ahead: at a million grains the integrate stage 2.7 -> 2.3 ns a
  // grain-step.
  const int64_t fetch_below =
      drift && state.fetch_ahead ? int64_t(state.x_build.size()) - kFetchAheadGrains : 0;
  for (int64_t k = slice.begin; k < slice.end; ++k) {
    FetchAhead(k, fetch_below, xb, yb);
    GrainKinematics& q = kin[k];
    for (int kick = 0; kick < kicks; ++kick) {
      q.vx += half * fx[k - o] * q.inv_mass;
      q.vy += half * fy[k - o] * q.inv_mass;
      q.omega += half * t[k - o] * q.inv_inertia;
    }
    if constexpr (drift) {
      q.x += dt * q.vx;
      q.y += dt * q.vy;
      const double dx = q.x - xb[k], dy = q.y - yb[k];
      max_d2 = std::max(max_d2, dx * dx + dy * dy);
    }
  }
  return max_d2;
}

}  // namespace

double KickDrift(const Model& model, State& state, Range slice) {
  return KickDrift(model, state, slice, OwnForces(state.grains));
}

double KickDrift(const Model& model, State& state, Range slice, const GrainForces& forces) {
  return KicksThen<1, true>(model, state, slice, forces);
}

double KickDrift(const Model& model, State& state) {
  return KickDrift(model, state, {0, int64_t(state.grains.size())});
}

void Kick(const Model& model, State& state, Range slice, const GrainForces& forces) {
  KicksThen<1, false>(model, state, slice, forces);
}

double KickKickDrift(const Model& model, State& state, Range slice, const GrainForces& forces) {
  return KicksThen<2, true>(model, state, slice, forces);
}

void AdvancePlate(const Model& model, Plate& plate) {
  if (!plate.present || plate.vx == 0.0) return;
  const double step = plate.vx * model.dt;
  plate.pose = plate.pose.Shifted(step);
  plate.displacement += step;
}

}  // namespace furrow
