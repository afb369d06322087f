#include "engine/diagnostics.h"

#include <algorithm>
#include <cmath>

#include "engine/neighbor_list.h"

namespace furrow {

Diagnostics Diagnose(const Model& model, const State& state) {
  Diagnostics d;
  const Grains& g = state.grains;
  for (size_t k = 0; k < g.size(); ++k) {
    const double m = g.Mass(k);
    const double v2 = g.vx[k] * g.vx[k] + g.vy[k] * g.vy[k];
    const double inertia = 1.0 / g.inv_inertia[k];
    d.kinetic_energy += 0.5 * m * v2 + 0.5 * inertia * g.omega[k] * g.omega[k];
    d.potential_energy += m * model.gravity * g.y[k];
    if (d.finite && !(std::isfinite(g.x[k]) && std::isfinite(g.y[k]) && std::isfinite(v2) &&
                      std::isfinite(g.omega[k]))) {
      d.finite = false;
      d.first_bad_grain = int32_t(k);
    }
  }
  auto spring = [&](double kn, double ks, double overlap, double xi, double rmin) {
    if (overlap <= 0.0) return;
    ++d.contacts;
    d.elastic_normal += 0.5 * kn * overlap * overlap;
    d.elastic_tangential += 0.5 * ks * xi * xi;
    d.max_overlap_ratio = std::max(d.max_overlap_ratio, overlap / rmin);
  };
  const PairList& pairs = state.pairs;
  for (size_t p = 0; p < pairs.size(); ++p) {
    const int32_t a = pairs.i[p], b = pairs.j[p];
    const double dx = g.x[b] - g.x[a], dy = g.y[b] - g.y[a];
    const double dist = std::sqrt(dx * dx + dy * dy);  // not hypot: 10x slower, no gain here
    spring(model.contact.kn, model.contact.ks, pairs.radius_sum[p] - dist, pairs.xi[p],
           std::min(g.radius[a], g.radius[b]));
  }
  const BoundaryList& walls = state.walls;
  for (size_t c = 0; c < walls.grain.size(); ++c) {
    const int32_t k = walls.grain[c];
    double gap = 0.0;
    switch (walls.wall[c]) {
      case kWallLeft:
        gap = g.x[k];
        break;
      case kWallRight:
        gap = model.width - g.x[k];
        break;
      case kWallBottom:
        gap = g.y[k];
        break;
    }
    spring(model.contact.kn, model.contact.ks, g.radius[k] - gap, walls.xi[c], g.radius[k]);
  }
  const BoundaryList& plate = state.plate_contacts;
  for (size_t c = 0; c < plate.grain.size(); ++c) {
    const int32_t k = plate.grain[c];
    double cx, cy;
    const PlatePose& pose = state.plate.pose;
    const double dist = pose.DistanceToCentreLine(g.x[k], g.y[k], cx, cy);
    spring(model.plate.kn, model.plate.ks, g.radius[k] + pose.half_thickness - dist, plate.xi[c],
           g.radius[k]);
  }
  d.elastic_energy = d.elastic_normal + d.elastic_tangential;
  return d;
}

EnergyMark MarkEnergy(const Diagnostics& d, const State& state) {
  return {d.kinetic_energy, d.potential_energy, d.elastic_energy, state.energy};
}

EnergyBudget BudgetSince(const EnergyMark& mark, const Diagnostics& d, const State& state) {
  const EnergyLedger& now = state.energy;
  const EnergyLedger& then = mark.ledger;
  EnergyBudget b;
  b.plate_work = now.plate_work - then.plate_work;
  b.kinetic = d.kinetic_energy - mark.kinetic;
  b.potential = d.potential_energy - mark.potential;
  b.elastic = d.elastic_energy - mark.elastic;
  b.normal_damping = now.normal_damping - then.normal_damping;
  b.tangential_damping = now.tangential_damping - then.tangential_damping;
  b.sliding = now.sliding - then.sliding;
  b.drag = now.drag - then.drag;
  return b;
}

}  // namespace furrow
