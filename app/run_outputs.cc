#include "app/run_outputs.h"

#include <filesystem>
#include <iostream>

#include "app/figures.h"
#include "app/wedge_overlay.h"
#include "engine/errors.h"

namespace furrow {

const char* Version();

namespace {

// The run's largest overlap for summary.json (the largest the watchdog saw: it looks every
// kCheckInterval steps and at each phase's last), said on stderr, whatever -q, when it went
// past watchdog.max_overlap: the run held, but its grains were softer than the bound trusts.
nlohmann::json LargestOverlap(const Simulation& sim) {
  const Watchdog& w = sim.watchdog();
  const OverlapPeak& peak = w.peak();
  const bool beyond = peak.ratio > w.max_overlap();
  if (beyond && !w.overlap_stops()) {  // else the run stopped on it, and said so
    std::cerr << "furrow: warning: an overlap reached " << peak.ratio
              << " of a grain radius at step " << peak.step << " (x = " << peak.plate_x
              << " m), beyond watchdog.max_overlap = " << w.max_overlap()
              << ", with the energy balance intact: soft grains under load, not an "
                 "instability; raise contact.stiffness (not time.dt) for stiffer grains\n";
  }
  return {{"ratio", peak.ratio},
          {"step", peak.step},
          {"plate_x_m", peak.plate_x},
          {"bound", w.max_overlap()},
          {"beyond_bound", beyond}};
}

}  // namespace

RunOutputs::RunOutputs(const Scene& scene, const Model& model, const RenderModel& render,
                       const std::string& dir, Pipeline& pipeline)
    : model_(model), render_(render), dir_(dir) {
  const Simulation& sim = pipeline.simulation();
  const int64_t grains = int64_t(sim.state().grains.size());
  try {
    reserve_.emplace(dir);
    if (model.output.hdf5) {
      h5_.emplace(
          RunFile::Create(dir + "/run.h5", MakeRunMeta(scene, Version(), model.dt, grains)));
    }
    if (model.output.csv) {
      csv_.emplace(ForceCsv::Create(dir + "/forces.csv", {model.name, model.seed, Version(), {}}));
    }
  } catch (const IoError& e) {
    // Nothing ran yet: an output that cannot be created is bad input, and nothing of
    // this run is left behind.
    h5_.reset();
    csv_.reset();
    reserve_.reset();
    std::error_code ignored;
    std::filesystem::remove(dir + "/run.h5", ignored);
    std::filesystem::remove(dir + "/forces.csv", ignored);
    throw InputError(e.what());
  }
  // Observers exist only when the scene asks for what they make.
  if (model.analysis.wanted()) analysis_.emplace(model);
  if (render.enabled) {
    frames_.emplace(render, dir, FrameSchedule(render, model.plate.speed));
    frames_opened_ = frames_->ok();
    if (!frames_opened_) std::cerr << "furrow: no frames: " << frames_->error() << "\n";
  }
  figures_ = frames_ && frames_->ok() && analysis_;

  const PreparedBed& bed = pipeline.bed();
  summary_.scene_name = model.name;
  summary_.seed = model.seed;
  summary_.version = Version();
  summary_.packing_fraction = bed.packing_fraction;
  summary_.dt = model.dt;
  summary_.dt_over_tc = model.dt / model.critical_dt;
  summary_.plate_angle = model.plate.shape.angle;
  summary_.plate_speed = model.plate.speed;
  summary_.travel = model.plate.travel;
  summary_.grain_count = grains;
  summary_.extra["bed"] = {{"note", bed.note},
                           {"grains_removed_by_plate", pipeline.grains_removed()},
                           {"free_surface_m", bed.free_surface},
                           {"reseat_time_s", pipeline.seat_time()}};
}

RunOutputs::~RunOutputs() = default;

void RunOutputs::Attach(Pipeline& pipeline) {
  log_.emplace(model_, h5_ ? &*h5_ : nullptr, csv_ ? &*csv_ : nullptr);
  pipeline.Observe(&*log_);
  if (h5_ || analysis_) {
    snapshots_.emplace(model_, h5_ ? &*h5_ : nullptr, analysis_ ? &*analysis_ : nullptr);
    snapshots_->OnAnalysed(
        [this](const Snapshot& s, const SnapshotAnalysis& a) { MaybeFigure8(s, a); });
    pipeline.Observe(&*snapshots_);
  }
  if (frames_ && frames_->ok()) {
    frame_observer_.emplace(model_, render_, *frames_, *log_, snapshots_ ? &*snapshots_ : nullptr,
                            analysis_ ? &*analysis_ : nullptr);
    pipeline.Observe(&*frame_observer_);
  }
}

// Fig. 8 from the first analysed snapshot at x >= 6 d (the snapshots every 1 cm of the
// paper's scenes give x = 6 d exactly).
void RunOutputs::MaybeFigure8(const Snapshot& snapshot, const SnapshotAnalysis& analysis) {
  if (!figures_ || figure8_done_ || !analysis_->figure8()) return;
  figure8_done_ = true;
  WriteFigure8(model_, render_, *frames_, snapshot, analysis, *analysis_->figure8(), dir_);
}

RunSummary RunOutputs::Finish(const Pipeline& pipeline, double wall_seconds, bool quiet) {
  const RunOutcome& outcome = pipeline.outcome();
  const Simulation& sim = pipeline.simulation();
  RunSummary& s = summary_;
  s.status = outcome.status;
  s.status_message = outcome.message;
  s.steps = sim.state().step;
  s.wall_time = wall_seconds;
  const PhaseRecord& plow = outcome.of(Phase::kPlow);
  s.particle_steps_per_second = plow.wall_seconds > 0.0
                                    ? double(plow.steps) * double(s.grain_count) / plow.wall_seconds
                                    : 0.0;
  const std::vector<ForceLogRow>& rows = log_->rows();
  s.forces = ComputeTravelWindows(rows, model_.plate.travel, model_.output.windows,
                                  model_.plate.shape.angle);
  s.energy = SummariseEnergy(rows);
  s.extra["largest_overlap"] = LargestOverlap(sim);
  // The run's threads, and those its last chunk ran on (engine/thread_governor.h).
  s.extra["threads"] = {{"run", pipeline.governor().threads()},
                        {"last_chunk", pipeline.governor().chosen()}};
  // Each output is finished on its own: one that fails is listed, the others still close.
  const auto attempt = [this](auto&& finish) {
    try {
      finish();
    } catch (const std::exception& e) {
      failures_.push_back(e.what());
    }
  };
  if (analysis_) {
    attempt([&] {
      const AnalysisSummary analysis = analysis_->Summarise(rows);
      s.extra["analysis"] = ToJson(analysis);
      if (figures_ && outcome.status == RunStatus::kComplete) {
        const Snapshot snap = sim.TakeSnapshot(true);
        WriteFigure10(model_, render_, *frames_, snap, analysis_->Analyse(snap), rows, analysis,
                      dir_);
      }
    });
  }
  if (frames_ && frames_->ok() && render_.wedge_still && outcome.status == RunStatus::kComplete) {
    const std::string path = dir_ + "/wedge_still.png";
    if (std::string e = RecordWedgeStill(model_, render_, *frames_, sim.TakeSnapshot(true), rows,
                                         analysis_ ? &*analysis_ : nullptr, path);
        !e.empty()) {
      std::cerr << "furrow: " << path << ": " << e << "\n";
    }
  }
  if (frames_) {
    const std::string line = frames_->Close();
    // A renderer that never opened was said at the start; a write that failed is a failure.
    if (frames_opened_ && !frames_->ok()) {
      failures_.push_back(frames_->error());
    } else if (!quiet && !line.empty()) {
      std::cerr << line << "\n";
    }
  }
  // The space held back since the start: room for HDF5's closing metadata and the summary.
  if (reserve_) reserve_->Release();
  const auto status_text = [&] {
    if (!failures_.empty() && s.status == RunStatus::kComplete) {
      s.status = RunStatus::kFailed;
      s.status_message = failures_.front();
    }
    return s.status == RunStatus::kComplete
               ? std::string(RunStatusName(s.status))
               : std::string(RunStatusName(s.status)) + ": " + s.status_message;
  };
  if (h5_) {
    attempt([&] { h5_->SetAttribute("status", status_text()); });
    attempt([&] { h5_->Close(); });
  }
  if (csv_) attempt([&] { csv_->Close(); });
  status_text();
  attempt([&] { WriteSummaryJson(dir_ + "/summary.json", s); });
  return s;
}

}  // namespace furrow
