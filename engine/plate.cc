#include "engine/plate.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace furrow {

PlatePose PlacePlate(const PlateShape& shape, double surface_y) {
  const double half = 0.5 * shape.thickness;
  const double ux = std::cos(shape.angle), uy = std::sin(shape.angle);
  const double lower_y = surface_y - shape.depth + half;
  const double upper_y = surface_y + shape.height_above_surface - half;
  const double length = (upper_y - lower_y) / uy;
  // The rearmost end's cap reaches half a thickness behind its centre.
  const double rear_end_x = shape.rear_gap + half;
  const double lower_x = ux >= 0.0 ? rear_end_x : rear_end_x - length * ux;
  return MakePlatePose(shape.angle, lower_x, lower_y, length, half);
}

std::vector<bool> GrainsUnderPlate(const Grains& g, const PlatePose& plate) {
  std::vector<bool> under(g.size(), false);
  for (size_t k = 0; k < g.size(); ++k) {
    double cx, cy;
    under[k] =
        plate.DistanceToCentreLine(g.x[k], g.y[k], cx, cy) < g.radius[k] + plate.half_thickness;
  }
  return under;
}

namespace {

template <typename T>
void Compact(std::vector<T>& v, const std::vector<bool>& remove) {
  size_t out = 0;
  for (size_t k = 0; k < v.size(); ++k) {
    if (!remove[k]) v[out++] = v[k];
  }
  v.resize(out);
}

// Applies `order` (entry k of the result is entry order[k] of v).
template <typename T>
void Permute(std::vector<T>& v, const std::vector<int32_t>& order) {
  std::vector<T> out(order.size());
  for (size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
  v = std::move(out);
}

void CompactBoundary(BoundaryList& list, const std::vector<int32_t>& new_index) {
  std::vector<bool> drop(list.grain.size());
  for (size_t c = 0; c < list.grain.size(); ++c) {
    drop[c] = new_index[list.grain[c]] < 0;
    list.grain[c] = new_index[list.grain[c]];
  }
  Compact(list.grain, drop);
  Compact(list.wall, drop);
  for (auto* v : {&list.xi, &list.damping, &list.fx, &list.fy, &list.cx, &list.cy}) {
    Compact(*v, drop);
  }
  Compact(list.dissipated, drop);
  Compact(list.at_edge, drop);
}

// Remaps a boundary list's grains and sorts it by grain again (the force loop takes
// each thread's grains as a contiguous run of it), walls of one grain in their order.
void RemapBoundary(BoundaryList& list, const std::vector<int32_t>& new_index) {
  for (int32_t& k : list.grain) k = new_index[k];
  std::vector<int32_t> order(list.grain.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int32_t a, int32_t b) { return list.grain[a] < list.grain[b]; });
  Permute(list.grain, order);
  Permute(list.wall, order);
  for (auto* v : {&list.xi, &list.damping, &list.fx, &list.fy, &list.cx, &list.cy}) {
    Permute(*v, order);
  }
  Permute(list.dissipated, order);
  Permute(list.at_edge, order);
}

template <typename F>
void ForEachGrainArray(State& state, F&& f) {
  Grains& g = state.grains;
  for (auto* v : {&g.x, &g.y, &g.vx, &g.vy, &g.omega, &g.fx, &g.fy, &g.torque, &g.radius,
                  &g.inv_mass, &g.inv_inertia, &g.x_ref, &g.y_ref, &state.x_build, &state.y_build,
                  &state.drag_dissipated}) {
    f(*v);
  }
}

}  // namespace

void RemoveGrains(State& state, const std::vector<bool>& remove) {
  Grains& g = state.grains;
  std::vector<int32_t> new_index(g.size(), -1);
  int32_t next = 0;
  for (size_t k = 0; k < g.size(); ++k) {
    if (!remove[k]) new_index[k] = next++;
  }
  // Contact lists first (they index the old arrays), then the grain arrays. The new
  // indices keep the old order, so the pair list stays sorted.
  PairList& pairs = state.pairs;
  std::vector<bool> drop(pairs.size());
  for (size_t p = 0; p < pairs.size(); ++p) {
    drop[p] = new_index[pairs.i[p]] < 0 || new_index[pairs.j[p]] < 0;
    pairs.i[p] = new_index[pairs.i[p]];
    pairs.j[p] = new_index[pairs.j[p]];
  }
  for (auto* v : {&pairs.damping, &pairs.xi, &pairs.fx, &pairs.fy, &pairs.fs}) {
    Compact(*v, drop);
  }
  Compact(pairs.i, drop);
  Compact(pairs.j, drop);
  CompactBoundary(state.walls, new_index);
  CompactBoundary(state.plate_contacts, new_index);

  Compact(g.id, remove);
  ForEachGrainArray(state, [&](std::vector<double>& v) { Compact(v, remove); });
  if (!state.kinematics.empty()) Compact(state.kinematics, remove);
}

void ReorderGrains(State& state, const std::vector<int32_t>& order) {
  Grains& g = state.grains;
  std::vector<int32_t> new_index(g.size());
  for (size_t k = 0; k < order.size(); ++k) new_index[order[k]] = int32_t(k);

  // Pairs: remapped, i < j again, then sorted by (i, j) for the rebuild's merge walk.
  PairList& pairs = state.pairs;
  const size_t m = pairs.size();
  for (size_t p = 0; p < m; ++p) {
    int32_t a = new_index[pairs.i[p]], b = new_index[pairs.j[p]];
    if (a > b) {
      // The pair's force is the one on i: it changes sign with the roles. The slip, and
      // so xi and fs, are the same seen from either grain (engine/forces.cc).
      std::swap(a, b);
      pairs.fx[p] = -pairs.fx[p];
      pairs.fy[p] = -pairs.fy[p];
    }
    pairs.i[p] = a;
    pairs.j[p] = b;
  }
  std::vector<int32_t> by_pair(m);
  std::iota(by_pair.begin(), by_pair.end(), 0);
  std::sort(by_pair.begin(), by_pair.end(), [&](int32_t a, int32_t b) {
    return pairs.i[a] != pairs.i[b] ? pairs.i[a] < pairs.i[b] : pairs.j[a] < pairs.j[b];
  });
  Permute(pairs.i, by_pair);
  Permute(pairs.j, by_pair);
  for (auto* v : {&pairs.damping, &pairs.xi, &pairs.fx, &pairs.fy, &pairs.fs}) {
    Permute(*v, by_pair);
  }
  RemapBoundary(state.walls, new_index);
  RemapBoundary(state.plate_contacts, new_index);

  Permute(g.id, order);
  ForEachGrainArray(state, [&](std::vector<double>& v) { Permute(v, order); });
  if (!state.kinematics.empty()) Permute(state.kinematics, order);
  // The gather lists index pairs by position: only a rebuild makes them anew.
  pairs.i_start.clear();
  pairs.j_start.clear();
  pairs.j_pair.clear();
}

}  // namespace furrow
