#include "app/bench_command.h"

#include <omp.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <vector>

#include "app/bed_cache.h"
#include "app/exit_codes.h"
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

// Plow-phase throughput: the run's own pipeline through the relaxation, then the plate
// started and run for a warm-up before the timed steps, so the lists and caches are in
// their steady state.
BenchResult Measure(const Scene& scene, const Model& model, int threads, int steps) {
  omp_set_num_threads(threads);
  Pipeline pipeline(model, CachedBedSource(scene));
  if (pipeline.Run(Phase::kRelax).status != RunStatus::kComplete) {
    throw IoError("bench: the run stopped before plowing: " + pipeline.outcome().message);
  }
  Simulation& sim = pipeline.simulation();
  sim.StartPlate();
  sim.Advance(1000);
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
  if (sim.instability())
    std::fprintf(stderr, "warning: %s\n", sim.instability()->Message().c_str());
  return r;
}

}  // namespace

int BenchCommand(const BenchOptions& options) {
  const Scene scene = LoadSceneForCommand(options.scene_path, {});
  const Model model = CompileModel(scene);
  const int max_threads = options.max_threads > 0 ? options.max_threads : omp_get_num_procs();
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
