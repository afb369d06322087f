// `furrow bench [SCENE]`: grain-steps per second of the plow phase, with the time of
// each stage of the step, on one thread and on all threads (LAMMPS-style table).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace furrow {

// The scene bench runs when given none: found in the working folder, else next to the
// executable (build/furrow -> scenes/ of its checkout), else in the source tree it was
// built from.
inline constexpr const char* kBenchScene = "scenes/paper/A60_V0.10.toml";

struct BenchOptions {
  std::string scene_path;       // "" = kBenchScene
  int steps = 4000;             // timed plow steps per thread count
  bool steps_given = false;     // --steps was on the command line (the scaling table sizes its own)
  int max_threads = 0;          // 0 = all the machine has
  std::vector<int64_t> grains;  // --grains: the scaling table over these bed sizes
};

// Returns the exit code: 3 when the bench's run went unstable (no speed is reported then).
int BenchCommand(const BenchOptions& options);

// kBenchScene where it is found (see above); InputError naming the places looked at.
std::string DefaultBenchScene();

}  // namespace furrow
