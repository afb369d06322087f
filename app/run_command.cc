#include "app/run_command.h"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "app/bed_cache.h"
#include "app/bed_file.h"
#include "app/figures.h"
#include "app/force_csv.h"
#include "app/frame_recorder.h"
#include "app/run_analysis.h"
#include "app/interrupt.h"
#include "app/progress.h"
#include "app/run_file.h"
#include "app/scene_file.h"
#include "app/summary_json.h"
#include "engine/simulation.h"
#include "engine/time_step.h"

namespace furrow {

const char* Version();

std::optional<Scene> LoadSceneForCommand(const std::string& path,
                                         std::vector<std::string> overrides,
                                         std::optional<uint64_t> seed,
                                         std::optional<int> threads) {
  if (seed) overrides.push_back("seed=" + std::to_string(*seed));
  if (threads) overrides.push_back("threads=" + std::to_string(*threads));
  SceneLoad load = LoadSceneFile(path, overrides);
  for (const SceneIssue& w : load.warnings) std::cerr << "warning: " << w.Format() << "\n";
  for (const SceneIssue& e : load.errors) std::cerr << "error: " << e.Format() << "\n";
  if (!load.scene) {
    std::cerr << "furrow: " << load.errors.size() << " error(s) in the scene; nothing was run\n";
    return std::nullopt;
  }
  return load.scene;
}

namespace {
ProgressOptions ProgressMode(bool show) {
  ProgressOptions options;
  options.mode = show ? ProgressOptions::Mode::kAuto : ProgressOptions::Mode::kSilent;
  return options;
}
}  // namespace

PreparedBed ObtainBed(const Scene& scene, bool show_progress) {
  if (!scene.bed.file.empty()) return LoadBedFile(scene);  // neither settled nor cached
  const std::string dir = scene.bed.cache ? BedCacheDir(scene) : "";
  const std::string key = BedCacheKey(scene);
  if (!dir.empty()) {
    if (std::optional<Snapshot> cached = LoadCachedBed(dir, key)) {
      PreparedBed bed;
      bed.grains = std::move(*cached);
      bed.free_surface = bed.grains.free_surface;
      bed.packing_fraction = BulkPackingFraction(bed.grains, scene.container.width,
                                                 scene.grains.mean_radius, bed.free_surface);
      bed.settled = true;
      bed.note = "prepared bed from the cache " + BedCachePath(dir, key);
      return bed;
    }
  }
  ProgressReporter progress(stderr, ProgressMode(show_progress));
  const int64_t budget = int64_t(scene.bed.settle_time_max / SceneTimeStep(scene));
  progress.BeginPhase("settling", budget);
  PreparedBed bed = PrepareBed(scene, [&](double fraction, double) {
    progress.Update(int64_t(fraction * budget), fraction * scene.bed.settle_time_max);
    return !InterruptRequested();
  });
  progress.EndPhase(int64_t(bed.settle_time / SceneTimeStep(scene)), bed.settle_time);
  if (!dir.empty() && bed.settled) SaveCachedBed(dir, key, bed.grains);
  return bed;
}

namespace {

ForceLogRow MakeRow(const Simulation& sim, double time) {
  const Diagnostics d = sim.Diagnose();
  return {time,
          sim.state().plate.displacement,
          sim.drag(),
          sim.lift(),
          d.kinetic_energy,
          d.max_overlap_ratio,
          d.contacts,
          sim.state().step};
}

// The sinks of one run: every row and snapshot goes to each that the scene asked for.
class RunSinks {
 public:
  RunSinks(const Scene& scene, const std::string& dir, double dt, int64_t grains) {
    if (scene.output.hdf5) {
      h5_.emplace(RunFile::Create(dir + "/run.h5", MakeRunMeta(scene, Version(), dt, grains)));
    }
    if (scene.output.csv) {
      csv_.emplace(ForceCsv::Create(dir + "/forces.csv", {scene.name, scene.seed, Version(), {}}));
    }
  }
  void Append(const ForceLogRow& row) {
    rows_.push_back(row);
    if (h5_) h5_->Append(row);
    if (csv_) csv_->Append(row);
  }
  // Returns the snapshot's index in run.h5 (-1 without one).
  int Snapshot(const furrow::Snapshot& s) { return h5_ ? h5_->WriteSnapshot(s) : -1; }
  void Fields(int index, const CoarseFields& f) {
    if (!h5_ || index < 0) return;
    const FieldGrid& g = f.grid;
    for (const NamedField& field : FieldsToSave(f)) {
      h5_->WriteField(index, field.name, g, *field.values, field.units);
    }
  }
  void Status(const std::string& status) {
    if (h5_) h5_->SetAttribute("status", status);
  }
  void Close() {
    if (h5_) h5_->Close();
    if (csv_) csv_->Close();
  }
  RunFile* h5() { return h5_ ? &*h5_ : nullptr; }
  const std::vector<ForceLogRow>& rows() const { return rows_; }

 private:
  std::optional<RunFile> h5_;
  std::optional<ForceCsv> csv_;
  std::vector<ForceLogRow> rows_;
};

}  // namespace

int RunCommand(const RunOptions& options) {
  InterruptGuard interrupt_guard;  // first: a signal from now on stops the run cleanly
  std::optional<Scene> loaded =
      LoadSceneForCommand(options.scene_path, options.overrides, options.seed, options.threads);
  if (!loaded) return kExitBadInput;
  const Scene& scene = *loaded;
  const std::string dir = options.out_dir.empty() ? "out/" + scene.name : options.out_dir;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    std::cerr << "furrow: cannot create the output folder " << dir << ": " << ec.message() << "\n";
    return kExitBadInput;
  }
  omp_set_num_threads(scene.threads);
  const auto wall_start = std::chrono::steady_clock::now();

  PreparedBed bed = ObtainBed(scene, !options.quiet);
  if (!options.quiet) {
    std::fprintf(stderr, "bed: %zu grains, packing fraction %.3f, surface at %.4f m (%s)\n",
                 bed.grains.x.size(), bed.packing_fraction, bed.free_surface, bed.note.c_str());
  }
  if (InterruptRequested()) {
    std::cerr << "furrow: interrupted while settling the bed; nothing was written\n";
    return kExitStopped;
  }

  Simulation sim(scene, bed.grains);
  const double reseat_time = ReseatBed(sim, scene);
  const int removed = sim.InsertPlate(bed.free_surface);
  const double dt = sim.model().dt;
  RunSummary summary;
  summary.scene_name = scene.name;
  summary.seed = scene.seed;
  summary.version = Version();
  summary.packing_fraction = bed.packing_fraction;
  summary.dt = dt;
  summary.dt_over_tc = dt / SceneCriticalTimeStep(scene);
  summary.plate_angle = scene.plate.angle;
  summary.plate_speed = scene.plate.speed;
  summary.travel = scene.plate.travel;
  summary.grain_count = int64_t(sim.state().grains.size());
  summary.extra["bed"] = {{"note", bed.note}, {"grains_removed_by_plate", removed},
                          {"free_surface_m", bed.free_surface}, {"reseat_time_s", reseat_time}};

  RunSinks sinks(scene, dir, dt, summary.grain_count);
  // Observers exist only when the scene asks for what they make.
  std::optional<RunAnalysis> analysis;
  if (AnalysisWanted(scene)) analysis.emplace(scene);
  std::optional<FrameRecorder> frames;
  if (scene.render.enabled) {
    frames.emplace(scene.render, dir);
    if (!frames->ok()) std::cerr << "furrow: no frames: " << frames->error() << "\n";
  }
  // Figures after the paper's need a rendered, analysed run: Fig. 8 from the first
  // analysed snapshot at x >= 6 d (the snapshots every 1 cm give x = 6 d exactly).
  const bool figures = frames && frames->ok() && analysis;
  bool figure8_done = false;
  std::optional<SnapshotAnalysis> latest;  // what the frames draw of the analysis
  // analysis.time_window > 0: the fields of a snapshot average kWindowSnapshots
  // snapshots spread over the window that starts at it.
  constexpr int kWindowSnapshots = 5;
  const double window = scene.analysis.time_window;
  std::vector<furrow::Snapshot> pending;  // the window being collected
  int pending_index = -1;
  double next_in_window = 0.0;
  auto analyse = [&](int index) {
    latest = pending.size() == 1 ? analysis->Analyse(pending.front()) : analysis->Analyse(pending);
    if (latest->fields) sinks.Fields(index, *latest->fields);
    if (figures && !figure8_done &&
        pending.front().plate_displacement >= Figure8Displacement(scene) - 1e-9) {
      figure8_done = true;
      WriteFigure8(scene, *frames, pending.front(), *latest, dir);
    }
    pending.clear();
  };
  auto take_snapshot = [&] {
    furrow::Snapshot snap = sim.TakeSnapshot(true);
    const int index = sinks.Snapshot(snap);
    if (!analysis) return;
    if (!pending.empty()) analyse(pending_index);  // a window cut short by the next one
    pending = {std::move(snap)};
    pending_index = index;
    if (window <= 0.0) return analyse(index);
    next_in_window = sim.state().time + window / (kWindowSnapshots - 1);
  };
  auto collect_window = [&] {
    if (pending.empty() || sim.state().time + 1e-12 < next_in_window) return;
    pending.push_back(sim.TakeSnapshot(true));
    next_in_window += window / (kWindowSnapshots - 1);
    if (int(pending.size()) == kWindowSnapshots) analyse(pending_index);
  };
  auto overlays = [&](double x) {
    FrameOverlays o = latest ? OverlaysOf(*latest) : FrameOverlays{};
    if (analysis) o.model_theta = analysis->ModelBandAngle(x);
    return o;
  };
  auto record_frame = [&] {
    if (!frames || !frames->Due(sim.state().plate.displacement, sim.plate_time())) return;
    const furrow::Snapshot snap = sim.TakeSnapshot(false);
    frames->Record(BuildFrame(scene, scene.render, snap, sinks.rows(),
                              overlays(snap.plate_displacement)));
  };
  const int64_t log_every = std::max<int64_t>(1, std::llround(scene.output.log_interval / dt));
  const int64_t relax_steps = scene.plate.relax_steps;
  const int64_t plow_steps = int64_t(std::ceil(scene.plate.travel / (scene.plate.speed * dt)));
  ProgressReporter progress(stderr, ProgressMode(!options.quiet));
  std::string stop_reason;
  std::string status = "complete";
  int64_t plow_steps_done = 0;
  double plow_wall = 0.0;

  auto check_stop = [&]() {
    if (sim.instability()) {
      status = "unstable";
      stop_reason = sim.instability()->Message();
    } else if (InterruptRequested()) {
      status = "interrupted";
      stop_reason = "interrupted by signal";
    }
    return status != "complete";
  };

  // Relaxation: the plate at rest in the bed, with the pour's drag so that the grains
  // around it come to rest (the paper does not say how it relaxed); rows carry negative
  // times. The drag is off from the first step of plowing.
  sim.SetBackgroundDamping(kPourDamping);
  progress.BeginPhase("relaxing", relax_steps);
  // The engine advances a log interval at a time (one parallel region for all of it);
  // rows, snapshots and frames fall on those boundaries.
  for (int64_t k = 0; k < relax_steps && !check_stop();) {
    const int64_t chunk = std::min(log_every - k % log_every, relax_steps - k);
    sim.Advance(chunk);
    k += chunk;
    if (k % log_every == 0) sinks.Append(MakeRow(sim, (k - relax_steps) * dt));
    progress.Update(k, k * dt);
  }
  progress.EndPhase(relax_steps, relax_steps * dt);

  sim.SetBackgroundDamping(0.0);
  if (status == "complete") {
    sim.StartPlate();
    sinks.Append(MakeRow(sim, 0.0));
    const double snapshot_every = scene.output.snapshot_interval;
    double next_snapshot = 0.0;
    auto snapshot_due = [&] {
      if (snapshot_every <= 0.0 || sim.state().plate.displacement + 1e-12 < next_snapshot) {
        return false;
      }
      next_snapshot += snapshot_every;
      return true;
    };
    if (snapshot_due()) take_snapshot();
    record_frame();
    sim.ResetStageTimes();
    const auto plow_start = std::chrono::steady_clock::now();
    progress.BeginPhase("plowing", plow_steps);
    const int64_t plow_first_step = sim.state().step;
    for (int64_t k = 0; k < plow_steps;) {
      const int64_t chunk = std::min(log_every - k % log_every, plow_steps - k);
      sim.Advance(chunk);
      k += chunk;
      plow_steps_done = sim.state().step - plow_first_step;
      if (check_stop()) break;
      if (k % log_every == 0 || k == plow_steps) sinks.Append(MakeRow(sim, sim.plate_time()));
      collect_window();
      if (snapshot_due()) take_snapshot();
      record_frame();
      progress.Update(k, sim.plate_time());
    }
    progress.EndPhase(plow_steps_done, sim.plate_time());
    plow_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - plow_start).count();
  }

  summary.status = status;
  summary.status_message = stop_reason;
  summary.steps = sim.state().step;
  summary.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  summary.particle_steps_per_second =
      plow_wall > 0.0 ? double(plow_steps_done) * summary.grain_count / plow_wall : 0.0;
  summary.forces = ComputeTravelWindows(sinks.rows(), scene.plate.travel, scene.output.windows,
                                        scene.plate.angle);
  if (analysis && !pending.empty()) analyse(pending_index);  // the run ended inside a window
  if (analysis) summary.extra["analysis"] = analysis->Summary(sinks.rows());
  if (figures && status == "complete") {
    const furrow::Snapshot snap = sim.TakeSnapshot(true);
    WriteFigure10(scene, *frames, snap, analysis->Analyse(snap), sinks.rows(),
                  summary.extra["analysis"], dir);
  }
  if (frames) {
    const std::string line = frames->Close();
    if (!options.quiet) std::cerr << line << "\n";
  }
  sinks.Status(status == "complete" ? status : status + ": " + stop_reason);
  sinks.Close();
  WriteSummaryJson(dir + "/summary.json", summary);

  if (status != "complete") {
    std::cerr << "furrow: " << stop_reason << "\n"
              << "furrow: what was written is in " << dir << "/ (summary marked " << status
              << ")\n";
    return kExitStopped;
  }
  if (!options.quiet) {
    const TravelWindow& w = summary.forces.whole;
    std::fprintf(stderr,
                 "done: mean drag %.2f N/m, lift %.2f N/m, drag/lift %.4f (tan A %.4f); "
                 "%.3g grain-steps/s\noutputs in %s/\n",
                 w.mean_drag, w.mean_lift, w.drag_over_lift, w.tan_angle,
                 summary.particle_steps_per_second, dir.c_str());
  }
  return kExitOk;
}

}  // namespace furrow
