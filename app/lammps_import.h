// Reading a LAMMPS run of an exported scene (app/lammps_deck.h) back: the text LAMMPS wrote
// (rows.txt, snap_NNNNN.dump, log.lammps) and the export's own export.json, turned into furrow's
// force-log rows and snapshots. Parsing only: app/lammps_commands.cc writes the run folder.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/force_log.h"
#include "engine/scene.h"
#include "engine/snapshot.h"

namespace furrow {

// A file that is not what the export's LAMMPS run writes: "file:line: what is wrong".
class LammpsImportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What export.json records.
struct LammpsExportInfo {
  std::string furrow_version;
  std::string scene_path;
  std::string scene_text;
  std::vector<std::string> overrides;
  uint64_t seed = 0;
  double dt = 0.0;
  double free_surface = 0.0;
  double packing_fraction = 0.0;
  int64_t bed_grains = 0;
  std::string bed_note;
  int64_t relax_steps = 0, plow_steps = 0, log_every = 1;
  std::vector<int64_t> snapshot_steps;
  int plate_discs = 0;
};
LammpsExportInfo ParseLammpsExportInfo(const std::string& text, const std::string& name);

// rows.txt: '#' lines, then "time plate_x drag lift kinetic_energy step" rows. LAMMPS logs
// neither overlaps nor contacts: max_overlap_ratio is NaN and contacts -1 in every row.
std::vector<ForceLogRow> ParseLammpsRows(const std::string& text, const std::string& name);

// A custom dump of one step with columns id x y vx vy omegaz radius mass (any order; more
// columns are ignored). Returns the grains sorted by id, ids as furrow's (LAMMPS id - 1), and
// sets `step` to the dump's timestep.
Snapshot ParseLammpsDump(const std::string& text, const std::string& name, int64_t* step);

// From log.lammps: the version line and the plow's loop times ("Loop time of T on P procs for
// N steps with M atoms" after the line "furrow: phase plow").
struct LammpsTiming {
  std::string version;        // e.g. "29 Sep 2021 - Update 2"
  double plow_seconds = 0.0;  // summed loop times of the plow's runs
  int64_t plow_steps = 0;
  double plow_atom_steps = 0.0;  // sum of N M (plate disks included)
  int procs = 0;
};
LammpsTiming ParseLammpsLog(const std::string& text, const std::string& name);

// A whole LAMMPS run in furrow's terms.
struct LammpsRun {
  LammpsExportInfo info;
  Scene scene;  // parsed from the exported text and overrides
  std::vector<ForceLogRow> rows;
  std::vector<Snapshot> snapshots;  // completed: time, displacement, forces, plate, dx, dy
  LammpsTiming timing;
  int64_t grains_plowed = 0;            // grains after the plate went in
  double grain_steps_per_second = 0.0;  // plow phase, from the loop times
};

// Reads dir/export.json, dir/rows.txt, dir/snap_*.dump and dir/log.lammps (optional: no
// timing without it). Throws LammpsImportError.
LammpsRun ReadLammpsRun(const std::string& dir);

}  // namespace furrow
