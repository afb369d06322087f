// O(N) neighbour search: a cell grid bins the grains, then a Verlet half list of pairs
// closer than r_i + r_j + skin is kept until some grain has moved half a skin. The
// same rebuild collects the few grains near each wall and near the plate, and carries
// the tangential history of every surviving contact over: grain pairs by a merge walk
// over the old list (whose indices removals and reorderings keep up to date), wall and
// plate contacts by the key of the grain's id and the boundary.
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
inline uint32_t BoundaryKeyId(int32_t boundary) { return 0xFFFFFFF0u + uint32_t(-boundary); }
inline bool IsBoundaryKeyId(uint32_t id) { return id >= 0xFFFFFFF0u; }

// PairList::force_span and max_j_before from i, j and i_start: a rebuild sets them, and
// so must whatever gives a state its lists otherwise (a checkpoint, Simulation::RestoreState).
void IndexPairGroups(PairList& pairs);

// True when the lists may have missed a contact: a grain moved more than half the skin,
// or a grain and the plate together closed more than the skin, since the last build.
// max_displacement is the largest grain displacement since the build (from KickDrift).
bool NeedsRebuild(const Model& model, const Plate& plate, double max_displacement);

// Work-shared: inside a parallel region every thread calls it (it ends with the lists
// built and every thread past them); outside one, the calling thread does it all.
void BuildNeighborLists(const Model& model, State& state);

// Each entry's normal damping: the grain against a body of infinite mass, with the wall's
// K_n or the plate's (a constant of the list, as a pair's is of the pair list: a square root
// and a division less for every contact at every step, the walls' stage 0.96 -> 0.75 ns a
// grain-step at a thousand grains, 0.51 -> 0.39 at ten thousand).
void SetBoundaryDamping(const Model& model, const Grains& g, BoundaryList& list);

// The same for a thread that builds the lists alone, wherever it runs: inside the parallel
// region of a caller that steps several simulations at once, one a thread, the work-shared
// build would bind to that region's team and crash (measured).
void BuildNeighborListsAlone(const Model& model, State& state);

}  // namespace furrow
