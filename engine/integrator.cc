#include "engine/integrator.h"

#include <omp.h>

#include <algorithm>
#include <utility>

namespace furrow {

namespace {

// The calling thread's share [begin, end) of n items (all of them outside a parallel
// region), the same split as OpenMP's static schedule.
std::pair<int64_t, int64_t> ThreadSlice(int64_t n) {
  const int64_t threads = omp_get_num_threads(), t = omp_get_thread_num();
  const int64_t chunk = (n + threads - 1) / threads;
  return {std::min(n, t * chunk), std::min(n, (t + 1) * chunk)};
}

}  // namespace

void KickDrift(const Model& model, State& state) {
  Grains& g = state.grains;
  const int64_t n = int64_t(g.size());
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
  const double* __restrict r = g.radius.data();
  GrainKinematics* __restrict kin = state.kinematics.data();
  // Each thread updates its own slice, then packs the same slice: no barrier between.
  // Two passes because the packed copy does not vectorise and would keep the update
  // from vectorising too.
  const auto [begin, end] = ThreadSlice(n);
#pragma omp simd
  for (int64_t k = begin; k < end; ++k) {
    vx[k] += half * fx[k] * im[k];
    vy[k] += half * fy[k] * im[k];
    w[k] += half * t[k] * ii[k];
    x[k] += dt * vx[k];
    y[k] += dt * vy[k];
  }
  for (int64_t k = begin; k < end; ++k) {
    kin[k] = {x[k], y[k], vx[k], vy[k], w[k], r[k], 0.0, 0.0};
  }
#pragma omp barrier
}

void Kick(const Model& model, State& state) {
  Grains& g = state.grains;
  const int64_t n = int64_t(g.size());
  const double half = 0.5 * model.dt;
  double* __restrict vx = g.vx.data();
  double* __restrict vy = g.vy.data();
  double* __restrict w = g.omega.data();
  const double* __restrict fx = g.fx.data();
  const double* __restrict fy = g.fy.data();
  const double* __restrict t = g.torque.data();
  const double* __restrict im = g.inv_mass.data();
  const double* __restrict ii = g.inv_inertia.data();
#pragma omp for simd schedule(static)
  for (int64_t k = 0; k < n; ++k) {
    vx[k] += half * fx[k] * im[k];
    vy[k] += half * fy[k] * im[k];
    w[k] += half * t[k] * ii[k];
  }
}

void AdvancePlate(const Model& model, State& state) {
  Plate& plate = state.plate;
  if (!plate.present || plate.vx == 0.0) return;
  const double step = plate.vx * model.dt;
  plate.x0 += step;
  plate.displacement += step;
}

}  // namespace furrow
