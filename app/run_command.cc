#include "app/run_command.h"

#include <omp.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "app/bed_cache.h"
#include "app/bed_file.h"
#include "app/exit_codes.h"
#include "app/interrupt.h"
#include "app/machine.h"
#include "app/render_model.h"
#include "app/run_folder.h"
#include "app/run_outputs.h"
#include "app/scene_file.h"
#include "app/summary_json.h"
#include "engine/errors.h"
#include "engine/model.h"
#include "engine/pipeline.h"

namespace furrow {

const char* Version();

Scene LoadSceneForCommand(const std::string& path, std::vector<std::string> overrides,
                          std::optional<uint64_t> seed, std::optional<int> threads) {
  if (seed) overrides.push_back("seed=" + std::to_string(*seed));
  if (threads) overrides.push_back("threads=" + std::to_string(*threads));
  SceneLoad load = LoadSceneFile(path, overrides);
  for (const SceneIssue& w : load.warnings) std::cerr << "warning: " << w.Format() << "\n";
  for (const SceneIssue& e : load.errors) std::cerr << "error: " << e.Format() << "\n";
  if (!load.scene) {
    throw InputError(std::to_string(load.errors.size()) +
                     " error(s) in the scene; nothing was run");
  }
  return *load.scene;
}

namespace {

// A run that stopped before its outputs were made still says why in summary.json.
void WriteStoppedSummary(const Model& model, const RunOutcome& outcome, const std::string& dir) {
  RunSummary s;
  s.scene_name = model.name;
  s.seed = model.seed;
  s.version = Version();
  s.status = outcome.status;
  s.status_message = outcome.message;
  s.dt = model.dt;
  s.dt_over_tc = model.dt / model.critical_dt;
  s.plate_angle = model.plate.shape.angle;
  s.plate_speed = model.plate.speed;
  s.travel = model.plate.travel;
  s.forces =
      ComputeTravelWindows({}, model.plate.travel, model.output.windows, model.plate.shape.angle);
  WriteSummaryJson(dir + "/summary.json", s);
}

void PrintDone(const RunSummary& s, const std::string& dir) {
  const TravelWindow& w = s.forces.whole;
  std::fprintf(stderr,
               "done: mean drag %.2f N/m, lift %.2f N/m, drag/lift %.4f (tan A %.4f); "
               "%.3g grain-steps/s\noutputs in %s/\n",
               w.mean_drag, w.mean_lift, w.drag_over_lift, w.tan_angle, s.particle_steps_per_second,
               dir.c_str());
}

// The threads a run uses: the scene's, at most the cores and one per 500 grains
// (app/machine.h). Said when fewer.
int RunThreads(const Model& model) {
  const int threads = UsableThreads(model.threads, model.bed.grain_count);
  if (threads < model.threads) {
    std::fprintf(stderr,
                 "furrow: note: %d threads asked for; running on %d (%d cores here, about %lld "
                 "grains, at least %lld a thread); results do not depend on the thread count\n",
                 model.threads, threads, AvailableCores(), (long long)model.bed.grain_count,
                 (long long)kGrainsPerThread);
  }
  return threads;
}

// Said whatever -q: a bed that ran out of bed.settle_time_max is used, not cached.
void WarnIfUnsettled(const Model& model, const PreparedBed& bed) {
  if (bed.settled || !model.bed.file.empty()) return;
  std::fprintf(stderr,
               "furrow: warning: the bed did not settle within bed.settle_time_max = %.3g s "
               "(its kinetic energy stayed above bed.settle_kinetic_energy = %.3g J a grain); "
               "it is not cached, and the run goes on from it re-seated; raise "
               "bed.settle_time_max for a bed at rest\n",
               model.bed.settle_time_max, model.bed.settle_kinetic_energy);
}

// Removes the output folder again when this run made it and nothing is in it.
struct FolderGuard {
  std::string dir;
  bool created = false;
  bool keep = false;
  ~FolderGuard() {
    std::error_code ignored;
    if (created && !keep && std::filesystem::is_empty(dir, ignored)) {
      std::filesystem::remove(dir, ignored);
    }
  }
};

}  // namespace

// The run, as a table of contents.
int RunCommand(const RunOptions& options) {
  InterruptGuard interrupt_guard;  // first: a signal from now on stops the run cleanly
  const auto wall_start = std::chrono::steady_clock::now();
  const Scene scene =
      LoadSceneForCommand(options.scene_path, options.overrides, options.seed, options.threads);
  const Model model = CompileModel(scene);
  const RenderModel render = CompileRender(scene);
  // A bed from a file is read, and refused when bad, before anything is written.
  std::optional<PreparedBed> file_bed;
  if (!model.bed.file.empty()) file_bed = LoadBedFile(scene);
  const BedSource beds =
      file_bed ? BedSource([&](const Model&, const SettleProgress&) { return *file_bed; })
               : CachedBedSource(scene);
  FolderGuard folder;
  folder.dir = PrepareRunFolder(options.out_dir, scene.name, options.force, &folder.created);
  const std::string& dir = folder.dir;
  omp_set_num_threads(RunThreads(model));

  // The bed, re-seated, the plate in: nothing is written before this.
  ProgressObserver progress(!options.quiet);
  Pipeline pipeline(model, beds, InterruptRequested);
  pipeline.Observe(&progress);
  if (pipeline.Run(Phase::kInsert).status != RunStatus::kComplete) {
    folder.keep = true;
    try {
      WriteStoppedSummary(model, pipeline.outcome(), dir);
    } catch (const IoError& e) {
      std::cerr << "furrow: " << e.what() << "\n";
    }
    std::cerr << "furrow: " << pipeline.outcome().message << "\n"
              << "furrow: the run stopped before the plate moved; " << dir
              << "/summary.json says why\n";
    return kExitStopped;
  }
  const PreparedBed& bed = pipeline.bed();
  WarnIfUnsettled(model, bed);
  if (!options.quiet) {
    std::fprintf(stderr, "bed: %zu grains, packing fraction %.3f, surface at %.4f m (%s)\n",
                 bed.grains.x.size(), bed.packing_fraction, bed.free_surface, bed.note.c_str());
  }

  // Relax and plow, with the outputs the scene asks for.
  RunOutputs outputs(scene, model, render, dir, pipeline);
  folder.keep = true;
  outputs.Attach(pipeline);
  const RunOutcome& outcome = pipeline.Run();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const RunSummary summary = outputs.Finish(pipeline, wall, options.quiet);

  if (outcome.status != RunStatus::kComplete || !outputs.failures().empty()) {
    if (outcome.status != RunStatus::kComplete) std::cerr << "furrow: " << outcome.message << "\n";
    for (const std::string& failure : outputs.failures()) {
      if (failure != outcome.message) std::cerr << "furrow: " << failure << "\n";
    }
    std::cerr << "furrow: what was written is in " << dir << "/ (summary marked "
              << RunStatusName(summary.status) << ")\n";
    return kExitStopped;
  }
  if (!options.quiet) PrintDone(summary, dir);
  return kExitOk;
}

}  // namespace furrow
