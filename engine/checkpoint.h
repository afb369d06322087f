// Restart files: the whole State of a Simulation in a binary format of the engine's own,
// so that N steps equal N/2 steps, a save, a load and N/2 steps, bit for bit.
//
// Layout (native byte order, checked on load by a byte-order mark):
//   "FURROWCK" (8 bytes), uint32 version, uint32 0x01020304, uint64 payload bytes,
//   payload, uint64 FNV-1a 64 hash of the payload.
// The payload holds the Model constants the steps read (dt, gravity, stiffnesses, box),
// then every array and scalar of State, each array as a uint64 length and its elements.
//
// The watchdog is re-armed on the loaded state: its energy reference is the energy at
// the load, with the plate's work counted from there.
#pragma once

#include <string>

#include "engine/model.h"
#include "engine/simulation.h"

namespace furrow {

inline constexpr uint32_t kCheckpointVersion = 5;

// Writes atomically (to path + ".tmp", then renamed). Throws IoError naming the path
// when the file cannot be written.
void SaveCheckpoint(const std::string& path, const Simulation& sim);

// Rebuilds the simulation saved in path. `model` must be the model the run was started
// with: a checkpoint whose time step, stiffnesses or box differ is refused. A missing,
// truncated, corrupt or foreign file throws InputError with the path and what is
// wrong; nothing is read out of bounds.
Simulation LoadCheckpoint(const std::string& path, const Model& model);

}  // namespace furrow
