#include "engine/diagnostics.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <vector>

#include "engine/neighbor_list.h"

namespace furrow {

namespace {

// Grains and pairs go in fixed blocks, summed block by block in order: the same numbers
// whatever the thread count.
constexpr int64_t kDiagnoseBlock = 2048;

void AddSpring(Diagnostics& d, double kn, double ks, double overlap, double xi, double rmin) {
  if (overlap <= 0.0) return;
  ++d.contacts;
  d.elastic_normal += 0.5 * kn * overlap * overlap;
  d.elastic_tangential += 0.5 * ks * xi * xi;
  d.max_overlap_ratio = std::max(d.max_overlap_ratio, overlap / rmin);
}

void AddGrains(const Model& model, const Grains& g, int64_t begin, int64_t end, Diagnostics& d) {
  for (int64_t k = begin; k < end; ++k) {
    const double reach = 2.0 * g.radius[k];
    const double past = std::max({-g.x[k] - reach, g.x[k] - reach - model.width, -g.y[k] - reach});
    if (past > d.past_walls) {
      d.past_walls = past;
      d.past_walls_grain = int32_t(k);
    }
    if (g.y[k] > d.highest) {
      d.highest = g.y[k];
      d.highest_grain = int32_t(k);
    }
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
}

// `v` if `keep`, else +0: a mask, which the compiler does not turn back into a branch (it
// did a conditional expression).
double KeptIf(bool keep, double v) {
  return std::bit_cast<double>(std::bit_cast<uint64_t>(v) & (uint64_t(0) - uint64_t(keep)));
}

// AddSpring for every pair of a block, the same numbers, with no branch that the processor
// guesses wrong (whether a pair touches was a coin toss it lost at every other pair) and the
// sums in registers (in `d`, the caller's array, each waited on its own store). A pair that
// does not touch adds +0, which changes no sum (they start at +0 and grow); the masks also
// keep the compiler from fusing a product into its sum, which it did not do in AddSpring.
// The division is only made for a ratio that may be above the largest so far (the bound is
// 2^-40 low, far beyond its rounding): it shares a unit with the square root, and now runs a
// few times a block. The look at ten thousand grains 0.74-0.78 -> 0.56-0.60 ns a grain-step
// (three paired benches, one thread).
void AddPairs(const Model& model, const State& state, int64_t begin, int64_t end, Diagnostics& d) {
  constexpr double kBelow = 1.0 - 0x1p-40;
  const Grains& g = state.grains;
  const PairList& pairs = state.pairs;
  const double half_kn = 0.5 * model.contact.kn, half_ks = 0.5 * model.contact.ks;
  double normal = d.elastic_normal, tangential = d.elastic_tangential;
  double max_ratio = d.max_overlap_ratio;
  int64_t contacts = d.contacts;
  for (int64_t p = begin; p < end; ++p) {
    const int32_t a = pairs.i[p], b = pairs.j[p];
    const double dx = g.x[b] - g.x[a], dy = g.y[b] - g.y[a];
    const double dist = std::sqrt(dx * dx + dy * dy);  // not hypot: 10x slower, no gain here
    const double overlap = g.radius[a] + g.radius[b] - dist;
    const double xi = pairs.xi[p];
    const bool touching = !(overlap <= 0.0);  // NaN counts, as in AddSpring
    contacts += touching;
    normal += KeptIf(touching, half_kn * overlap * overlap);
    tangential += KeptIf(touching, half_ks * xi * xi);
    const double rmin = std::min(g.radius[a], g.radius[b]);
    if (!(overlap < max_ratio * rmin * kBelow)) max_ratio = std::max(max_ratio, overlap / rmin);
  }
  d.elastic_normal = normal;
  d.elastic_tangential = tangential;
  d.max_overlap_ratio = max_ratio;
  d.contacts = contacts;
}

void AddBoundaries(const Model& model, const State& state, Diagnostics& d) {
  const Grains& g = state.grains;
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
    AddSpring(d, model.contact.kn, model.contact.ks, g.radius[k] - gap, walls.xi[c], g.radius[k]);
  }
  const BoundaryList& plate = state.plate_contacts;
  for (size_t c = 0; c < plate.grain.size(); ++c) {
    const int32_t k = plate.grain[c];
    double cx, cy;
    const PlatePose& pose = state.plate.pose;
    const double dist = pose.DistanceToCentreLine(g.x[k], g.y[k], cx, cy);
    AddSpring(d, model.plate.kn, model.plate.ks, g.radius[k] + pose.half_thickness - dist,
              plate.xi[c], g.radius[k]);
  }
}

void Combine(Diagnostics& total, const Diagnostics& part) {
  total.kinetic_energy += part.kinetic_energy;
  total.potential_energy += part.potential_energy;
  total.elastic_normal += part.elastic_normal;
  total.elastic_tangential += part.elastic_tangential;
  total.max_overlap_ratio = std::max(total.max_overlap_ratio, part.max_overlap_ratio);
  total.contacts += part.contacts;
  if (total.finite && !part.finite) {
    total.finite = false;
    total.first_bad_grain = part.first_bad_grain;
  }
  if (part.past_walls > total.past_walls) {
    total.past_walls = part.past_walls;
    total.past_walls_grain = part.past_walls_grain;
  }
  if (part.highest > total.highest) {
    total.highest = part.highest;
    total.highest_grain = part.highest_grain;
  }
}

}  // namespace

int64_t DiagnoseBlockCount(const State& state) {
  const int64_t n = int64_t(state.grains.size()), m = int64_t(state.pairs.size());
  return (n + kDiagnoseBlock - 1) / kDiagnoseBlock + (m + kDiagnoseBlock - 1) / kDiagnoseBlock;
}

std::array<Range, 2> DiagnoseBlocksOf(const State& state, Range grains, Range pairs) {
  const int64_t grain_blocks = (int64_t(state.grains.size()) + kDiagnoseBlock - 1) / kDiagnoseBlock;
  const auto first_in = [](Range items) {  // the blocks whose first item is in `items`
    return Range{(items.begin + kDiagnoseBlock - 1) / kDiagnoseBlock,
                 (items.end + kDiagnoseBlock - 1) / kDiagnoseBlock};
  };
  const Range own_pairs = first_in(pairs);
  return {first_in(grains), {grain_blocks + own_pairs.begin, grain_blocks + own_pairs.end}};
}

void DiagnoseBlock(const Model& model, const State& state, int64_t block, Diagnostics& d) {
  const int64_t n = int64_t(state.grains.size()), m = int64_t(state.pairs.size());
  const int64_t grain_blocks = (n + kDiagnoseBlock - 1) / kDiagnoseBlock;
  d = Diagnostics{};
  if (block < grain_blocks) {
    const int64_t first = block * kDiagnoseBlock;
    AddGrains(model, state.grains, first, std::min(n, first + kDiagnoseBlock), d);
  } else {
    const int64_t first = (block - grain_blocks) * kDiagnoseBlock;
    AddPairs(model, state, first, std::min(m, first + kDiagnoseBlock), d);
  }
}

Diagnostics DiagnoseTotal(const Model& model, const State& state,
                          std::span<const Diagnostics> parts) {
  Diagnostics total;
  for (const Diagnostics& part : parts) Combine(total, part);
  Diagnostics boundaries;
  AddBoundaries(model, state, boundaries);
  Combine(total, boundaries);
  total.elastic_energy = total.elastic_normal + total.elastic_tangential;
  return total;
}

Diagnostics Diagnose(const Model& model, const State& state) {
  const int64_t blocks = DiagnoseBlockCount(state);
  std::vector<Diagnostics> parts(static_cast<size_t>(blocks));
  for (int64_t b = 0; b < blocks; ++b) DiagnoseBlock(model, state, b, parts[size_t(b)]);
  return DiagnoseTotal(model, state, parts);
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
