// The force log: one row per log interval of a run, and the one description of its
// columns (name, unit, meaning) from which forces.csv's header, run.h5's /series
// datasets and their attributes, both readers and the README's table are made.
#pragma once

#include <cstdint>
#include <span>
#include <string>

namespace furrow {

struct ForceLogRow {
  double time = 0.0;               // s since the plate started moving; negative while relaxing
  double plate_x = 0.0;            // m, plate displacement along +x since it started moving
  double drag = 0.0;               // N/m, see kSignConvention
  double lift = 0.0;               // N/m, see kSignConvention
  double kinetic_energy = 0.0;     // J/m, of all grains (translation + rotation)
  double max_overlap_ratio = 0.0;  // largest overlap / radius over all contacts
  int64_t contacts = 0;            // number of active contacts
  int64_t step = 0;                // integration step index
  // (Members below were added later: a brace list of the first eight still fills those.)
  double edge_drag = 0.0;  // N/m, the part of drag and lift on the plate's two ...
  double edge_lift = 0.0;  // ... rounded edges (the rest is on its flat faces)
  // The energy budget since the relaxation began (engine/diagnostics.h), J/m.
  double plate_work = 0.0;
  double potential_energy = 0.0;  // change of the grains' gravitational energy
  double elastic_energy = 0.0;    // stored in the contact springs now
  double dissipated_normal = 0.0, dissipated_tangential = 0.0, dissipated_sliding = 0.0;
  double dissipated_drag = 0.0;
  double balance_error = 0.0;  // what the budget leaves over
};

// What the signs and units of the forces mean, in every file that holds them.
inline constexpr const char* kSignConvention =
    "drag: horizontal force of the grains on the plate opposing its motion (+x), positive when "
    "it resists; lift: vertical force on the plate, positive up; forces per m of cylinder length "
    "(N/m); time: s since the plate started moving, negative during the relaxation before";

struct ForceLogColumn {
  const char* name;                       // run.h5 /series/<name>
  const char* csv;                        // forces.csv header
  const char* unit;                       // SI; "1" for a pure number
  const char* meaning;                    // one line
  double ForceLogRow::*real = nullptr;    // the member, for a real column ...
  int64_t ForceLogRow::*count = nullptr;  // ... or an integer one

  bool integer() const { return count != nullptr; }
  double Real(const ForceLogRow& row) const { return row.*real; }
  int64_t Count(const ForceLogRow& row) const { return row.*count; }
};

// In row order.
std::span<const ForceLogColumn> ForceLogColumns();

// "time_s,plate_x_m,...": forces.csv's header row.
std::string ForceCsvHeaderRow();

// The README's table of the columns (between its force-log markers).
std::string ForceLogMarkdown();

}  // namespace furrow
