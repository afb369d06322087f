// Whole-state measures for the log and the watchdog: energies, the largest overlap,
// the number of contacts. A separate pass, run every few steps, so that the force loop
// carries no reductions.
#pragma once

#include <cstdint>

#include "engine/model.h"
#include "engine/state.h"

namespace furrow {

struct Diagnostics {
  double kinetic_energy = 0.0;    // J (per m of cylinder), translation + rotation
  double potential_energy = 0.0;  // J, gravity, from y = 0
  double elastic_energy = 0.0;    // J, stored in the contact springs
  double max_overlap_ratio = 0.0; // largest overlap / smaller radius of the contact
  int64_t contacts = 0;           // touching grain-grain, grain-wall and grain-plate
  bool finite = true;             // no NaN or infinity in positions or velocities
  int32_t first_bad_grain = -1;   // a grain with non-finite state
};

Diagnostics Diagnose(const Model& model, const State& state);

}  // namespace furrow
