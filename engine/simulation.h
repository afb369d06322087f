// One simulation: the immutable Model, the State each step changes, and the step as a
// short list of named, timed stages.
#pragma once

#include <array>
#include <atomic>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "engine/bed.h"
#include "engine/diagnostics.h"
#include "engine/model.h"
#include "engine/snapshot.h"
#include "engine/state.h"
#include "engine/watchdog.h"
#include "engine/work_split.h"

namespace furrow {

enum class Stage { kIntegrate, kNeighbors, kPairForces, kGather, kBoundaries, kCheck, kCount };
inline constexpr int kStageCount = int(Stage::kCount);
const char* StageName(Stage stage);

struct StageTimes {
  std::array<double, kStageCount> seconds{};  // wall time spent in each stage
  int64_t steps = 0;
};

// The watchdog runs every this many steps: often enough to stop a blow-up within a
// millisecond of simulated time, rarely enough that its whole-state pass costs ~5 %.
inline constexpr int kCheckInterval = 16;

class Simulation {
 public:
  // Grains from a bed or any set of disks (Snapshot's x, y, radius; velocities if given),
  // with the tangential springs of their contacts when known (engine/bed.h).
  Simulation(const Model& model, const Snapshot& grains,
             const std::vector<ContactHistory>& history = {});

  void Step();
  // `steps` steps in one parallel region (cheaper than as many Step() calls on several
  // threads, the same numbers); stops early when the watchdog finds the run unstable. The
  // watchdog looks every kCheckInterval steps and at the last step.
  void Advance(int64_t steps);

  // Places the plate below the free surface (PlacePlate) and removes the grains it
  // overlaps. Returns how many grains were removed.
  int InsertPlate(double free_surface);
  // The plate begins to move at the model's speed; displacements count from here.
  void StartPlate();

  // Puts grain order[k] at index k; every contact keeps its history (engine/plate.h).
  void Reorder(const std::vector<int32_t>& order);

  void SetFriction(double mu) { state_.friction = mu; }
  void SetBackgroundDamping(double gamma) { state_.background_damping = gamma; }

  // Diagnostics now, and the watchdog's verdict on them. The watchdog's own look at the
  // last step of an Advance is kept and given again (the force log asks at the same step:
  // one pass over the grains and pairs instead of two); anything that changes the state
  // otherwise forgets it.
  Diagnostics Diagnose() const;
  void ArmWatchdog() { watchdog_.Arm(state_, Diagnose()); }
  const std::optional<Instability>& instability() const { return instability_; }
  // The largest overlap the watchdog saw, and its bound (engine/watchdog.h).
  const Watchdog& watchdog() const { return watchdog_; }

  double drag() const { return -state_.plate.fx; }  // N, opposing the motion (+x)
  double lift() const { return state_.plate.fy; }   // N, up
  double plate_time() const;                        // s since the plate started (< 0 before)

  Snapshot TakeSnapshot(bool with_contacts) const;
  // Every grain-grain and grain-wall contact's spring that is not zero, by ids.
  std::vector<ContactHistory> ContactHistories() const;

  // Replaces the whole state (a checkpoint being loaded, engine/checkpoint.h) and re-arms
  // the watchdog on it. The state must belong to this model.
  void RestoreState(State state);

  const Model& model() const { return model_; }
  const State& state() const { return state_; }
  State& mutable_state() {
    looked_.reset();
    return state_;
  }
  const StageTimes& stage_times() const { return times_; }
  void ResetStageTimes() { times_ = StageTimes{}; }

 private:
  void Rebuild();
  void RestoreHistory(const std::vector<ContactHistory>& history);
  // `diagnosis`: the state's, when the step is one the watchdog looks at and the threads
  // have measured it together (null: measured here).
  // The chunks of a step's dissipation (engine/dissipation_chunks.h) that the threads have
  // summed, a range of chunks per thread in thread order: of the pair blocks, the walls' and
  // the plate's entries.
  struct SummedChunks {
    std::span<const Range> blocks, walls, plate;
  };
  void FinishStep(const Diagnostics* diagnosis = nullptr, const SummedChunks& summed = {});
  // A step's pairs in groups and its grains as they are done (engine/simulation.cc).
  struct StageClock;
  struct Finished {
    int64_t end = 0;      // grains finished up to here
    double max_d2 = 0.0;  // m^2, the next drift's largest displacement squared
  };
  // What finishing a grain does after the kick that ends its step: `store` its motion in
  // Grains (a watchdog look or the Advance's end reads them there), put its `forces` and
  // its pairs' in Grains' and the pair list's own arrays (only at the Advance's end: the
  // caller reads them, a look reads neither; so an Advance that a look stops keeps an
  // earlier end's forces there, which nothing reads: a stopped run takes no snapshot with
  // contacts), and `drift` it into the next step (that step's kick and drift; at a look
  // Grains keeps the step's end).
  struct StepEnd {
    bool store = false;
    bool forces = false;
    bool drift = false;
  };
  double FinishGrains(Range grains, const PairForceSlots& slots, const Plate& plate, StepEnd end,
                      GrainForceWindow& window, StageClock* clock);
  // How one thread's sweep of a step meets the others': before its first grain it calls
  // `await`, which returns once the serial end of the step before is done, and counts the
  // wait as waiting, not as the thread's work (engine/work_split.h). Empty: one thread.
  struct SweepSync {
    std::function<void()> await;
  };
  Finished StepInGroups(Range blocks, Range grains, int buffer, const PairForceSlots& slots,
                        const Plate& plate, StepEnd end, GrainForceWindow& window,
                        StageClock* clock, const SweepSync& sync);

  Model model_;
  State state_;
  Watchdog watchdog_;
  std::optional<Instability> instability_;
  // The master's stage clock writes it all along a step: a line of its own, apart from what
  // the other threads read.
  alignas(64) StageTimes times_;
  alignas(64) double free_surface_ = 0.0;  // m, the undisturbed surface the plate was placed from
  // How the grains (and with them the pair blocks) are cut among the threads, kept from one
  // Advance to the next.
  WorkSplit grain_split_;
  std::vector<Diagnostics> look_parts_;  // a watchdog look's blocks, when threads share them
  struct Look {
    int64_t step = 0;
    Diagnostics diagnosis;
  };
  std::optional<Look> looked_;  // the watchdog's last look, while the state is that step's
};

}  // namespace furrow
