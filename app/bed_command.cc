#include "app/bed_command.h"

#include <omp.h>

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "app/bed_cache.h"
#include "app/exit_codes.h"
#include "app/interrupt.h"
#include "app/machine.h"
#include "app/run_command.h"
#include "app/run_recorders.h"
#include "engine/errors.h"
#include "engine/model.h"
#include "engine/pipeline.h"

namespace furrow {

int BedCommand(const BedOptions& options) {
  InterruptGuard interrupt_guard;
  const Scene scene =
      LoadSceneForCommand(options.scene_path, options.overrides, options.seed, std::nullopt);
  const Model model = CompileModel(scene);
  const std::string dir = model.bed.cache ? BedCacheDir(model) : "";
  if (dir.empty()) {
    throw InputError(options.scene_path +
                     (model.bed.cache
                          ? ": no cache folder (set bed.cache_dir, XDG_CACHE_HOME or HOME)"
                          : ": bed.cache is false") +
                     "; furrow bed prepares beds for the cache only");
  }
  const std::string key = BedCacheKey(scene);
  // As `furrow run`: the scene's threads, at most the cores (app/machine.h).
  omp_set_num_threads(UsableThreads(model.threads, model.bed.grain_count));
  const std::string path = BedCachePath(dir, key);
  std::error_code error;
  // The run's own bed phase (engine/pipeline.h).
  ProgressObserver progress(!options.quiet);
  Pipeline pipeline(model, CachedBedSource(scene), InterruptRequested);
  pipeline.Observe(&progress);
  const RunOutcome& outcome = pipeline.Run(Phase::kBed);
  const PreparedBed& bed = pipeline.bed();
  if (outcome.status != RunStatus::kComplete) {
    std::cerr << "furrow: the bed " << key << " was not prepared (" << outcome.message
              << "); nothing was cached\n";
    return kExitStopped;
  }
  if (!bed.settled) {
    std::cerr << "furrow: the bed " << key << " did not settle (" << bed.note
              << "); it is not cached\n";
    return kExitStopped;
  }
  if (!std::filesystem::exists(path, error)) {
    std::cerr << "furrow: the bed " << key << " settled but could not be cached in " << dir << "\n";
    return kExitStopped;
  }
  if (!options.quiet) {
    // ObtainBed simulates nothing for a bed it found in the cache.
    std::fprintf(stderr, "bed %s: %zu grains, packing fraction %.3f, %s: %s\n", key.c_str(),
                 bed.grains.x.size(), bed.packing_fraction,
                 bed.from_cache ? "from the cache" : "settled now", path.c_str());
  }
  return kExitOk;
}

}  // namespace furrow
