#include "app/force_log.h"

#include <array>

namespace furrow {

namespace {

constexpr std::array<ForceLogColumn, 18> kColumns = {{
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
    {"edge_drag", "edge_drag_N_per_m", "N/m",
     "the part of the drag on the plate's two rounded edges (the rest is on its flat faces)",
     &ForceLogRow::edge_drag},
    {"edge_lift", "edge_lift_N_per_m", "N/m", "the part of the lift on the plate's rounded edges",
     &ForceLogRow::edge_lift},
    {"kinetic_energy", "kinetic_energy_J_per_m", "J/m",
     "kinetic energy of all grains (translation + rotation) per m", &ForceLogRow::kinetic_energy},
    {"max_overlap_ratio", "max_overlap_ratio", "1",
     "largest contact overlap divided by the grain radius", &ForceLogRow::max_overlap_ratio},
    {"contacts", "contacts", "1", "number of active contacts", nullptr, &ForceLogRow::contacts},
    {"step", "step", "1", "integration step index", nullptr, &ForceLogRow::step},
    {"plate_work", "plate_work_J_per_m", "J/m",
     "work done on the grains by the plate since the relaxation began", &ForceLogRow::plate_work},
    {"potential_energy", "potential_energy_J_per_m", "J/m",
     "change of the grains' gravitational energy since the relaxation began",
     &ForceLogRow::potential_energy},
    {"elastic_energy", "elastic_energy_J_per_m", "J/m",
     "energy stored in the contact springs (normal and tangential)", &ForceLogRow::elastic_energy},
    {"dissipated_normal", "dissipated_normal_J_per_m", "J/m",
     "dissipated by the normal dashpots since the relaxation began",
     &ForceLogRow::dissipated_normal},
    {"dissipated_tangential", "dissipated_tangential_J_per_m", "J/m",
     "dissipated by the tangential dashpots since the relaxation began",
     &ForceLogRow::dissipated_tangential},
    {"dissipated_sliding", "dissipated_sliding_J_per_m", "J/m",
     "dissipated by Coulomb sliding since the relaxation began", &ForceLogRow::dissipated_sliding},
    {"dissipated_drag", "dissipated_drag_J_per_m", "J/m",
     "dissipated by the relaxation's background drag", &ForceLogRow::dissipated_drag},
    {"balance_error", "balance_error_J_per_m", "J/m",
     "the energy budget's remainder: change of kinetic, gravitational and elastic energy plus "
     "all dissipation minus the plate's work, since the relaxation began",
     &ForceLogRow::balance_error},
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
