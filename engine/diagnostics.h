// Whole-state measures for the log and the watchdog: energies, the largest overlap,
// the number of contacts; and the energy budget since a reference instant. A separate
// pass, run every few steps, so that the force loop carries no reductions (the
// dissipation the steps add up is in State::energy).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <span>

#include "engine/model.h"
#include "engine/parallel.h"
#include "engine/state.h"

namespace furrow {

struct Diagnostics {
  double kinetic_energy = 0.0;      // J (per m of cylinder), translation + rotation
  double potential_energy = 0.0;    // J, gravity, from y = 0
  double elastic_energy = 0.0;      // J, stored in the contact springs: the normal ...
  double elastic_normal = 0.0;      // J, K_n delta^2 / 2 ...
  double elastic_tangential = 0.0;  // J, ... and tangential, K_s xi^2 / 2
  double max_overlap_ratio = 0.0;   // largest overlap / smaller radius of the contact
  int64_t contacts = 0;             // touching grain-grain, grain-wall and grain-plate
  bool finite = true;               // no NaN or infinity in positions or velocities
  int32_t first_bad_grain = -1;     // a grain with non-finite state
  // Where the grains reach, for the watchdog's "left the box" (part of this pass, not one of
  // its own): the largest distance a centre lies below the floor or beyond a side wall by
  // more than two radii (> 0: a grain is out), and the highest centre; each with the first
  // grain that has it.
  double past_walls = -std::numeric_limits<double>::infinity();  // m
  int32_t past_walls_grain = -1;
  double highest = -std::numeric_limits<double>::infinity();  // m
  int32_t highest_grain = -1;
};

Diagnostics Diagnose(const Model& model, const State& state);

// The same pass in fixed blocks (the grains', then the pairs'), for threads that share it
// out (Simulation::Advance): DiagnoseBlock for each of the DiagnoseBlockCount blocks, then
// DiagnoseTotal of the parts in block order. The same numbers whoever does which block.
int64_t DiagnoseBlockCount(const State& state);
// The blocks of a thread whose grains are `grains` and whose pairs are `pairs` (parts of a
// cut of each into consecutive parts, one a thread): those whose first grain or pair is
// one of its own, its grain blocks and its pair blocks. Each block falls to one thread, and
// each thread reads little of what the others wrote: with the blocks shared out in equal
// numbers, one thread had read every other thread's grains at each look (at 1e4 grains the
// first nine of seventeen blocks are all the grains), and their next stores took those lines
// back.
std::array<Range, 2> DiagnoseBlocksOf(const State& state, Range grains, Range pairs);
// Into `part` (an element of the caller's array, as the sums were when they were first
// measured: summed in registers instead, the compiler fuses their multiply-adds and the
// energies change in their last bits).
void DiagnoseBlock(const Model& model, const State& state, int64_t block, Diagnostics& part);
Diagnostics DiagnoseTotal(const Model& model, const State& state,
                          std::span<const Diagnostics> parts);

// The grains' energy and the ledger at one instant, to measure the budget from.
struct EnergyMark {
  double kinetic = 0.0, potential = 0.0, elastic = 0.0;  // J
  EnergyLedger ledger;
};
EnergyMark MarkEnergy(const Diagnostics& d, const State& state);

// Since a mark: the plate's work, the change of each energy, what each channel
// dissipated, and what is left over, all J per m. The balance error is the integrator's
// and the ledger's error (ContactDissipation balances to O(dt^2) a step); divided by the
// plate's work it is the run's accuracy number.
struct EnergyBudget {
  double plate_work = 0.0;
  double kinetic = 0.0, potential = 0.0, elastic = 0.0;  // changes
  double normal_damping = 0.0, tangential_damping = 0.0, sliding = 0.0, drag = 0.0;
  double dissipated() const { return normal_damping + tangential_damping + sliding + drag; }
  double balance_error() const { return kinetic + potential + elastic + dissipated() - plate_work; }
};
EnergyBudget BudgetSince(const EnergyMark& mark, const Diagnostics& d, const State& state);

}  // namespace furrow
