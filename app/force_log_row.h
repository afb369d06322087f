// One row of the force log: what the run loop measures at each log interval.
// Written to run.h5 (/series) and forces.csv, averaged into summary.json.
#pragma once

#include <cstdint>

namespace furrow {

struct ForceLogRow {
  double time = 0.0;               // s since the plate started moving; negative while relaxing
  double plate_x = 0.0;            // m, plate displacement along +x since it started moving
  double drag = 0.0;               // N/m (per m of cylinder length): horizontal force on the
                                   // plate opposing its motion, positive when it resists
  double lift = 0.0;               // N/m, vertical force on the plate, positive up
  double kinetic_energy = 0.0;     // J/m, of all grains (translation + rotation)
  double max_overlap_ratio = 0.0;  // largest overlap / radius over all contacts
  int64_t contacts = 0;            // number of active contacts
  int64_t step = 0;                // integration step index
};

}  // namespace furrow
