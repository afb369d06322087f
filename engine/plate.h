// The plate: a rigid segment of small thickness, placed into the settled bed at the
// scene's angle and depth, then driven horizontally at constant speed.
#pragma once

#include "engine/scene.h"
#include "engine/state.h"

namespace furrow {

// Geometry at the start. A < 90 deg: the lower edge is the rearmost point (the top
// leads, the paper's plate); A > 90 deg: the upper edge is rearmost (a bulldozer blade).
// The lowest point (thickness included) sits spec.depth below the free surface, the
// highest spec.height_above_surface above it, the rearmost spec.rear_gap from x = 0.
Plate PlacePlate(const PlateSpec& spec, double free_surface);

// Marks the grains the plate overlaps (they are removed before the plate relaxes).
std::vector<bool> GrainsUnderPlate(const Grains& grains, const Plate& plate);

// Removes the marked grains from every array and contact list, keeping the history
// of the contacts between grains that stay.
void RemoveGrains(State& state, const std::vector<bool>& remove);

}  // namespace furrow
