// A run as one list of named phases, the same for `furrow run`, `furrow bench`, the
// tests and the studies:
//   bed     the prepared bed (settled now, or from a BedSource such as the app's cache)
//   seat    seat a bed without contact history (read from a file) under the run's
//           friction (engine/bed.h, ReseatBed); a prepared bed is seated already
//   insert  place the plate (PlacePlate) and remove the grains it overlaps
//   relax   the plate at rest for plan.relax_steps, under the pour's drag
//   plow    the plate moving at V over its travel
// The steps go in chunks of at most a log interval, one parallel region each
// (Simulation::Advance). Observers are told when a phase starts and ends and after
// every chunk, and decide themselves what is due (a force-log row, a snapshot, a
// frame): the run attaches only the observers its outputs need.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/bed.h"
#include "engine/model.h"
#include "engine/simulation.h"
#include "engine/thread_governor.h"

namespace furrow {

enum class Phase { kBed, kSeat, kInsert, kRelax, kPlow };
inline constexpr int kPhaseCount = 5;
const char* PhaseName(Phase phase);  // "bed", "seat", ...

// Where a phase is: steps done of its steps (for kBed an upper bound, settling may end
// early).
struct PhaseTick {
  Phase phase = Phase::kBed;
  int64_t step = 0;
  int64_t steps = 0;
  bool last() const { return step == steps; }
};

class RunObserver {
 public:
  virtual ~RunObserver() = default;
  // The bed phase has no Simulation of the run yet: its progress comes on its own.
  virtual void BedProgress(const PhaseTick& /*tick*/) {}
  virtual void PhaseStarted(Phase /*phase*/, const Simulation& /*sim*/) {}
  virtual void Advanced(const PhaseTick& /*tick*/, const Simulation& /*sim*/) {}
  virtual void PhaseEnded(const PhaseTick& /*tick*/, const Simulation& /*sim*/) {}
};

enum class RunStatus { kComplete, kUnstable, kInterrupted, kFailed };
const char* RunStatusName(RunStatus status);  // "complete", "unstable", ...

struct PhaseRecord {
  int64_t steps = 0;        // steps done
  double wall_seconds = 0;  // wall time, observers included
};

struct RunOutcome {
  RunStatus status = RunStatus::kComplete;
  std::string message;  // why the run stopped, when it did
  std::array<PhaseRecord, kPhaseCount> phases{};
  const PhaseRecord& of(Phase p) const { return phases[int(p)]; }
};

// Where the bed of a run comes from: settled now (PrepareBed), or taken from a store.
// `progress` follows PrepareBed's contract (engine/bed.h).
using BedSource = std::function<PreparedBed(const Model&, const SettleProgress& progress)>;

class Pipeline {
 public:
  // `stop_requested` is polled after every chunk (a Ctrl-C); empty = never.
  explicit Pipeline(const Model& model, BedSource beds = {},
                    std::function<bool()> stop_requested = {});

  // Observers are told in the order they were added. Not owned.
  void Observe(RunObserver* observer) { observers_.push_back(observer); }

  // Runs the phases not run yet, in order, through `last`; a later call goes on from
  // there (the app attaches its file writers once the bed is there and the plate in).
  // An observer that throws (a file that can no longer be written) stops the run as
  // kFailed with its message. Once stopped, a run stays stopped.
  const RunOutcome& Run(Phase last = Phase::kPlow);
  const RunOutcome& outcome() const { return outcome_; }

  const Model& model() const { return model_; }
  const PreparedBed& bed() const { return bed_; }
  int grains_removed() const { return removed_; }
  double seat_time() const { return seat_time_; }  // s of simulated time
  const ThreadGovernor& governor() const { return governor_; }
  // Valid after the bed phase.
  Simulation& simulation() { return *sim_; }
  const Simulation& simulation() const { return *sim_; }

 private:
  void RunPhase(Phase phase);
  // Steps a phase in chunks that end on the log interval, telling the observers.
  void Steps(Phase phase, int64_t steps);
  // Sets the outcome when the simulation went unstable or a stop was asked for.
  bool Stopped();
  // Sets the outcome when the bed is not one to plow (its surface outside the box).
  bool BedUsable();
  std::string When() const;
  template <typename F>
  void Notify(F&& call) {
    for (RunObserver* o : observers_) call(*o);
  }

  Model model_;
  BedSource beds_;
  std::function<bool()> stop_requested_;
  std::vector<RunObserver*> observers_;
  PreparedBed bed_;
  std::unique_ptr<Simulation> sim_;
  int removed_ = 0;
  double seat_time_ = 0.0;
  // Created with the pipeline, from OpenMP's count then (the run's, app/run_command.cc).
  ThreadGovernor governor_;
  int next_phase_ = 0;            // the first phase not run yet
  Phase phase_ = Phase::kBed;     // the phase running (or the last run)
  int64_t phase_first_step_ = 0;  // the simulation's step when it began
  RunOutcome outcome_;
};

}  // namespace furrow
