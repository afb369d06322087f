#include "app/bench_command.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "app/bed_cache.h"
#include "app/exit_codes.h"
#include "app/interrupt.h"
#include "app/machine.h"
#include "app/run_command.h"
#include "engine/errors.h"
#include "engine/model.h"
#include "engine/pipeline.h"
#include "engine/units.h"

namespace furrow {

namespace {

struct BenchResult {
  int threads = 1;
  int64_t grains = 0;
  double wall = 0.0, cpu = 0.0;  // s
  double grain_steps_per_second = 0.0;
  StageTimes stages;
};

// A bench whose run went unstable measures nothing worth a number: it stops (exit 3).
[[noreturn]] void Unstable(const std::string& why) {
  throw IoError("bench: the run went unstable, no speed is reported: " + why);
}

// Plow-phase throughput: the run's own pipeline through the relaxation, then the plate
// started and run for a warm-up before the timed steps, so the lists and caches are in
// their steady state.
BenchResult Measure(const Scene& scene, const Model& model, int threads, int steps) {
  omp_set_num_threads(threads);
  Pipeline pipeline(model, CachedBedSource(scene), InterruptRequested);
  if (pipeline.Run(Phase::kRelax).status != RunStatus::kComplete) {
    throw IoError("bench: the run stopped before plowing: " + pipeline.outcome().message);
  }
  Simulation& sim = pipeline.simulation();
  sim.StartPlate();
  sim.Advance(1000);
  if (sim.instability()) Unstable(sim.instability()->Message());
  sim.ResetStageTimes();
  const std::clock_t cpu0 = std::clock();
  const auto t0 = std::chrono::steady_clock::now();
  sim.Advance(steps);
  BenchResult r;
  r.threads = threads;
  r.grains = int64_t(sim.state().grains.size());
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.cpu = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
  r.grain_steps_per_second = double(steps) * double(r.grains) / r.wall;
  r.stages = sim.stage_times();
  if (sim.instability()) Unstable(sim.instability()->Message());
  if (!std::isfinite(r.grain_steps_per_second)) Unstable("no time was measured");
  return r;
}

}  // namespace

std::string DefaultBenchScene() {
  namespace fs = std::filesystem;
  std::error_code error;
  std::vector<fs::path> places = {fs::path(kBenchScene)};
  const fs::path self = fs::read_symlink("/proc/self/exe", error);
  if (!error) {
    places.push_back(self.parent_path() / ".." / kBenchScene);  // build/furrow
    places.push_back(self.parent_path() / kBenchScene);
  }
  places.push_back(fs::path(FURROW_SOURCE_TREE) / kBenchScene);
  std::string looked;
  for (const fs::path& place : places) {
    if (fs::is_regular_file(place, error)) return place.lexically_normal().string();
    looked += (looked.empty() ? "" : ", ") + place.lexically_normal().string();
  }
  throw InputError("no scene given and the default " + std::string(kBenchScene) +
                   " is not found (looked at " + looked +
                   "); give a scene file: furrow bench "
                   "SCENE");
}

int BenchCommand(const BenchOptions& options) {
  InterruptGuard interrupt_guard;
  const std::string path = options.scene_path.empty() ? DefaultBenchScene() : options.scene_path;
  const Scene scene = LoadSceneForCommand(path, {});
  const Model model = CompileModel(scene);
  // At most the cores: threads beyond them only wait (results do not depend on the count).
  const int cores = AvailableCores();
  const int max_threads = options.max_threads > 0 ? std::min(options.max_threads, cores) : cores;
  if (options.max_threads > cores) {
    std::fprintf(stderr, "furrow: note: %d threads asked for, %d cores here: up to %d\n",
                 options.max_threads, cores, cores);
  }
  std::vector<BenchResult> results;
  for (int threads = 1; threads <= max_threads; threads *= 2) {
    results.push_back(Measure(scene, model, threads, options.steps));
    if (results.size() == 1) {
      std::printf(
          "furrow bench: %s, %lld grains, plow phase (A = %.0f deg, V = %.2f m/s), "
          "%d steps\n",
          model.name.c_str(), (long long)results[0].grains, Degrees(model.plate.shape.angle),
          model.plate.speed, options.steps);
    }
  }
  if (results.back().threads != max_threads) {
    results.push_back(Measure(scene, model, max_threads, options.steps));
  }
  for (const BenchResult& r : results) {
    std::printf("\n%d thread%s: %.3g grain-steps/s (wall %.3f s, cpu/wall %.2f)\n", r.threads,
                r.threads == 1 ? "" : "s", r.grain_steps_per_second, r.wall, r.cpu / r.wall);
    std::printf("  %-12s %10s %8s\n", "stage", "time (s)", "%total");
    double total = 0.0;
    for (double s : r.stages.seconds) total += s;
    for (int s = 0; s < kStageCount; ++s) {
      std::printf("  %-12s %10.4f %7.1f%%\n", StageName(Stage(s)), r.stages.seconds[s],
                  100.0 * r.stages.seconds[s] / total);
    }
  }
  std::printf("\n");
  for (const BenchResult& r : results) {
    std::printf("%d thread%s: %.0f grain-steps/s\n", r.threads, r.threads == 1 ? "" : "s",
                r.grain_steps_per_second);
  }
  return kExitOk;
}

}  // namespace furrow
