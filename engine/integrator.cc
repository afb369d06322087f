#include "engine/integrator.h"

namespace furrow {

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
#pragma omp for schedule(static)
  for (int64_t k = 0; k < n; ++k) {
    vx[k] += half * fx[k] * im[k];
    vy[k] += half * fy[k] * im[k];
    w[k] += half * t[k] * ii[k];
    x[k] += dt * vx[k];
    y[k] += dt * vy[k];
    kin[k] = {x[k], y[k], vx[k], vy[k], w[k], r[k], 0.0, 0.0};
  }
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
