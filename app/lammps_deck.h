// `furrow export-lammps`: a scene and its prepared bed as a LAMMPS input deck that runs the same
// sequence as `furrow run` (re-seat the bed under the pour's drag, insert the plate, relax it,
// plow) with the same contact law, as far as LAMMPS allows. docs/VALIDATION.md lists where the
// two models still differ; README (written next to the deck) lists every number and its source.
//
// Files written to the export folder:
//   in.furrow     the deck (run: lmp -in in.furrow; needs the GRANULAR package)
//   bed.data      the bed, a LAMMPS data file (atom_style sphere, atom type 1)
//   plate.lmp     the plate: create_atoms lines of its chain of frozen disks (atom type 2)
//   scene.toml    the scene text (with the overrides it was exported with as comments)
//   export.json   what `furrow import-lammps` needs (scene text, overrides, schedule)
//   README        every parameter, its value, unit and where it came from
// LAMMPS writes there: log.lammps, rows.txt (the force log) and snap_NNNNN.dump (snapshots).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/bed.h"
#include "engine/scene.h"
#include "engine/state.h"

namespace furrow {

struct LammpsExportOptions {
  // Centre-to-centre spacing of the plate's disks, m; 0 = a quarter of the plate thickness.
  double disc_spacing = 0.0;
};

// LAMMPS's `damping tsuji` turns the coefficient given in pair_coeff into
// eta = 1.2728 - 4.2783 e + 11.087 e^2 - 22.348 e^3 + 27.467 e^4 - 18.022 e^5 + 4.8218 e^6
// and damps with eta sqrt(m_eff k_n): furrow's c_n = 2 beta sqrt(m_eff K_n) per pair when
// eta = 2 beta. The first is that polynomial, the second its inverse on [0, 1] (bisection).
double LammpsTsujiEta(double coefficient);
double LammpsTsujiCoefficientFor(double eta);

// When the run writes what: the same steps as `furrow run` (app/run_command.cc).
struct LammpsSchedule {
  double dt = 0.0;                       // s
  int64_t reseat_chunk = 500;            // steps between the re-seat's kinetic-energy checks
  int64_t reseat_chunks = 0;             // at most this many (1 s of simulated time)
  double reseat_kinetic_energy = 1e-12;  // J a grain: at rest below this
  int64_t relax_steps = 0;
  int64_t plow_steps = 0;
  int64_t log_every = 1;                // steps between force-log rows
  std::vector<int64_t> snapshot_steps;  // plow steps (from the start of plowing) of snapshots
};
LammpsSchedule MakeLammpsSchedule(const Scene& scene);

// One number of the deck: what it is, its value, unit, and where it came from.
struct LammpsParameter {
  std::string name;
  double value = 0.0;
  std::string unit;
  std::string source;
};

struct LammpsExport {
  std::string deck;         // in.furrow
  std::string bed_data;     // bed.data
  std::string plate_atoms;  // plate.lmp
  std::string scene_text;   // scene.toml
  std::string export_json;  // export.json
  std::string readme;       // README
  std::vector<LammpsParameter> parameters;
  PlatePose plate;  // where the plate starts
  int plate_discs = 0;
};

// The export of a scene (already loaded with `overrides`, recorded for the import) and its bed.
LammpsExport MakeLammpsExport(const Scene& scene, const PreparedBed& bed,
                              const std::vector<std::string>& overrides,
                              const LammpsExportOptions& options = {});

// Writes the files into dir (created if needed). Throws IoError naming the file.
void WriteLammpsExport(const std::string& dir, const LammpsExport& exported);

}  // namespace furrow
