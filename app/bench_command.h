// `furrow bench [SCENE]`: grain-steps per second of the plow phase, with the time of
// each stage of the step, on one thread and on all threads (LAMMPS-style table).
#pragma once

#include <string>

namespace furrow {

struct BenchOptions {
  std::string scene_path = "scenes/paper/A60_V0.10.toml";
  int steps = 4000;     // timed plow steps per thread count
  int max_threads = 0;  // 0 = all the machine has
};

int BenchCommand(const BenchOptions& options);

}  // namespace furrow
