// Snapshots of the grains in HDF5: the group layout of run.h5's /snapshots/NNNNN and of
// the bed cache's files (app/run_file.h, WriteSnapshotFile): datasets id, x, y, vx, vy,
// omega, radius, mass, dx, dy, [contacts]; attributes time, plate_displacement, drag,
// lift, has_plate, plate_* (the PlatePose), container_*, free_surface, grain_density.
#pragma once

#include <H5Cpp.h>

#include "engine/snapshot.h"

namespace furrow::h5io {

// Refuses (InputError) a snapshot whose arrays differ in length, before anything is written.
void ValidateSnapshot(const Snapshot& s);
void WriteSnapshotGroup(H5::Group& group, const Snapshot& s);
Snapshot ReadSnapshotGroup(const H5::Group& group);

}  // namespace furrow::h5io
