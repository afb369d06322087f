// The plate: placed into the settled bed at the scene's angle and depth by the one
// placement function, then driven horizontally at constant speed; and the changes of
// the grain arrays that keep every contact's history with its grains (removal of the
// grains the plate overlaps, reordering).
#pragma once

#include <cstdint>
#include <vector>

#include "engine/model.h"
#include "engine/plate_pose.h"
#include "engine/state.h"

namespace furrow {

// The plate of `shape` over a free surface at height surface_y. A < 90 deg: the lower
// edge is the rearmost point (the top leads, the paper's plate); A > 90 deg: the upper
// edge is rearmost (a bulldozer blade). The capsule's lowest point (thickness included)
// sits shape.depth below the surface, its highest shape.height_above_surface above it,
// its rearmost shape.rear_gap from the left wall (x = 0). Scene validation calls this
// with the target surface bed.depth, the engine with the settled bed's measured surface.
PlatePose PlacePlate(const PlateShape& shape, double surface_y);

// Marks the grains the plate overlaps (they are removed before the plate relaxes).
std::vector<bool> GrainsUnderPlate(const Grains& grains, const PlatePose& plate);

// Removes the marked grains from every array and contact list, keeping the history
// of the contacts between grains that stay.
void RemoveGrains(State& state, const std::vector<bool>& remove);

// Puts grain order[k] at index k (a permutation: for cache locality, grains close in
// space close in memory), remapping every contact list and re-sorting it so that each
// contact keeps its history and the lists stay in the order a rebuild expects.
void ReorderGrains(State& state, const std::vector<int32_t>& order);

}  // namespace furrow
