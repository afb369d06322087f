#include "engine/bed.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/diagnostics.h"
#include "engine/simulation.h"
#include "engine/thread_governor.h"

namespace furrow {

uint64_t Random::Next() {
  uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double EstimatedGrainCount(const Scene& scene) {
  const double r = scene.grains.mean_radius, p = scene.grains.polydispersity;
  const double mean_area = M_PI * r * r * (1.0 + p * p / 3.0);
  return scene.bed.packing_fraction * scene.container.width * scene.bed.depth / mean_area;
}

Snapshot LooseGrains(const Model& model) {
  const double r = model.grains.mean_radius, p = model.grains.polydispersity;
  const double r_max = model.grains.max_radius;
  const double width = model.width;
  const int n = int(model.bed.grain_count);
  // Lattice pitch 10 % above the largest diameter; jitter within the spare room.
  const double pitch = 2.2 * r_max;
  const int columns = std::max(1, int(width / pitch));
  const double sx = width / columns;
  Random random(model.seed);
  Snapshot s;
  s.container_width = width;
  s.container_height = model.height;
  s.grain_density = model.grains.density;
  s.x.resize(n);
  s.y.resize(n);
  s.radius.resize(n);
  s.vx.resize(n);
  s.vy.resize(n);
  // Drawn row by row, stored column by column: a grain's neighbours are then a few tens
  // of places away in the arrays however wide the bed (row order puts the row above a
  // whole row away: 36,000 places in a bed of a million grains, and the pair loop then
  // waits on memory). Grains fall nearly straight down, so the order stays good.
  const int rows = (n + columns - 1) / columns;
  std::vector<int> place(n);
  for (int col = 0, next = 0; col < columns; ++col) {
    for (int row = 0; row < rows; ++row) {
      if (row * columns + col < n) place[row * columns + col] = next++;
    }
  }
  for (int k = 0; k < n; ++k) {
    const int row = k / columns, col = k % columns, at = place[k];
    const double radius = r * random.Uniform(1.0 - p, 1.0 + p);
    const double room_x = 0.5 * sx - radius, room_y = 0.5 * pitch - radius;
    s.x[at] = (col + 0.5) * sx + random.Uniform(-room_x, room_x);
    s.y[at] = (row + 0.5) * pitch + random.Uniform(-room_y, room_y);
    s.radius[at] = radius;
    s.vx[at] = random.Uniform(-0.05, 0.05);
    s.vy[at] = random.Uniform(-0.05, 0.05);
  }
  for (int k = 0; k < n; ++k) {
    s.id.push_back(uint32_t(k));
    s.mass.push_back(model.grains.density * M_PI * s.radius[k] * s.radius[k]);
  }
  s.omega.assign(n, 0.0);
  s.dx.assign(n, 0.0);
  s.dy.assign(n, 0.0);
  return s;
}

PreparedBed PrepareBed(const Model& model, const SettleProgress& progress) {
  PreparedBed bed;
  Model pour = model;
  pour.dt = model.bed.dt;
  pour.critical_dt = model.bed.critical_dt;
  Simulation sim(pour, LooseGrains(model));
  // Frictionless grains slide into a dense random packing (~0.84 for 20 % polydisperse
  // disks); with the paper's mu_p they jam looser, near 0.80.
  sim.SetFriction(model.bed.settle_friction);
  // Air-like drag while pouring: terminal speed g / gamma = 0.5 m/s keeps impacts far
  // from the overlap bound, and it damps the tangential spring modes that the paper's
  // law (no tangential dashpot) would leave ringing. Runs never use it.
  sim.SetBackgroundDamping(model.bed.drag);
  const int64_t max_steps = model.plan.settle_steps_max;
  const int64_t min_steps = model.plan.settle_steps_min;
  const int64_t report_every = 500;
  const double n = double(sim.state().grains.size());
  ThreadGovernor governor;
  for (int64_t step = 0; step < max_steps;) {
    const int64_t chunk = std::min(report_every, max_steps - step);
    governor.Advance(sim, chunk);
    step += chunk;
    if (sim.instability()) {
      bed.unstable = sim.instability()->Message();
      bed.note = "settling stopped: " + bed.unstable;
      break;
    }
    const double kinetic = sim.Diagnose().kinetic_energy / n;
    if (progress && !progress(double(step) / max_steps, kinetic)) {
      bed.note = "settling interrupted";
      break;
    }
    if (step >= min_steps && kinetic < model.bed.settle_kinetic_energy) {
      bed.settled = true;
      break;
    }
  }
  omp_set_num_threads(governor.threads());
  if (bed.settled) {
    // Seated under the run's friction: the stuck contacts carry their load as the run
    // will see it, so the run needs no re-seat (settling used another friction).
    ReseatBed(sim);
    if (sim.instability()) {
      bed.settled = false;
      bed.unstable = sim.instability()->Message();
      bed.note = "seating stopped: " + bed.unstable;
    }
  }
  bed.settle_time = sim.state().time;
  bed.grains = sim.TakeSnapshot(false);
  bed.history = sim.ContactHistories();
  bed.free_surface = FreeSurfaceHeight(bed.grains, model.width, model.grains.mean_radius);
  bed.grains.free_surface = bed.free_surface;
  bed.packing_fraction =
      BulkPackingFraction(bed.grains, model.width, model.grains.mean_radius, bed.free_surface);
  if (bed.note.empty()) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "settled with mu_p = %g, then seated with the run's mu_p = %g: %.3g s%s",
                  model.bed.settle_friction, model.contact.friction, bed.settle_time,
                  bed.settled ? "" : "; kinetic energy still above bed.settle_kinetic_energy");
    bed.note = buf;
  }
  return bed;
}

double ReseatBed(Simulation& sim) {
  const double start = sim.state().time;
  sim.SetFriction(sim.model().contact.friction);
  sim.SetBackgroundDamping(sim.model().bed.drag);
  const int64_t max_steps = int64_t(1.0 / sim.model().dt);
  const double n = double(sim.state().grains.size());
  for (int64_t step = 0; step < max_steps && !sim.instability(); step += 500) {
    sim.Advance(500);
    if (sim.Diagnose().kinetic_energy / n < 1e-12) break;
  }
  sim.SetBackgroundDamping(0.0);
  return sim.state().time - start;
}

double FreeSurfaceHeight(const Snapshot& s, double width, double mean_radius) {
  const double margin = 6.0 * mean_radius, column = 0.02;
  const int columns = std::max(1, int((width - 2.0 * margin) / column));
  std::vector<double> top(columns, -1.0);
  for (size_t k = 0; k < s.x.size(); ++k) {
    const int c = int(std::floor((s.x[k] - margin) / column));
    if (c < 0 || c >= columns) continue;
    top[c] = std::max(top[c], s.y[k] + s.radius[k]);
  }
  double sum = 0.0;
  int used = 0;
  for (double t : top) {
    if (t < 0.0) continue;
    sum += t;
    ++used;
  }
  return used ? sum / used : 0.0;
}

double BulkPackingFraction(const Snapshot& s, double width, double mean_radius,
                           double free_surface) {
  const double margin = 10.0 * mean_radius;  // 5 diameters
  const double x0 = margin, x1 = width - margin, y0 = margin, y1 = free_surface - margin;
  if (x1 <= x0 || y1 <= y0) return std::nan("");  // a bed too small to have a bulk
  double area = 0.0;
  for (size_t k = 0; k < s.x.size(); ++k) {
    if (s.x[k] >= x0 && s.x[k] < x1 && s.y[k] >= y0 && s.y[k] < y1) {
      area += M_PI * s.radius[k] * s.radius[k];
    }
  }
  return area / ((x1 - x0) * (y1 - y0));
}

}  // namespace furrow
