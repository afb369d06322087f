// `furrow run SCENE`: load and check the scene, compile it, and run its pipeline (bed,
// seat, plate, relax, plow) with the outputs it asks for: run.h5, forces.csv,
// summary.json, frames, video, figures.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/scene.h"

namespace furrow {

struct RunOptions {
  std::string scene_path;
  std::string out_dir;                 // "" = out/<scene name>
  std::optional<uint64_t> seed;        // overrides the scene's seed
  std::optional<int> threads;          // overrides the scene's threads
  std::vector<std::string> overrides;  // --set key=value
  bool quiet = false;                  // no progress output
  bool force = false;                  // replace a run already in the output folder
};

// The scene with the command line's overrides; every problem goes to stderr and a scene
// with errors throws InputError.
Scene LoadSceneForCommand(const std::string& path, std::vector<std::string> overrides,
                          std::optional<uint64_t> seed = {}, std::optional<int> threads = {});

// Returns the exit code (app/exit_codes.h); throws InputError for bad input.
int RunCommand(const RunOptions& options);

}  // namespace furrow
