#include "engine/integrator.h"

#include <algorithm>

#include "engine/parallel.h"

#if defined(__AVX2__)
#include <immintrin.h>
#endif

namespace furrow {

namespace {

// Copies grains [begin, end) into the pair loop's packed records. With AVX2 four grains at a
// time: four loads of each array, a 4 x 4 transpose, two stores a grain (not eight); the
// same values either way.
void Pack(const double* __restrict x, const double* __restrict y, const double* __restrict vx,
          const double* __restrict vy, const double* __restrict w, const double* __restrict r,
          int64_t begin, int64_t end, GrainKinematics* __restrict kin) {
  int64_t k = begin;
#if defined(__AVX2__)
  const __m256d zero = _mm256_setzero_pd();
  for (; k + 4 <= end; k += 4) {
    const __m256d xy02 = _mm256_unpacklo_pd(_mm256_loadu_pd(x + k), _mm256_loadu_pd(y + k));
    const __m256d xy13 = _mm256_unpackhi_pd(_mm256_loadu_pd(x + k), _mm256_loadu_pd(y + k));
    const __m256d v02 = _mm256_unpacklo_pd(_mm256_loadu_pd(vx + k), _mm256_loadu_pd(vy + k));
    const __m256d v13 = _mm256_unpackhi_pd(_mm256_loadu_pd(vx + k), _mm256_loadu_pd(vy + k));
    const __m256d wr02 = _mm256_unpacklo_pd(_mm256_loadu_pd(w + k), _mm256_loadu_pd(r + k));
    const __m256d wr13 = _mm256_unpackhi_pd(_mm256_loadu_pd(w + k), _mm256_loadu_pd(r + k));
    // GrainKinematics is 64-byte aligned: x at 0, omega at 32.
    _mm256_store_pd(&kin[k].x, _mm256_permute2f128_pd(xy02, v02, 0x20));
    _mm256_store_pd(&kin[k + 1].x, _mm256_permute2f128_pd(xy13, v13, 0x20));
    _mm256_store_pd(&kin[k + 2].x, _mm256_permute2f128_pd(xy02, v02, 0x31));
    _mm256_store_pd(&kin[k + 3].x, _mm256_permute2f128_pd(xy13, v13, 0x31));
    _mm256_store_pd(&kin[k].omega, _mm256_permute2f128_pd(wr02, zero, 0x20));
    _mm256_store_pd(&kin[k + 1].omega, _mm256_permute2f128_pd(wr13, zero, 0x20));
    _mm256_store_pd(&kin[k + 2].omega, _mm256_permute2f128_pd(wr02, zero, 0x31));
    _mm256_store_pd(&kin[k + 3].omega, _mm256_permute2f128_pd(wr13, zero, 0x31));
  }
#endif
  for (; k < end; ++k) kin[k] = {x[k], y[k], vx[k], vy[k], w[k], r[k], 0.0, 0.0};
}

}  // namespace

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
  const double* __restrict r = g.radius.data();
  GrainKinematics* __restrict kin = state.kinematics.data();
  // Each thread updates its own slice, then packs the same slice: no barrier between.
  // Two passes because the compiler vectorises neither the packed copy nor an update
  // that does it too (Pack transposes by hand: the integrate stage 1.3x faster).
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
  Pack(x, y, vx, vy, w, r, begin, end, kin);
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

void Kick(const Model& model, State& state) {
  Kick(model, state, {0, int64_t(state.grains.size())});
}

void AdvancePlate(const Model& model, Plate& plate) {
  if (!plate.present || plate.vx == 0.0) return;
  const double step = plate.vx * model.dt;
  plate.pose = plate.pose.Shifted(step);
  plate.displacement += step;
}

void AdvancePlate(const Model& model, State& state) { AdvancePlate(model, state.plate); }

}  // namespace furrow
