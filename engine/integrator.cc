#include "engine/integrator.h"

#include <algorithm>

#include "engine/forces.h"
#include "engine/parallel.h"

namespace furrow {

double KickDrift(const Model& model, State& state, Range slice) {
  Grains& g = state.grains;
  const double half = 0.5 * model.dt, dt = model.dt;
  double* __restrict x = g.x.data();
  double* __restrict y = g.y.data();
  double* __restrict vx = g.vx.data();
  double* __restrict vy = g.vy.data();
  double* __restrict w = g.omega.data();
  const double* __restrict fx = g.fx.data();
  const double* __restrict fy = g.fy.data();
  const double* __restrict t = g.torque.data();
  const double* __restrict im = g.inv_mass.data();
  const double* __restrict ii = g.inv_inertia.data();
  // Each thread updates its own slice, then packs the same slice: no barrier between.
  // Two passes because the compiler vectorises neither the packed copy nor an update
  // that does it too (SyncKinematics transposes by hand: the integrate stage 1.3x faster).
  // Plain variables, not a structured binding: clang 14 cannot refer to one inside an
  // OpenMP loop (the fuzz target is built with clang, scripts/fuzz).
  const int64_t begin = slice.begin, end = slice.end;
  const double* __restrict xb = state.x_build.data();
  const double* __restrict yb = state.y_build.data();
  double max_d2 = 0.0;
#pragma omp simd reduction(max : max_d2)
  for (int64_t k = begin; k < end; ++k) {
    vx[k] += half * fx[k] * im[k];
    vy[k] += half * fy[k] * im[k];
    w[k] += half * t[k] * ii[k];
    x[k] += dt * vx[k];
    y[k] += dt * vy[k];
    const double dx = x[k] - xb[k], dy = y[k] - yb[k];
    max_d2 = std::max(max_d2, dx * dx + dy * dy);
  }
  SyncKinematics(state, slice);
  return max_d2;
}

double KickDrift(const Model& model, State& state) {
  return KickDrift(model, state, {0, int64_t(state.grains.size())});
}

void Kick(const Model& model, State& state, Range slice) {
  Grains& g = state.grains;
  const double half = 0.5 * model.dt;
  double* __restrict vx = g.vx.data();
  double* __restrict vy = g.vy.data();
  double* __restrict w = g.omega.data();
  const double* __restrict fx = g.fx.data();
  const double* __restrict fy = g.fy.data();
  const double* __restrict t = g.torque.data();
  const double* __restrict im = g.inv_mass.data();
  const double* __restrict ii = g.inv_inertia.data();
#pragma omp simd
  for (int64_t k = slice.begin; k < slice.end; ++k) {
    vx[k] += half * fx[k] * im[k];
    vy[k] += half * fy[k] * im[k];
    w[k] += half * t[k] * ii[k];
  }
}

void AdvancePlate(const Model& model, Plate& plate) {
  if (!plate.present || plate.vx == 0.0) return;
  const double step = plate.vx * model.dt;
  plate.pose = plate.pose.Shifted(step);
  plate.displacement += step;
}

}  // namespace furrow
