#include "engine/plate.h"

#include <cmath>

#include "engine/neighbor_list.h"

namespace furrow {

Plate PlacePlate(const PlateSpec& spec, double free_surface) {
  Plate plate;
  plate.present = true;
  plate.half_thickness = 0.5 * spec.thickness;
  plate.ux = std::cos(spec.angle);
  plate.uy = std::sin(spec.angle);
  const double y_low = free_surface - spec.depth + plate.half_thickness;
  const double y_high = free_surface + spec.height_above_surface - plate.half_thickness;
  plate.length = (y_high - y_low) / plate.uy;
  plate.y0 = y_low;
  // The rearmost end's cap reaches half a thickness behind its centre.
  const double x_rear_end = spec.rear_gap + plate.half_thickness;
  plate.x0 = plate.ux >= 0.0 ? x_rear_end : x_rear_end - plate.length * plate.ux;
  plate.x_at_build = plate.x0;
  return plate;
}

std::vector<bool> GrainsUnderPlate(const Grains& g, const Plate& plate) {
  std::vector<bool> under(g.size(), false);
  for (size_t k = 0; k < g.size(); ++k) {
    double cx, cy;
    under[k] = DistanceToPlate(plate, g.x[k], g.y[k], cx, cy) < g.radius[k] + plate.half_thickness;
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

void CompactBoundary(BoundaryList& list, const std::vector<int32_t>& new_index) {
  std::vector<bool> drop(list.grain.size());
  for (size_t c = 0; c < list.grain.size(); ++c) {
    drop[c] = new_index[list.grain[c]] < 0;
    list.grain[c] = new_index[list.grain[c]];
  }
  Compact(list.grain, drop);
  Compact(list.wall, drop);
  for (auto* v : {&list.xi, &list.fx, &list.fy, &list.cx, &list.cy}) Compact(*v, drop);
}

}  // namespace

void RemoveGrains(State& state, const std::vector<bool>& remove) {
  Grains& g = state.grains;
  std::vector<int32_t> new_index(g.size(), -1);
  int32_t next = 0;
  for (size_t k = 0; k < g.size(); ++k) {
    if (!remove[k]) new_index[k] = next++;
  }
  // Contact lists first (they index the old arrays), then the grain arrays.
  PairList& pairs = state.pairs;
  std::vector<bool> drop(pairs.size());
  for (size_t p = 0; p < pairs.size(); ++p) {
    drop[p] = new_index[pairs.i[p]] < 0 || new_index[pairs.j[p]] < 0;
    pairs.i[p] = new_index[pairs.i[p]];
    pairs.j[p] = new_index[pairs.j[p]];
  }
  for (auto* v : {&pairs.radius_sum, &pairs.damping, &pairs.xi, &pairs.fx, &pairs.fy, &pairs.fs}) {
    Compact(*v, drop);
  }
  Compact(pairs.i, drop);
  Compact(pairs.j, drop);
  CompactBoundary(state.walls, new_index);
  CompactBoundary(state.plate_contacts, new_index);

  Compact(g.id, remove);
  for (auto* v : {&g.x, &g.y, &g.vx, &g.vy, &g.omega, &g.fx, &g.fy, &g.torque, &g.radius,
                  &g.inv_mass, &g.inv_inertia, &g.x_ref, &g.y_ref, &state.x_build,
                  &state.y_build}) {
    Compact(*v, remove);
  }
}

}  // namespace furrow
