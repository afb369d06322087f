// The prepared-bed cache: a settled bed, whole (the grains with their velocities and spins,
// every contact's tangential spring, and the settings it was prepared with), saved in HDF5
// under a key that hashes every parameter the bed depends on, so the nine paper cases that
// share a seed settle their bed once, and a run starts from it as from a checkpoint.
//
// Several processes (a study's runs, a Slurm array) may need the same bed at once: ObtainBed
// holds a BedCacheLock around "load it, else settle and save it", so one settles it and the
// others wait, then read it; saves are atomic (temporary file + rename), so a reader never
// sees half a file.
//
// Key: FNV-1a 64 over a canonical text of the values (doubles printed %.17g), stable across runs
// and machines. It covers grains, contact, container, bed settings (not bed.cache and
// bed.cache_dir), seed, time step and furrow's version; not the plate, output, render, analysis
// or thread count (results do not depend on the thread count), nor the neighbour skin (it
// changes no grain's motion: tests/engine/simulation_test.cc).
#pragma once

#include <iostream>
#include <optional>
#include <string>

#include "engine/bed.h"
#include "engine/model.h"
#include "engine/pipeline.h"
#include "engine/scene.h"
#include "engine/snapshot.h"

namespace furrow {

// The text the key hashes, one "name = value" per line (for logs and debugging).
std::string BedCacheCanonicalText(const Scene& scene);
// 16 lower-case hex digits (FNV-1a 64, engine/fnv1a.h, of the canonical text).
std::string BedCacheKey(const Scene& scene);

// bed.cache_dir if set, else $XDG_CACHE_HOME/furrow (when absolute), else $HOME/.cache/furrow;
// "" when none can be found (then nothing is cached).
std::string BedCacheDir(const Model& model);
// dir/bed-<key>.h5
std::string BedCachePath(const std::string& dir, const std::string& key);

// The cached bed (its packing fraction left to the caller), or nullopt when there is none.
// A file that cannot be read, is not a consistent snapshot or was written under another
// key or format is ignored with a warning (the bed is rebuilt).
std::optional<PreparedBed> LoadCachedBed(const std::string& dir, const std::string& key,
                                         std::ostream& warnings = std::cerr);

// Saves the bed: written to a temporary file in dir, then renamed into place, so a parallel run
// never reads half a file. Creates dir. A failure is a warning (the run goes on without a
// cache); returns whether the bed was saved.
// `settings`: the canonical text the key hashes (BedCacheCanonicalText), kept with the bed.
bool SaveCachedBed(const std::string& dir, const std::string& key, const PreparedBed& bed,
                   const std::string& settings, std::ostream& warnings = std::cerr);

// dir/bed-<key>.lock
std::string BedCacheLockPath(const std::string& dir, const std::string& key);

// An exclusive lock on one bed of the cache, held for the object's lifetime: flock(2) on
// dir/bed-<key>.lock (created with dir; the empty file stays). The kernel drops a flock when
// its holder exits, however it dies, so a killed process never leaves a stale lock. Waiting
// ends early when the process is asked to stop (InterruptRequested, app/interrupt.h): the
// caller then goes on unlocked and stops at its next check. Where the lock cannot be taken
// (no flock on the file system, no permission) it is not held, with a warning: two processes
// may then settle the same bed, but the cache still never holds half a file. Not for nesting:
// a second lock on the same bed in the same process would wait for ever.
class BedCacheLock {
 public:
  BedCacheLock(const std::string& dir, const std::string& key, std::ostream& warnings = std::cerr);
  ~BedCacheLock();
  BedCacheLock(const BedCacheLock&) = delete;
  BedCacheLock& operator=(const BedCacheLock&) = delete;

  bool held() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

// The prepared bed of a scene: read from bed.file when it names one; else from the cache
// when one with the same parameters and seed exists (and bed.cache is on), else settled
// now (and cached when it settled).
PreparedBed ObtainBed(const Scene& scene, const Model& model, const SettleProgress& progress = {});

// ObtainBed as the pipeline's bed phase (engine/pipeline.h).
BedSource CachedBedSource(const Scene& scene);

}  // namespace furrow
