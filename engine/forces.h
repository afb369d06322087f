// The force stages of a step. Inside the step's one parallel region each thread runs its
// own part of them (a slice of the grains, a range of pair blocks); called anywhere else
// they run on the calling thread.
// Pair forces are computed into per-pair slots, then each
// grain gathers its own pairs in a fixed order: no scattered read-modify-write, no
// atomics, and the same sums whatever the thread count.
#pragma once

#include "engine/model.h"
#include "engine/pair_kernel.h"
#include "engine/parallel.h"
#include "engine/state.h"

namespace furrow {

// Copies the grains' positions, velocities, radii and inverse masses into
// State::kinematics, where a step reads and moves them: all grains (sizing it), or those of
// `slice` (sized already).
void SyncKinematics(State& state);
void SyncKinematics(State& state, Range slice);
// Copies the positions and velocities the steps moved in State::kinematics back to Grains.
void StoreKinematics(State& state);
void StoreKinematics(State& state, Range slice);

// Sizes what the force stages write per block, after the lists change (BuildNeighborLists
// calls it).
void PrepareForceBuffers(State& state);

// Grain-grain contacts over the half list, in blocks of kPairBlock pairs: writes
// PairList::fx, fy, fs, updates xi, and writes each block's dissipation into
// block_dissipation[buffer] (two buffers, so that the serial end of a step can read one
// while the next step writes the other). All blocks, or those of `blocks` (a thread's part
// inside the step's region: the caller waits for all parts before anything reads the
// pairs' forces, Simulation::Advance).
// Forces go to the pairs' own slots (OwnSlots), or where `slots` says. With
// State::fetch_ahead, each block asks the memory for the grains' lines the next block reads;
// without, only when the next block reads grains from `fetch_from` on (another thread's,
// whose lines come from its core).
int64_t PairBlockCount(const State& state);
PairForceSlots OwnSlots(State& state);
void ComputePairForces(const Model& model, State& state, int buffer = 0);
void ComputePairForces(const Model& model, State& state, int buffer, Range blocks,
                       const PairForceSlots& slots, int64_t fetch_from = INT64_MAX);

// Sets each grain's force and torque: gravity plus its pairs' forces, for all grains in
// Grains, or for those of `slice` in `out`.
void GatherForces(const Model& model, State& state);
void GatherForces(const Model& model, State& state, Range slice, const PairForceSlots& slots,
                  const GrainForces& out);

// Adds the container walls' and the plate's contact forces to the grains of `slice` (their
// forces in `out`), with the plate where `plate` says (a thread's own copy inside the
// step's region).
void AddBoundaryForces(const Model& model, State& state, Range slice, const Plate& plate,
                       const GrainForces& out, BoundaryCursor* cursor = nullptr);
// The chunk sums of a step's dissipation (engine/dissipation_chunks.h) sized to the pair
// blocks' or the list's entries.
void SizeChunkSums(PairList& pairs);
void SizeChunkSums(BoundaryList& list);
// The entries of a boundary list (sorted by grain) whose grain lies in `grains`.
Range EntriesOf(const BoundaryList& list, Range grains);
// The plate's reaction (Plate::fx, fy) from its contacts' forces, summed in list order.
void SumPlateReaction(State& state);
// Both, for all grains.
void AddBoundaryForces(const Model& model, State& state);

}  // namespace furrow
