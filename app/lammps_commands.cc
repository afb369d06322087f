#include "app/lammps_commands.h"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "app/bed_cache.h"
#include "app/exit_codes.h"
#include "app/force_csv.h"
#include "app/interrupt.h"
#include "app/lammps_deck.h"
#include "app/lammps_import.h"
#include "app/run_command.h"
#include "app/run_file.h"
#include "app/run_recorders.h"
#include "app/summary_json.h"
#include "engine/errors.h"
#include "engine/model.h"
#include "engine/pipeline.h"
#include "engine/time_step.h"

namespace furrow {

const char* Version();

int ExportLammpsCommand(const ExportLammpsOptions& options) {
  std::vector<std::string> overrides = options.overrides;
  if (options.seed) overrides.push_back("seed=" + std::to_string(*options.seed));
  const std::optional<Scene> scene = LoadSceneForCommand(options.scene_path, overrides);
  // The run's own bed phase (engine/pipeline.h): the cached bed, or settled now.
  ProgressObserver progress(!options.quiet);
  Pipeline pipeline(CompileModel(*scene), CachedBedSource(*scene), InterruptRequested);
  pipeline.Observe(&progress);
  if (pipeline.Run(Phase::kBed).status != RunStatus::kComplete) {
    std::cerr << "furrow: the bed was not prepared (" << pipeline.outcome().message
              << "); nothing was exported\n";
    return kExitStopped;
  }
  const PreparedBed& bed = pipeline.bed();
  if (bed.grains.x.empty()) {
    std::cerr << "furrow: the bed has no grains; nothing was exported\n";
    return kExitStopped;
  }
  LammpsExportOptions export_options;
  export_options.disc_spacing = options.disc_spacing;
  LammpsExport exported;
  try {
    exported = MakeLammpsExport(*scene, bed, overrides, export_options);
  } catch (const InputError& e) {
    std::cerr << "furrow: cannot export " << options.scene_path << " to LAMMPS: " << e.what()
              << "\n";
    return kExitBadInput;
  }
  WriteLammpsExport(options.out_dir, exported);
  if (!options.quiet) {
    std::fprintf(stderr,
                 "bed: %zu grains (%s)\nplate: %d frozen disks\nexported to %s/ (in.furrow, "
                 "bed.data, plate.lmp, README); run: cd %s && lmp -in in.furrow\n",
                 bed.grains.x.size(), bed.note.c_str(), exported.plate_discs,
                 options.out_dir.c_str(), options.out_dir.c_str());
  }
  return kExitOk;
}

int ImportLammpsCommand(const ImportLammpsOptions& options) {
  LammpsRun run;
  try {
    run = ReadLammpsRun(options.lammps_dir);
  } catch (const LammpsImportError& e) {
    std::cerr << "furrow: " << e.what() << "\n";
    return kExitBadInput;
  }
  const Scene& scene = run.scene;
  std::error_code ec;
  std::filesystem::create_directories(options.out_dir, ec);
  if (ec) {
    std::cerr << "furrow: cannot create " << options.out_dir << ": " << ec.message() << "\n";
    return kExitBadInput;
  }
  const bool complete = run.snapshots.size() == run.info.snapshot_steps.size() &&
                        !run.rows.empty() &&
                        run.rows.back().time >= run.info.plow_steps * run.info.dt * (1 - 1e-9);
  const std::string engine =
      "LAMMPS " + (run.timing.version.empty() ? std::string("(no log)") : run.timing.version);
  RunMeta meta = MakeRunMeta(scene, Version(), run.info.dt, run.grains_plowed);
  meta.settings.push_back({"engine", engine});
  meta.settings.push_back({"imported_from", options.lammps_dir});
  RunFile h5 = RunFile::Create(options.out_dir + "/run.h5", meta);
  ForceCsv csv =
      ForceCsv::Create(options.out_dir + "/forces.csv",
                       {scene.name,
                        scene.seed,
                        Version(),
                        {"computed by " + engine + " from a furrow export (" + options.lammps_dir +
                         "); max_overlap_ratio and contacts are not logged by LAMMPS (nan, -1)"}});
  for (const ForceLogRow& row : run.rows) {
    h5.Append(row);
    csv.Append(row);
  }
  for (const Snapshot& s : run.snapshots) h5.WriteSnapshot(s);
  const std::string status = complete ? "complete" : "incomplete: LAMMPS stopped early";
  h5.SetAttribute("status", status);
  h5.SetAttribute("engine", engine);
  h5.Close();
  csv.Close();

  RunSummary summary;
  summary.scene_name = scene.name;
  summary.seed = scene.seed;
  summary.version = Version();
  summary.status = complete ? RunStatus::kComplete : RunStatus::kInterrupted;
  summary.status_message = complete ? "" : "LAMMPS stopped before the end of the travel";
  summary.grain_count = run.grains_plowed;
  summary.packing_fraction = run.info.packing_fraction;
  summary.dt = run.info.dt;
  summary.dt_over_tc = run.info.dt / SceneCriticalTimeStep(scene);
  summary.plate_angle = scene.plate.angle;
  summary.plate_speed = scene.plate.speed;
  summary.travel = scene.plate.travel;
  summary.steps = run.rows.back().step;
  summary.wall_time = run.timing.plow_seconds;
  summary.particle_steps_per_second = run.grain_steps_per_second;
  summary.forces =
      ComputeTravelWindows(run.rows, scene.plate.travel, scene.output.windows, scene.plate.angle);
  summary.extra["engine"] = {{"name", "LAMMPS"},
                             {"version", run.timing.version},
                             {"procs", run.timing.procs},
                             {"plow_loop_seconds", run.timing.plow_seconds},
                             {"imported_from", options.lammps_dir},
                             {"plate", "chain of frozen disks"},
                             {"plate_disks", run.info.plate_discs}};
  summary.extra["bed"] = {{"note", run.info.bed_note},
                          {"grains_in_bed", run.info.bed_grains},
                          {"grains_removed_by_plate", run.info.bed_grains - run.grains_plowed},
                          {"free_surface_m", run.info.free_surface}};
  WriteSummaryJson(options.out_dir + "/summary.json", summary);
  if (!options.quiet) {
    const TravelWindow& w = summary.forces.whole;
    std::fprintf(stderr,
                 "imported %zu rows and %zu snapshots (%s): mean drag %.2f N/m, lift %.2f N/m; "
                 "%.3g grain-steps/s\noutputs in %s/\n",
                 run.rows.size(), run.snapshots.size(), engine.c_str(), w.mean_drag, w.mean_lift,
                 summary.particle_steps_per_second, options.out_dir.c_str());
  }
  return complete ? kExitOk : kExitStopped;
}

}  // namespace furrow
