// The observers a run attaches to its pipeline (engine/pipeline.h), one output each:
// progress on stderr, the force log, the snapshots and their analysis, the frames. The
// run creates only those its scene's outputs need (app/run_outputs.h).
#pragma once

#include <functional>
#include <optional>
#include <vector>

#include "app/force_csv.h"
#include "app/force_log.h"
#include "app/frame_recorder.h"
#include "app/progress.h"
#include "app/render_model.h"
#include "app/run_analysis.h"
#include "app/run_file.h"
#include "engine/model.h"
#include "engine/pipeline.h"

namespace furrow {

// One line per phase on stderr: settling (when a bed is prepared), relaxing, plowing.
class ProgressObserver : public RunObserver {
 public:
  explicit ProgressObserver(bool show);
  void BedProgress(const PhaseTick& tick) override;
  void PhaseStarted(Phase phase, const Simulation& sim) override;
  void Advanced(const PhaseTick& tick, const Simulation& sim) override;
  void PhaseEnded(const PhaseTick& tick, const Simulation& sim) override;

 private:
  ProgressReporter reporter_;
  bool settling_ = false;
  PhaseTick last_bed_tick_;
  double bed_dt_ = 0.0;
};

// A row every plan.log_every steps of the relaxation and the plow (and the plow's last
// step), to run.h5 and forces.csv when given; the rows are kept for the summary, the
// frames' chart and the fit.
class ForceLogRecorder : public RunObserver {
 public:
  ForceLogRecorder(const Model& model, RunFile* file, ForceCsv* csv);
  void PhaseStarted(Phase phase, const Simulation& sim) override;
  void Advanced(const PhaseTick& tick, const Simulation& sim) override;
  const std::vector<ForceLogRow>& rows() const { return rows_; }

 private:
  void Append(const Simulation& sim, double time);
  int64_t log_every_;
  EnergyMark mark_;  // the budget counts from the relaxation's start
  RunFile* file_;
  ForceCsv* csv_;
  std::vector<ForceLogRow> rows_;
};

// A snapshot every output.snapshot_interval of travel from the plow's start, to run.h5
// (with its fields) when given, analysed when the run analyses: over a window of
// analysis.time_window when set (kWindowSnapshots snapshots, the first the one saved; the
// next snapshot closes a window it cuts short).
class SnapshotRecorder : public RunObserver {
 public:
  static constexpr int kWindowSnapshots = 5;
  // analysis may be null (snapshots only).
  SnapshotRecorder(const Model& model, RunFile* file, RunAnalysis* analysis);
  void PhaseStarted(Phase phase, const Simulation& sim) override;
  void Advanced(const PhaseTick& tick, const Simulation& sim) override;
  void PhaseEnded(const PhaseTick& tick, const Simulation& sim) override;

  // Called with each analysed snapshot (the window's first) and its analysis.
  void OnAnalysed(std::function<void(const Snapshot&, const SnapshotAnalysis&)> call) {
    on_analysed_ = std::move(call);
  }
  // What the frames draw of the analysis: the latest analysed snapshot's.
  const std::optional<SnapshotAnalysis>& latest() const { return latest_; }

 private:
  void Take(const Simulation& sim);
  void Analyse();
  double snapshot_every_, window_;
  FieldMask saved_fields_;
  RunFile* file_;
  RunAnalysis* analysis_;
  double next_snapshot_ = 0.0;
  std::vector<Snapshot> pending_;  // the window being collected
  int pending_index_ = -1;
  double next_in_window_ = 0.0;
  std::optional<SnapshotAnalysis> latest_;
  std::function<void(const Snapshot&, const SnapshotAnalysis&)> on_analysed_;
};

// Frames while the plate moves, when due (render.frames_per_mm or frames_per_second),
// with the force chart so far and the latest analysis.
class FrameObserver : public RunObserver {
 public:
  FrameObserver(const Model& model, const RenderModel& render, FrameRecorder& frames,
                const ForceLogRecorder& log, const SnapshotRecorder* snapshots,
                const RunAnalysis* analysis);
  void PhaseStarted(Phase phase, const Simulation& sim) override;
  void Advanced(const PhaseTick& tick, const Simulation& sim) override;

 private:
  void Record(const Simulation& sim);
  const Model& model_;
  const RenderModel& render_;
  FrameRecorder& frames_;
  const ForceLogRecorder& log_;
  const SnapshotRecorder* snapshots_;
  const RunAnalysis* analysis_;
};

// A force-log row of the simulation now, at `time` (s from the plate's start), its
// energy budget since `mark`.
ForceLogRow MakeForceLogRow(const Simulation& sim, double time, const EnergyMark& mark);

}  // namespace furrow
