#include "app/bed_command.h"

#include <omp.h>

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "app/bed_cache.h"
#include "app/interrupt.h"
#include "app/run_command.h"

namespace furrow {

int BedCommand(const BedOptions& options) {
  InterruptGuard interrupt_guard;
  std::optional<Scene> scene =
      LoadSceneForCommand(options.scene_path, options.overrides, options.seed, std::nullopt);
  if (!scene) return kExitBadInput;
  const std::string dir = scene->bed.cache ? BedCacheDir(*scene) : "";
  if (dir.empty()) {
    std::cerr << "furrow: " << options.scene_path
              << (scene->bed.cache ? ": no cache folder (set bed.cache_dir, XDG_CACHE_HOME or HOME)"
                                   : ": bed.cache is false")
              << "; furrow bed prepares beds for the cache only\n";
    return kExitBadInput;
  }
  const std::string key = BedCacheKey(*scene);
  omp_set_num_threads(scene->threads);  // as `furrow run`: the scene's, not every core
  const PreparedBed bed = ObtainBed(*scene, !options.quiet);
  if (InterruptRequested()) {
    std::cerr << "furrow: interrupted while preparing the bed " << key << "; nothing was cached\n";
    return kExitStopped;
  }
  if (!bed.settled) {
    std::cerr << "furrow: the bed " << key << " did not settle (" << bed.note
              << "); it is not cached\n";
    return kExitStopped;
  }
  const std::string path = BedCachePath(dir, key);
  std::error_code error;
  if (!std::filesystem::exists(path, error)) {
    std::cerr << "furrow: the bed " << key << " settled but could not be cached in " << dir << "\n";
    return kExitStopped;
  }
  if (!options.quiet) {
    // ObtainBed simulates nothing for a bed it found in the cache.
    std::fprintf(stderr, "bed %s: %zu grains, packing fraction %.3f, %s: %s\n", key.c_str(),
                 bed.grains.x.size(), bed.packing_fraction,
                 bed.settle_time > 0.0 ? "settled now" : "from the cache", path.c_str());
  }
  return kExitOk;
}

}  // namespace furrow
