// Beds of any size for `furrow bench --grains N`: below the scene's own bed, a narrower
// box prepared as usual; above it, copies of the scene's settled bed side by side in a
// box as many times wider. Preparing a bed of a million grains would take an hour on this
// machine; the copies have the packing, the contacts and their springs of a prepared bed,
// so the time per grain-step is that of a real bed of that size.
#pragma once

#include <cstdint>

#include "engine/bed.h"
#include "engine/scene.h"

namespace furrow {

struct BenchBed {
  Scene scene;  // the box widened (or narrowed) to hold the bed
  PreparedBed bed;
  int copies = 1;  // of the scene's own bed side by side (1: prepared in a box of its own)
};

// A bed of about `grains` grains (a whole number of copies above the scene's own count).
BenchBed MakeBenchBed(const Scene& scene, int64_t grains);

// `copies` of `tile` (a bed in a box `width` wide) side by side: grain ids and contact
// springs carried over, wall springs kept only where a wall still is.
PreparedBed TileBed(const PreparedBed& tile, double width, int copies);

}  // namespace furrow
