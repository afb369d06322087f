#include "engine/pipeline.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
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

// When in the run the simulation is now, as the force log counts time: from the plate's
// start, negative while the plate relaxes.
std::string Pipeline::When() const {
  const State& state = sim_->state();
  char text[160];
  switch (phase_) {
    case Phase::kSeat:
      return "while re-seating the bed, before the plate went in";
    case Phase::kRelax: {
      const int64_t left = model_.plan.relax_steps - (state.step - phase_first_step_);
      std::snprintf(text, sizeof text, "t = %.4g s, while the plate relaxes before it moves",
                    -double(left) * model_.dt);
      return text;
    }
    case Phase::kPlow:
      std::snprintf(text, sizeof text, "t = %.4g s, x = %.4g m of travel", sim_->plate_time(),
                    state.plate.displacement);
      return text;
    default:
      std::snprintf(text, sizeof text, "t = %.4g s", state.time);
      return text;
  }
}

bool Pipeline::Stopped() {
  if (outcome_.status != RunStatus::kComplete) return true;
  if (sim_ && sim_->instability()) {
    outcome_.status = RunStatus::kUnstable;
    outcome_.message = sim_->instability()->Message(When());
  } else if (stop_requested_ && stop_requested_()) {
    outcome_.status = RunStatus::kInterrupted;
    outcome_.message = "interrupted by signal";
  }
  return outcome_.status != RunStatus::kComplete;
}

const RunOutcome& Pipeline::Run(Phase last) {
  while (next_phase_ <= int(last) && !Stopped()) {
    const Phase phase = Phase(next_phase_++);
    phase_ = phase;
    phase_first_step_ = sim_ ? sim_->state().step : 0;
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

// A bed whose free surface is not inside the box, or so low that the plate would reach
// through the floor, is no bed to plow: the run stops there.
bool Pipeline::BedUsable() {
  const double surface = bed_.free_surface;
  const bool prepared = model_.bed.file.empty();
  char text[400];
  if (!(surface > 0.0) || !std::isfinite(surface) || surface > model_.height) {
    std::snprintf(text, sizeof text,
                  "the bed's free surface is at y = %.4g m, %s the container (0 .. %.4g m, "
                  "container.height)%s",
                  surface, surface > 0.0 ? "above" : "outside", model_.height,
                  prepared ? ": the pour went unstable or did not come to rest (raise "
                             "bed.settle_time_max, or lower time.dt)"
                           : ": bed.file holds no bed that fits the container");
  } else if (surface - model_.plate.shape.depth < 0.0) {
    std::snprintf(text, sizeof text,
                  "the bed's free surface is at y = %.4g m, so the plate's lowest point "
                  "(plate.depth = %.4g m below it) would be below the floor; %s",
                  surface, model_.plate.shape.depth,
                  prepared ? "the bed settled lower than bed.depth: lower plate.depth or raise "
                             "bed.packing_fraction"
                           : "lower plate.depth or give a deeper bed.file");
  } else {
    return true;
  }
  outcome_.status = prepared ? RunStatus::kUnstable : RunStatus::kFailed;
  outcome_.message = text;
  return false;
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
      if (Stopped() || !BedUsable()) return;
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
    governor_.Advance(*sim_, chunk);
    k += chunk;
    tick.step = sim_->state().step - first;
    outcome_.phases[int(phase)].steps = tick.step;
    if (Stopped()) break;
    Notify([&](RunObserver& o) { o.Advanced(tick, *sim_); });
  }
  omp_set_num_threads(governor_.threads());  // the run's count again, for what follows
  Notify([&](RunObserver& o) { o.PhaseEnded(tick, *sim_); });
}

}  // namespace furrow
