// The machine a run is on: its cores and its memory, for the checks that a scene fits
// it (app/scene_checks.cc) and for the thread count a run uses (app/run_command.cc).
#pragma once

#include <cstdint>

namespace furrow {

// Cores this process may run on (its CPU affinity), at least 1.
int AvailableCores();

// Bytes of memory this process may use: the physical memory, or the control group's
// limit when that is lower (a container, a Slurm job); 0 when unknown.
int64_t AvailableMemoryBytes();

// How long two threads take to pass a cache line there and back (the mean of many, ns), or
// 0 with one core. On these virtual machines it is 70-110 ns at times and 330-430 ns at
// others, by where the host puts the two cores: a step that two threads share moves some
// hundreds of lines between them, and a bed of ten thousand grains gave 1.84-1.96x on two
// threads in the first spells, 1.57-1.72x in the second (two simulations side by side, one a
// thread, kept their full speed in both).
double CoreRoundTripNanoseconds();

// A thread's share of the grains below which another thread costs more at the step's
// barrier than it saves: a step of 500 grains takes ~15 us.
inline constexpr int64_t kGrainsPerThread = 500;

// The threads a run of `grains` grains uses when it asks for `requested`: at most the
// cores, and at most one per kGrainsPerThread grains. Results do not depend on the thread
// count, so fewer threads give the same numbers, only sooner than threads that wait for a
// core or for each other.
int UsableThreads(int requested, int64_t grains);

}  // namespace furrow
