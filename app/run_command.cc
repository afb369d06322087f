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
#include "app/render_model.h"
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

std::string MakeOutputFolder(const RunOptions& options, const Scene& scene) {
  const std::string dir = options.out_dir.empty() ? "out/" + scene.name : options.out_dir;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError("cannot create the output folder " + dir + ": " + ec.message());
  return dir;
}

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
  const std::string dir = MakeOutputFolder(options, scene);
  omp_set_num_threads(model.threads);

  // The bed, re-seated, the plate in: nothing is written before this.
  ProgressObserver progress(!options.quiet);
  Pipeline pipeline(model, beds, InterruptRequested);
  pipeline.Observe(&progress);
  if (pipeline.Run(Phase::kInsert).status != RunStatus::kComplete) {
    WriteStoppedSummary(model, pipeline.outcome(), dir);
    std::cerr << "furrow: " << pipeline.outcome().message << "\n"
              << "furrow: the run stopped before the plate moved; " << dir
              << "/summary.json says why\n";
    return kExitStopped;
  }
  const PreparedBed& bed = pipeline.bed();
  if (!options.quiet) {
    std::fprintf(stderr, "bed: %zu grains, packing fraction %.3f, surface at %.4f m (%s)\n",
                 bed.grains.x.size(), bed.packing_fraction, bed.free_surface, bed.note.c_str());
  }

  // Relax and plow, with the outputs the scene asks for.
  RunOutputs outputs(scene, model, render, dir, pipeline);
  outputs.Attach(pipeline);
  const RunOutcome& outcome = pipeline.Run();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const RunSummary summary = outputs.Finish(pipeline, wall, options.quiet);

  if (outcome.status != RunStatus::kComplete) {
    std::cerr << "furrow: " << outcome.message << "\n"
              << "furrow: what was written is in " << dir << "/ (summary marked "
              << RunStatusName(outcome.status) << ")\n";
    return kExitStopped;
  }
  if (!options.quiet) PrintDone(summary, dir);
  return kExitOk;
}

}  // namespace furrow
