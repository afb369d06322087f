// O(N) neighbour search: a cell grid bins the grains, then a Verlet half list of pairs
// closer than r_i + r_j + skin is kept until some grain has moved half a skin. The
// same rebuild collects the few grains near each wall and near the plate, and carries
// the tangential history of every surviving contact over, keyed by the grains' ids.
#pragma once

#include <cstdint>

#include "engine/model.h"
#include "engine/state.h"

namespace furrow {

// Key of a contact: Box2D's B2_SHAPE_PAIR_KEY. Walls and the plate use the reserved
// ids 0xFFFFFFF0 + k so that their keys never collide with a grain pair.
inline uint64_t PairKey(uint32_t a, uint32_t b) {
  return a < b ? (uint64_t(a) << 32 | b) : (uint64_t(b) << 32 | a);
}
inline uint32_t BoundaryId(int32_t wall) { return 0xFFFFFFF0u + uint32_t(-wall); }

// True when the lists may have missed a contact: a grain moved more than half the skin,
// or a grain and the plate together closed more than the skin, since the last build.
// max_displacement is the largest grain displacement since the build (from KickDrift).
bool NeedsRebuild(const Model& model, const Plate& plate, double max_displacement);

void BuildNeighborLists(const Model& model, State& state);

// Distance from (px, py) to the plate's centre line; (cx, cy) the closest point on it.
double DistanceToPlate(const Plate& plate, double px, double py, double& cx, double& cy);

}  // namespace furrow
