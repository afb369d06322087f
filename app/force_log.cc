#include "app/force_log.h"

#include <array>

namespace furrow {

namespace {

constexpr std::array<ForceLogColumn, 8> kColumns = {{
    {"time", "time_s", "s",
     "time since the plate started moving; negative during the relaxation before",
     &ForceLogRow::time},
    {"plate_x", "plate_x_m", "m", "plate displacement along +x since it started moving",
     &ForceLogRow::plate_x},
    {"drag", "drag_N_per_m", "N/m",
     "horizontal force of the grains on the plate per m of cylinder length, opposing its "
     "motion: positive when the grains resist the plate",
     &ForceLogRow::drag},
    {"lift", "lift_N_per_m", "N/m",
     "vertical force of the grains on the plate per m of cylinder length, positive up",
     &ForceLogRow::lift},
    {"kinetic_energy", "kinetic_energy_J_per_m", "J/m",
     "kinetic energy of all grains (translation + rotation) per m", &ForceLogRow::kinetic_energy},
    {"max_overlap_ratio", "max_overlap_ratio", "1",
     "largest contact overlap divided by the grain radius", &ForceLogRow::max_overlap_ratio},
    {"contacts", "contacts", "1", "number of active contacts", nullptr, &ForceLogRow::contacts},
    {"step", "step", "1", "integration step index", nullptr, &ForceLogRow::step},
}};

}  // namespace

std::span<const ForceLogColumn> ForceLogColumns() { return kColumns; }

std::string ForceCsvHeaderRow() {
  std::string row;
  for (const ForceLogColumn& c : kColumns) {
    if (!row.empty()) row += ',';
    row += c.csv;
  }
  return row;
}

std::string ForceLogMarkdown() {
  std::string out = "| `forces.csv` | `run.h5` /series | unit | meaning |\n|---|---|---|---|\n";
  for (const ForceLogColumn& c : kColumns) {
    out += std::string("| `") + c.csv + "` | `" + c.name + "` | " + c.unit + " | " + c.meaning +
           " |\n";
  }
  return out;
}

}  // namespace furrow
