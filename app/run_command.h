// `furrow run SCENE`: load and check the scene, prepare (or reuse) the bed, insert the
// plate, relax, plow, and write run.h5, forces.csv, summary.json (and frames, video).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/bed.h"
#include "engine/scene.h"

namespace furrow {

// Exit codes (STYLE.md): 0 success, 2 bad input (nothing ran), 3 the run stopped.
inline constexpr int kExitOk = 0;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitStopped = 3;

struct RunOptions {
  std::string scene_path;
  std::string out_dir;                     // "" = out/<scene name>
  std::optional<uint64_t> seed;            // overrides the scene's seed
  std::optional<int> threads;              // overrides the scene's threads
  std::vector<std::string> overrides;      // --set key=value
  bool quiet = false;                      // no progress output
};

// Loads a scene with the command line's overrides; prints every problem to stderr.
// Returns nothing when the scene has errors.
std::optional<Scene> LoadSceneForCommand(const std::string& path,
                                         std::vector<std::string> overrides,
                                         std::optional<uint64_t> seed,
                                         std::optional<int> threads);

// The prepared bed for a scene: from the cache when one with the same parameters and
// seed exists, else settled now (and cached). `log` gets one line saying which.
PreparedBed ObtainBed(const Scene& scene, bool show_progress);

int RunCommand(const RunOptions& options);

}  // namespace furrow
