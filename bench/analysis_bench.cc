// Coarse-grained fields of one snapshot the size of the paper's bed: ~1,250 grains,
// ~3,000 contacts, on the default 200 x 100 grid over the 0.6 x 0.3 m container.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <random>

#include "engine/analysis/coarse_grain.h"
#include "engine/snapshot.h"

namespace furrow {
namespace {

// A hexagonal packing of 5 mm grains with 20 % random polydispersity in the radii, 50
// columns x 25 rows (1,250 grains, 0.5 m x 0.22 m), random velocities, and each grain's
// contacts with its lower and right neighbours (~3,000, a half list) plus the bottom wall.
Snapshot PaperSizedSnapshot() {
  Snapshot s;
  s.container_width = 0.6;
  s.container_height = 0.3;
  s.grain_density = 2550.0;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> ur(0.004, 0.006), uv(-0.05, 0.05), uf(0.0, 1.0);
  const int cols = 50, rows = 25;
  const double r = 0.005, dy = std::sqrt(3.0) * r;
  for (int k = 0; k < rows; ++k) {
    for (int c = 0; c < cols; ++c) {
      s.x.push_back(0.05 + 2 * r * c + (k % 2 ? r : 0.0));
      s.y.push_back(r + k * dy);
      s.radius.push_back(ur(rng));
      s.mass.push_back(2550.0 * 3.14159265 * s.radius.back() * s.radius.back());
      s.vx.push_back(uv(rng));
      s.vy.push_back(uv(rng));
    }
  }
  auto at = [&](int k, int c) { return k * cols + c; };
  for (int k = 0; k < rows; ++k) {
    for (int c = 0; c < cols; ++c) {
      const int a = at(k, c);
      auto add = [&](int b) {
        const double f = 10.0 * uf(rng);
        const double lx = s.x[a] - s.x[b], ly = s.y[a] - s.y[b], l = std::hypot(lx, ly);
        s.contacts.push_back(
            {a, b, f * lx / l, f * ly / l, 0.5 * (s.x[a] + s.x[b]), 0.5 * (s.y[a] + s.y[b])});
      };
      if (c + 1 < cols) add(at(k, c + 1));
      if (k == 0) {
        s.contacts.push_back({a, kWallBottom, 0.0, 20.0, s.x[a], 0.0});
        continue;
      }
      const int cl = (k % 2) ? c : c - 1;
      if (cl >= 0) add(at(k - 1, cl));
      if (cl + 1 < cols && (k % 2 == 0 || cl + 1 < cols)) add(at(k - 1, cl + 1));
    }
  }
  return s;
}

void BM_CoarseFieldsOneSnapshot(benchmark::State& state) {
  const Snapshot s = PaperSizedSnapshot();
  CoarseGrainOptions o;
  o.fields = kFieldAll;
  const CoarseGrainer grainer(o);
  CoarseFields f;
  for (auto _ : state) {
    grainer.Compute(s, &f);
    benchmark::DoNotOptimize(f.inertial_number.data());
  }
  state.counters["grains"] = static_cast<double>(s.x.size());
  state.counters["contacts"] = static_cast<double>(s.contacts.size());
}
BENCHMARK(BM_CoarseFieldsOneSnapshot)->Unit(benchmark::kMillisecond);

// The same with a fresh output each time (one grainer, so its scratch is reused).
void BM_CoarseFieldsFreshOutput(benchmark::State& state) {
  const Snapshot s = PaperSizedSnapshot();
  const CoarseGrainer grainer;
  for (auto _ : state) {
    CoarseFields f = grainer.Compute(s);
    benchmark::DoNotOptimize(f.inertial_number.data());
  }
}
BENCHMARK(BM_CoarseFieldsFreshOutput)->Unit(benchmark::kMillisecond);

void BM_CoarseDensityOnly(benchmark::State& state) {
  const Snapshot s = PaperSizedSnapshot();
  CoarseGrainOptions o;
  o.fields = kFieldDensity;
  const CoarseGrainer grainer(o);
  CoarseFields f;
  for (auto _ : state) {
    grainer.Compute(s, &f);
    benchmark::DoNotOptimize(f.density.data());
  }
}
BENCHMARK(BM_CoarseDensityOnly)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace furrow

namespace furrow {
namespace {
void BM_CoarseShearRateOnly(benchmark::State& state) {
  const Snapshot s = PaperSizedSnapshot();
  CoarseGrainOptions o;
  o.fields = kFieldShearRate;
  const CoarseGrainer grainer(o);
  CoarseFields f;
  for (auto _ : state) {
    grainer.Compute(s, &f);
    benchmark::DoNotOptimize(f.shear_rate.data());
  }
}
BENCHMARK(BM_CoarseShearRateOnly)->Unit(benchmark::kMillisecond);
}  // namespace
}  // namespace furrow
