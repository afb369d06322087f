// furrow: DEM of an inclined plate dragged through a granular bed.
// The command line: parses arguments and hands each subcommand to its module.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <iostream>

#include "app/bench_command.h"
#include "app/run_command.h"

namespace furrow {
const char* Version();
}

int main(int argc, char** argv) {
  using namespace furrow;
  CLI::App app{"furrow: an inclined plate dragged through a granular bed (2D DEM)"};
  app.set_version_flag("--version", Version());
  app.require_subcommand(1);

  RunOptions run;
  std::optional<int64_t> seed;
  CLI::App* run_cmd = app.add_subcommand("run", "simulate a scene and write its outputs");
  run_cmd->add_option("scene", run.scene_path, "scene file (TOML)")->required();
  run_cmd->add_option("-o,--out", run.out_dir, "output folder (default out/<scene name>)");
  run_cmd->add_option("--seed", seed, "random seed (overrides the scene's)")
      ->check(CLI::NonNegativeNumber);
  run_cmd->add_option("--threads", run.threads, "OpenMP threads (overrides the scene's)")
      ->check(CLI::PositiveNumber);
  run_cmd->add_option("--set", run.overrides, "override a scene value: key=value (repeatable)");
  run_cmd->add_flag("-q,--quiet", run.quiet, "no progress output");

  std::string check_path;
  std::vector<std::string> check_overrides;
  CLI::App* check_cmd = app.add_subcommand("check", "validate a scene file and run nothing");
  check_cmd->add_option("scene", check_path, "scene file (TOML)")->required();
  check_cmd->add_option("--set", check_overrides, "override a scene value: key=value");

  BenchOptions bench;
  CLI::App* bench_cmd =
      app.add_subcommand("bench", "grain-steps per second of the plow phase, per stage");
  bench_cmd->add_option("scene", bench.scene_path, "scene file (default: the paper's A60 V0.10)");
  bench_cmd->add_option("--steps", bench.steps, "timed steps per thread count")
      ->check(CLI::PositiveNumber);
  bench_cmd->add_option("--threads", bench.max_threads, "largest thread count (default: all)")
      ->check(CLI::PositiveNumber);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }

  try {
    if (*run_cmd) {
      if (seed) run.seed = uint64_t(*seed);
      return RunCommand(run);
    }
    if (*check_cmd) {
      if (!LoadSceneForCommand(check_path, check_overrides, {}, {})) return kExitBadInput;
      std::printf("%s: ok\n", check_path.c_str());
      return kExitOk;
    }
    if (*bench_cmd) return BenchCommand(bench);
  } catch (const std::exception& e) {
    std::cerr << "furrow: " << e.what() << "\n";
    return kExitStopped;
  }
  return kExitOk;
}
