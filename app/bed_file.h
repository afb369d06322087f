// Beds from files (scene key bed.file): a packing read into a furrow Snapshot, so that a run
// can start from a bed another program made (LAMMPS, a script) or from a furrow snapshot, and
// two engines can start from one bed.
//
// Formats, chosen by the file's name:
//   *.csv          a header row naming the columns x, y, radius and optionally vx, vy, omega
//                  (any order, other columns ignored), then one grain a row; SI units (m, m/s,
//                  rad/s); '#' lines are comments.
//   *.h5 [:N]      a furrow snapshot: a bed-cache file (group /snapshot), or snapshot N of a
//                  run.h5 (default 0) as "run.h5:N".
//   anything else  a LAMMPS data file, atom_style sphere ("Atoms # sphere": id type diameter
//                  density x y z); its Velocities section (id vx vy vz wx wy wz) when present.
//                  Atoms of type 1 are grains; other types (a plate) are skipped. The density
//                  must be the scene's grains.density: the engine gives every grain that one.
//
// Every grain is checked: finite values, radius > 0, inside the container, and no two grains
// (nor a grain and a wall) overlapping by more than max_overlap of the smaller radius (default:
// the scene's watchdog.max_overlap). A file
// that fails is refused with "file:line: what is wrong" (the first few problems, all counted).
#pragma once

#include <stdexcept>
#include <string>

#include "engine/bed.h"
#include "engine/errors.h"
#include "engine/scene.h"
#include "engine/snapshot.h"

namespace furrow {

// A bed file that cannot be used is bad input (exit 2, engine/errors.h).
class BedFileError : public InputError {
 public:
  using InputError::InputError;
};

struct BedFileOptions {
  // Largest overlap allowed, as a fraction of the smaller radius; 0 = the scene's
  // watchdog.max_overlap (the run would stop at once above it). The paper's soft grains
  // (K_n = 1e5 N/m) overlap the floor by ~0.14 r under a 0.2 m bed.
  double max_overlap = 0.0;
};

// Reads the packing (dispatching on the file name as above), fills id, x, y, radius, mass
// (scene density), velocities and spins (zero when the file has none), container size and the
// free surface (FreeSurfaceHeight). Throws BedFileError.
Snapshot ReadBedFile(const std::string& path, const Scene& scene,
                     const BedFileOptions& options = {});

// The parsers on text in memory; `name` is the file name used in messages.
Snapshot ParseBedCsv(const std::string& text, const std::string& name, const Scene& scene,
                     const BedFileOptions& options = {});
Snapshot ParseLammpsDataBed(const std::string& text, const std::string& name, const Scene& scene,
                            const BedFileOptions& options = {});

// A bed for a run from scene.bed.file: the grains, their packing fraction and free surface.
PreparedBed LoadBedFile(const Scene& scene);

}  // namespace furrow
