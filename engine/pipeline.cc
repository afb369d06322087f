#include "engine/pipeline.h"

#include <algorithm>
#include <chrono>
#include <exception>

namespace furrow {

const char* PhaseName(Phase phase) {
  switch (phase) {
    case Phase::kBed:
      return "bed";
    case Phase::kSeat:
      return "seat";
    case Phase::kInsert:
      return "insert";
    case Phase::kRelax:
      return "relax";
    case Phase::kPlow:
      return "plow";
  }
  return "?";
}

const char* RunStatusName(RunStatus status) {
  switch (status) {
    case RunStatus::kComplete:
      return "complete";
    case RunStatus::kUnstable:
      return "unstable";
    case RunStatus::kInterrupted:
      return "interrupted";
    case RunStatus::kFailed:
      return "failed";
  }
  return "?";
}

Pipeline::Pipeline(const Model& model, BedSource beds, std::function<bool()> stop_requested)
    : model_(model), beds_(std::move(beds)), stop_requested_(std::move(stop_requested)) {}

bool Pipeline::Stopped() {
  if (outcome_.status != RunStatus::kComplete) return true;
  if (sim_ && sim_->instability()) {
    outcome_.status = RunStatus::kUnstable;
    outcome_.message = sim_->instability()->Message();
  } else if (stop_requested_ && stop_requested_()) {
    outcome_.status = RunStatus::kInterrupted;
    outcome_.message = "interrupted by signal";
  }
  return outcome_.status != RunStatus::kComplete;
}

const RunOutcome& Pipeline::Run(Phase last) {
  while (next_phase_ <= int(last) && !Stopped()) {
    const Phase phase = Phase(next_phase_++);
    const auto start = std::chrono::steady_clock::now();
    try {
      RunPhase(phase);
    } catch (const std::exception& e) {
      outcome_.status = RunStatus::kFailed;
      outcome_.message = e.what();
    }
    outcome_.phases[int(phase)].wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return outcome_;
}

void Pipeline::RunPhase(Phase phase) {
  switch (phase) {
    case Phase::kBed: {
      const int64_t budget = model_.plan.settle_steps_max;
      const SettleProgress progress = [&](double fraction, double) {
        const PhaseTick tick{Phase::kBed, int64_t(fraction * double(budget)), budget};
        Notify([&](RunObserver& o) { o.BedProgress(tick); });
        return !(stop_requested_ && stop_requested_());
      };
      bed_ = beds_ ? beds_(model_, progress) : PrepareBed(model_, progress);
      outcome_.phases[int(phase)].steps = int64_t(bed_.settle_time / model_.bed.dt);
      if (!bed_.unstable.empty()) {
        outcome_.status = RunStatus::kUnstable;
        outcome_.message = "the bed went unstable while settling: " + bed_.unstable;
        return;
      }
      if (Stopped()) return;
      sim_ = std::make_unique<Simulation>(model_, bed_.grains, bed_.history);
      return;
    }
    case Phase::kSeat: {
      Notify([&](RunObserver& o) { o.PhaseStarted(phase, *sim_); });
      const int64_t before = sim_->state().step;
      // A prepared bed is seated already and keeps its contacts; one without contact
      // history (read from a file) is seated now.
      if (bed_.history.empty()) seat_time_ = ReseatBed(*sim_);
      const PhaseTick tick{phase, sim_->state().step - before, sim_->state().step - before};
      outcome_.phases[int(phase)].steps = tick.steps;
      Notify([&](RunObserver& o) { o.PhaseEnded(tick, *sim_); });
      return;
    }
    case Phase::kInsert: {
      removed_ = sim_->InsertPlate(bed_.free_surface);
      Notify([&](RunObserver& o) { o.PhaseStarted(phase, *sim_); });
      Notify([&](RunObserver& o) { o.PhaseEnded({phase, 0, 0}, *sim_); });
      return;
    }
    case Phase::kRelax: {
      // The pour's drag lets the grains around the inserted plate come to rest (the
      // paper does not say how it relaxed); it is off from the first step of plowing.
      sim_->SetBackgroundDamping(model_.bed.drag);
      Notify([&](RunObserver& o) { o.PhaseStarted(phase, *sim_); });
      Steps(phase, model_.plan.relax_steps);
      sim_->SetBackgroundDamping(0.0);
      return;
    }
    case Phase::kPlow: {
      sim_->StartPlate();
      Notify([&](RunObserver& o) { o.PhaseStarted(phase, *sim_); });
      sim_->ResetStageTimes();
      Steps(phase, model_.plan.plow_steps);
      return;
    }
  }
}

void Pipeline::Steps(Phase phase, int64_t steps) {
  const int64_t log_every = model_.plan.log_every;
  const int64_t first = sim_->state().step;
  PhaseTick tick{phase, 0, steps};
  for (int64_t k = 0; k < steps;) {
    // Chunks end on the log interval counted from the phase's start, so that rows,
    // snapshots and frames fall on the same steps whatever the observers.
    const int64_t chunk = std::min(log_every - k % log_every, steps - k);
    sim_->Advance(chunk);
    k += chunk;
    tick.step = sim_->state().step - first;
    outcome_.phases[int(phase)].steps = tick.step;
    if (Stopped()) break;
    Notify([&](RunObserver& o) { o.Advanced(tick, *sim_); });
  }
  Notify([&](RunObserver& o) { o.PhaseEnded(tick, *sim_); });
}

}  // namespace furrow
