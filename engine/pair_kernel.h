// The pair loop, the step's hottest, compiled for three instruction sets in one binary
// and chosen when the program starts: AVX-512 where the CPU reports it, else AVX2 + FMA,
// else SSE2. The widths give the same forces to the last bit (the loop has no sum across
// pairs: the dissipation sums run eight lanes wide in a fixed order on every path), so
// the number of lanes is a matter of speed only. The SSE2 path has no FMA: a*b + c rounds
// twice there, and its numbers differ from the others' in the last bits.
#pragma once

#include <cstdint>

#include "engine/contact_law.h"
#include "engine/state.h"

namespace furrow {

enum class Isa : int { kSse2 = 0, kAvx2 = 1, kAvx512 = 2 };

const char* IsaName(Isa isa);
// The widest path this CPU runs (and this build was compiled with).
Isa MachineIsa();
// The path in use: MachineIsa(), or FURROW_ISA=sse2|avx2|avx512 from the environment
// when the machine has it (a wider one than the machine has falls back to MachineIsa()).
Isa KernelIsa();
// For tests and the bench: the path to use from now on (clamped to MachineIsa()).
void SetKernelIsa(Isa isa);
// Reads an ISA name ("sse2", "avx2", "avx512"); false when it is none of them.
bool ParseIsa(const char* name, Isa& isa);

// Pairs per block of the pair loop: a block is a unit of work and of the dissipation sums.
inline constexpr int kPairBlock = 256;

// The inputs and outputs of pairs [begin, end) of the half list (engine/state.h, PairList):
// the inputs and xi at [begin, end) of the list's arrays, the forces at [0, end - begin) of
// the block's own slots (engine/state.h, PairForceSlots).
struct PairBlockArgs {
  const int32_t* pi;
  const int32_t* pj;
  const GrainKinematics* kinematics;
  const double* damping;
  double* xi;  // updated
  double* fx;  // written: force on i from j
  double* fy;
  double* fs;          // written: signed tangential force
  double* dissipated;  // written: the block's normal, tangential and sliding dissipation, J
  // Grains whose lines the next block reads, asked of the memory while this one runs (none
  // when fetch_first > fetch_last), and the pairs in the whole list (how far ahead its
  // arrays may be asked for).
  int64_t fetch_first = 0, fetch_last = -1;
  int64_t list_size = 0;
};

// One block of at most kPairBlock pairs, on the given path.
void PairBlock(Isa isa, const ContactLawParams& law, double dt, int64_t begin, int64_t end,
               const PairBlockArgs& args);

}  // namespace furrow
