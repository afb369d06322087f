#include "app/run_recorders.h"

#include <cmath>

namespace furrow {

namespace {

ProgressOptions Mode(bool show) {
  ProgressOptions options;
  options.mode = show ? ProgressOptions::Mode::kAuto : ProgressOptions::Mode::kSilent;
  return options;
}

bool Plowing(const PhaseTick& tick) { return tick.phase == Phase::kPlow; }

}  // namespace

ForceLogRow MakeForceLogRow(const Simulation& sim, double time, const EnergyMark& mark) {
  const Diagnostics d = sim.Diagnose();
  const State& s = sim.state();
  const EnergyBudget e = BudgetSince(mark, d, s);
  ForceLogRow row;
  row.time = time;
  row.plate_x = s.plate.displacement;
  row.drag = sim.drag();
  row.lift = sim.lift();
  row.edge_drag = -s.plate.edge_fx;
  row.edge_lift = s.plate.edge_fy;
  row.kinetic_energy = d.kinetic_energy;
  row.max_overlap_ratio = d.max_overlap_ratio;
  row.contacts = d.contacts;
  row.step = s.step;
  row.plate_work = e.plate_work;
  row.potential_energy = e.potential;
  row.elastic_energy = d.elastic_energy;
  row.dissipated_normal = e.normal_damping;
  row.dissipated_tangential = e.tangential_damping;
  row.dissipated_sliding = e.sliding;
  row.dissipated_drag = e.drag;
  row.balance_error = e.balance_error();
  return row;
}

ProgressObserver::ProgressObserver(bool show) : reporter_(stderr, Mode(show)) {}

void ProgressObserver::BedProgress(const PhaseTick& tick) {
  if (!settling_) {
    reporter_.BeginPhase("settling", tick.steps);
    settling_ = true;
  }
  last_bed_tick_ = tick;
  reporter_.Update(tick.step, 0.0);
}

void ProgressObserver::PhaseStarted(Phase phase, const Simulation& sim) {
  if (settling_) {
    reporter_.EndPhase(last_bed_tick_.step, 0.0);
    settling_ = false;
  }
  if (phase == Phase::kRelax) reporter_.BeginPhase("relaxing", sim.model().plan.relax_steps);
  if (phase == Phase::kPlow) reporter_.BeginPhase("plowing", sim.model().plan.plow_steps);
}

void ProgressObserver::Advanced(const PhaseTick& tick, const Simulation& sim) {
  if (tick.phase == Phase::kRelax) reporter_.Update(tick.step, double(tick.step) * sim.model().dt);
  if (Plowing(tick)) reporter_.Update(tick.step, sim.plate_time());
}

void ProgressObserver::PhaseEnded(const PhaseTick& tick, const Simulation& sim) {
  if (tick.phase == Phase::kRelax) {
    reporter_.EndPhase(tick.step, double(tick.step) * sim.model().dt);
  }
  if (Plowing(tick)) reporter_.EndPhase(tick.step, sim.plate_time());
}

ForceLogRecorder::ForceLogRecorder(const Model& model, RunFile* file, ForceCsv* csv)
    : log_every_(model.plan.log_every), file_(file), csv_(csv) {}

void ForceLogRecorder::Append(const Simulation& sim, double time) {
  const ForceLogRow row = MakeForceLogRow(sim, time, mark_);
  rows_.push_back(row);
  if (file_) file_->Append(row);
  if (csv_) csv_->Append(row);
}

void ForceLogRecorder::PhaseStarted(Phase phase, const Simulation& sim) {
  if (phase == Phase::kRelax) mark_ = MarkEnergy(sim.Diagnose(), sim.state());
  // The plow's first row is at t = 0, unless the relaxation logged its last step there
  // already (the same state: the plate has not moved yet).
  const bool logged = !rows_.empty() && rows_.back().step == sim.state().step;
  if (phase == Phase::kPlow && !logged) Append(sim, 0.0);
}

void ForceLogRecorder::Advanced(const PhaseTick& tick, const Simulation& sim) {
  if (tick.phase == Phase::kRelax && tick.step % log_every_ == 0) {
    // Relaxation rows carry negative times: the plate starts at t = 0.
    Append(sim, double(tick.step - tick.steps) * sim.model().dt);
  }
  if (Plowing(tick) && (tick.step % log_every_ == 0 || tick.last())) {
    Append(sim, sim.plate_time());
  }
}

SnapshotRecorder::SnapshotRecorder(const Model& model, RunFile* file, RunAnalysis* analysis)
    : snapshot_every_(model.output.snapshot_interval),
      window_(model.analysis.time_window),
      saved_fields_(model.output.saved_fields),
      file_(file),
      analysis_(analysis) {}

void SnapshotRecorder::PhaseStarted(Phase phase, const Simulation& sim) {
  if (phase == Phase::kPlow) Take(sim);
}

void SnapshotRecorder::Advanced(const PhaseTick& tick, const Simulation& sim) {
  if (!Plowing(tick)) return;
  // The window's later samples, every window / (kWindowSnapshots - 1) of simulated time.
  if (!pending_.empty() && sim.state().time + 1e-12 >= next_in_window_) {
    pending_.push_back(sim.TakeSnapshot(true));
    next_in_window_ += window_ / (kWindowSnapshots - 1);
    if (int(pending_.size()) == kWindowSnapshots) Analyse();
  }
  Take(sim);
}

void SnapshotRecorder::PhaseEnded(const PhaseTick& tick, const Simulation&) {
  if (Plowing(tick) && !pending_.empty()) Analyse();  // the run ended inside a window
}

void SnapshotRecorder::Take(const Simulation& sim) {
  if (snapshot_every_ <= 0.0 || sim.state().plate.displacement + 1e-12 < next_snapshot_) return;
  next_snapshot_ += snapshot_every_;
  Snapshot snap = sim.TakeSnapshot(true);
  const int index = file_ ? file_->WriteSnapshot(snap) : -1;
  if (!analysis_) return;
  if (!pending_.empty()) {  // a window cut short by the next snapshot, which closes it
    pending_.push_back(snap);
    Analyse();
  }
  pending_ = {std::move(snap)};
  pending_index_ = index;
  if (window_ <= 0.0) return Analyse();
  next_in_window_ = sim.state().time + window_ / (kWindowSnapshots - 1);
}

void SnapshotRecorder::Analyse() {
  latest_ =
      pending_.size() == 1 ? analysis_->Analyse(pending_.front()) : analysis_->Analyse(pending_);
  if (latest_->fields && file_ && pending_index_ >= 0) {
    const CoarseFields& f = *latest_->fields;
    for (const NamedField& field : FieldsToSave(f, saved_fields_)) {
      file_->WriteField(pending_index_, field.name, f.grid, *field.values, field.units);
    }
  }
  if (on_analysed_) on_analysed_(pending_.front(), *latest_);
  pending_.clear();
}

FrameObserver::FrameObserver(const Model& model, const RenderModel& render, FrameRecorder& frames,
                             const ForceLogRecorder& log, const SnapshotRecorder* snapshots,
                             const RunAnalysis* analysis)
    : model_(model),
      render_(render),
      frames_(frames),
      log_(log),
      snapshots_(snapshots),
      analysis_(analysis) {}

void FrameObserver::PhaseStarted(Phase phase, const Simulation& sim) {
  if (phase == Phase::kPlow) Record(sim);
}

void FrameObserver::Advanced(const PhaseTick& tick, const Simulation& sim) {
  if (Plowing(tick)) Record(sim);
}

void FrameObserver::Record(const Simulation& sim) {
  if (!frames_.Due(sim.state().plate.displacement, sim.plate_time())) return;
  const Snapshot snap = sim.TakeSnapshot(false);
  FrameOverlays overlays;
  if (snapshots_ && snapshots_->latest()) overlays = OverlaysOf(*snapshots_->latest());
  if (analysis_) overlays.model_theta = analysis_->ModelBandAngle(snap.plate_displacement);
  frames_.Record(BuildFrame(model_, render_, snap, log_.rows(), overlays));
}

}  // namespace furrow
