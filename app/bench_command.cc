#include "app/bench_command.h"

#include <omp.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "app/bed_cache.h"
#include "app/bench_bed.h"
#include "app/exit_codes.h"
#include "app/interrupt.h"
#include "app/machine.h"
#include "app/run_command.h"
#include "engine/errors.h"
#include "engine/model.h"
#include "engine/pair_kernel.h"
#include "engine/pipeline.h"
#include "engine/units.h"

namespace furrow {

namespace {

struct BenchResult {
  int threads = 1;
  int64_t grains = 0;
  size_t state_bytes = 0;
  double wall = 0.0, cpu = 0.0;  // s
  double grain_steps_per_second = 0.0;
  int64_t rebuilds = 0;  // of the neighbour lists, in the timed steps
  StageTimes stages;
};

// A bench whose run went unstable measures nothing worth a number: it stops (exit 3).
[[noreturn]] void Unstable(const std::string& why) {
  throw IoError("bench: the run went unstable, no speed is reported: " + why);
}

// Plow-phase throughput: the run's own pipeline through the relaxation, then the plate
// started and run for a warm-up before the timed steps, so the lists and caches are in
// their steady state.
BenchResult Measure(const Model& model, const BedSource& beds, int threads, int steps,
                    int warmup = 1000) {
  omp_set_num_threads(threads);
  Pipeline pipeline(model, beds, InterruptRequested);
  if (pipeline.Run(Phase::kRelax).status != RunStatus::kComplete) {
    throw IoError("bench: the run stopped before plowing: " + pipeline.outcome().message);
  }
  Simulation& sim = pipeline.simulation();
  omp_set_num_threads(threads);  // the count measured, whatever the pipeline's governor chose
  sim.StartPlate();
  sim.Advance(warmup);
  if (sim.instability()) Unstable(sim.instability()->Message());
  sim.ResetStageTimes();
  const int64_t rebuilds_before = sim.state().rebuilds;
  const std::clock_t cpu0 = std::clock();
  const auto t0 = std::chrono::steady_clock::now();
  sim.Advance(steps);
  BenchResult r;
  r.threads = threads;
  r.grains = int64_t(sim.state().grains.size());
  r.state_bytes = StateBytes(sim.state());
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.cpu = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
  r.grain_steps_per_second = double(steps) * double(r.grains) / r.wall;
  r.stages = sim.stage_times();
  r.rebuilds = sim.state().rebuilds - rebuilds_before;
  if (sim.instability()) Unstable(sim.instability()->Message());
  if (!std::isfinite(r.grain_steps_per_second)) Unstable("no time was measured");
  return r;
}

// Peak resident memory of this process so far, bytes.
double PeakResidentBytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_maxrss) * 1024.0;
}

// What the two-thread column depends on most here: how far apart the host has put the cores
// (app/machine.h). Measured first, before OpenMP's threads exist (they spin a while after each
// region, and the measuring thread would share a core with one).
void PrintCoreRoundTrip(double nanoseconds) {
  if (nanoseconds <= 0.0) return;
  std::printf(
      "(a cache line from core to core and back: %.0f ns at the start; two threads shared a "
      "step well at 70-110 ns, less well at 330-430 ns)\n",
      nanoseconds);
}

// `--grains N,...`: one row per bed size, on one thread and on all, with the time of
// each stage per grain-step on one thread, and under it, on several, the master thread's
// (where two threads lose to one's half shows: its waits land in integrate), and how often the
// lists were rebuilt. Every size is timed from the same step of the plow, 1,000 steps after
// the plate starts: the grains at the plate set how often the lists are rebuilt (every 60-70
// steps there, more often in the plow's first hundreds), and that is a tenth of a step's time.
// Timed steps follow the size (about 1e8 grain-steps a row, at least 500 steps, some eight
// rebuilds, within the scene's plate.travel), unless --steps says. The plate relaxes 200
// steps, not the run's plate.relax_steps: the bench measures speed, and a big bed at rest
// costs minutes.
int ScalingTable(const Scene& scene, const BenchOptions& options, int max_threads,
                 double round_trip) {
  std::printf(
      "furrow bench: %s, plow phase, beds of copies of its settled bed side by side "
      "(pair kernel: %s)\n\n",
      scene.name.c_str(), IsaName(KernelIsa()));
  std::printf("%9s %6s %9s %9s %7s %8s %8s %8s | ns per grain-step, 1 thread:%s\n", "grains",
              "copies", "1 thread", "threads", "speedup", "B/grain", "peak MB", "steps a", "");
  std::printf("%9s %6s %9s %9s %7s %8s %8s %8s |", "", "", "M/s", "M/s", "", "", "", "rebuild");
  for (int st = 0; st < kStageCount; ++st) std::printf(" %8.8s", StageName(Stage(st)));
  std::printf("\n");
  for (int64_t target : options.grains) {
    BenchBed bench = MakeBenchBed(scene, target);
    bench.scene.plate.relax_steps = std::min(bench.scene.plate.relax_steps, 200);
    const Model model = CompileModel(bench.scene);
    const PreparedBed& bed = bench.bed;
    const BedSource beds = [&bed](const Model&, const SettleProgress&) { return bed; };
    const double n = double(bed.grains.x.size());
    // No further than the scene's travel: past it a small box's plate meets the wall.
    const double travel_steps = model.plate.travel / (model.plate.speed * model.dt);
    const int warmup = 1000;
    const int steps =
        options.steps_given
            ? options.steps
            : int(std::clamp(std::min(std::max(1e8 / n, 500.0), travel_steps - warmup), 100.0,
                             1e5));
    const BenchResult one = Measure(model, beds, 1, steps, warmup);
    const BenchResult all =
        max_threads > 1 ? Measure(model, beds, max_threads, steps, warmup) : one;
    std::printf("%9lld %6d %9.1f %9.1f %7.2f %8.0f %8.0f", (long long)one.grains, bench.copies,
                one.grain_steps_per_second / 1e6, all.grain_steps_per_second / 1e6,
                all.grain_steps_per_second / one.grain_steps_per_second,
                double(one.state_bytes) / double(one.grains), PeakResidentBytes() / 1e6);
    if (one.rebuilds > 0) {
      std::printf(" %8.0f |", double(steps) / double(one.rebuilds));
    } else {
      std::printf(" %8s |", "none");
    }
    const double grain_steps = double(one.grains) * steps;
    for (int st = 0; st < kStageCount; ++st) {
      std::printf(" %8.2f", 1e9 * one.stages.seconds[st] / grain_steps);
    }
    if (max_threads > 1) {
      std::printf("\n%71s |", "all threads, the master's clock:");
      for (int st = 0; st < kStageCount; ++st) {
        std::printf(" %8.2f", 1e9 * all.stages.seconds[st] / grain_steps);
      }
    }
    std::printf("\n");
    std::fflush(stdout);
  }
  std::printf(
      "\n(%d threads; speedup = all threads / one thread; B/grain = the simulation's "
      "arrays per grain;\n steps a rebuild: of the neighbour lists, on one thread, from the plow's "
      "step 1,000)\n",
      max_threads);
  if (max_threads > 1) {
    std::printf(
        "(all threads' stages: the master thread's, of all grain-steps; its waits for the "
        "others count in integrate, neighbours and check)\n");
  }
  PrintCoreRoundTrip(round_trip);
  return kExitOk;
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
  const double round_trip = max_threads > 1 ? CoreRoundTripNanoseconds() : 0.0;
  if (!options.grains.empty()) return ScalingTable(scene, options, max_threads, round_trip);
  std::vector<BenchResult> results;
  for (int threads = 1; threads <= max_threads; threads *= 2) {
    results.push_back(Measure(model, CachedBedSource(scene), threads, options.steps));
    if (results.size() == 1) {
      std::printf(
          "furrow bench: %s, %lld grains, plow phase (A = %.0f deg, V = %.2f m/s), "
          "%d steps\n",
          model.name.c_str(), (long long)results[0].grains, Degrees(model.plate.shape.angle),
          model.plate.speed, options.steps);
      PrintCoreRoundTrip(round_trip);
    }
  }
  if (results.back().threads != max_threads) {
    results.push_back(Measure(model, CachedBedSource(scene), max_threads, options.steps));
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
