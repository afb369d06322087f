#include "engine/pair_kernel.h"

#include <cmath>
#include <cstdlib>
#include <cstring>

#include "engine/lane_sum.h"

namespace furrow {

namespace {

// This file is compiled for baseline x86-64 (engine/CMakeLists.txt): what it shares with
// the rest of the program through headers (the contact law) is then safe on any CPU, and
// only the functions marked with a target below use wider instructions.
//
// Pairs are processed in blocks of kPairBlock: one loop the compiler vectorises reads
// each pair's two grains, then does the square root, the division and the contact law
// four or eight wide (sqrt and division share one unit: that is where the time goes).
// Reading the grains in the same loop, not in a scalar pass before it into arrays of
// relative positions and velocities, made the loop 1.3x faster (measured with
// `furrow bench`, AVX-512 and AVX2 alike): the loads overlap the arithmetic.
[[gnu::always_inline]] inline void PairBlockBody(const ContactLawParams& shared_law, double dt,
                                                 int64_t begin, int64_t end,
                                                 const PairBlockArgs& args) {
  // A copy: the compiler cannot tell that the stores below never change the caller's.
  const ContactLawParams law = shared_law;
  // Per-pair dissipation, summed after the loop.
  alignas(64) double dn[kPairBlock], dtan[kPairBlock], dsl[kPairBlock];
  const int count = int(end - begin);
  const int32_t* __restrict pi = args.pi + begin;
  const int32_t* __restrict pj = args.pj + begin;
  const GrainKinematics* __restrict kin = args.kinematics;
  const double* __restrict rs = args.radius_sum + begin;
  const double* __restrict cn = args.damping + begin;
  double* __restrict hist = args.xi + begin;
  double* __restrict ox = args.fx + begin;
  double* __restrict oy = args.fy + begin;
  double* __restrict os = args.fs + begin;
#pragma omp simd
  for (int q = 0; q < count; ++q) {
    const GrainKinematics& a = kin[pi[q]];
    const GrainKinematics& b = kin[pj[q]];
    const double dx = b.x - a.x, dy = b.y - a.y, dvx = b.vx - a.vx, dvy = b.vy - a.vy;
    const double spin = std::fma(a.omega, a.radius, b.omega * b.radius);
    const double dist = std::sqrt(std::fma(dx, dx, dy * dy));
    // Normal n from a to b, tangent t = n rotated by +90 degrees.
    const double inv = 1.0 / dist;
    const double nx = dx * inv, ny = dy * inv;
    const double overlap = rs[q] - dist;
    const double approach = -std::fma(dvx, nx, dvy * ny);
    // Surface velocity of b relative to a at the contact point, along t.
    const double slip = std::fma(-dvx, ny, dvy * nx) - spin;
    const double before = hist[q];
    double s, history = before;
    const double fn = LinearContactForce(law, cn[q], overlap, approach, slip, dt, history, s);
    hist[q] = history;
    // Force on a: pushed away from b (-n), dragged along by the tangential spring (+t).
    ox[q] = std::fma(-fn, nx, -(s * ny));
    oy[q] = std::fma(-fn, ny, s * nx);
    os[q] = s;
    const StepDissipation d =
        ContactDissipation(law, cn[q], overlap, approach, slip, dt, before, history, s);
    dn[q] = d.normal;
    dtan[q] = d.tangential;
    dsl[q] = d.sliding;
  }
  // The same sums on every path, whatever its vector width.
  args.dissipated[0] = LaneSum(dn, size_t(count));
  args.dissipated[1] = LaneSum(dtan, size_t(count));
  args.dissipated[2] = LaneSum(dsl, size_t(count));
}

void PairBlockSse2(const ContactLawParams& law, double dt, int64_t begin, int64_t end,
                   const PairBlockArgs& args) {
  PairBlockBody(law, dt, begin, end, args);
}

#if defined(__x86_64__)
// The instruction sets of x86-64-v3 and v4 by name, not "arch=": GCC inlines a function
// (the contact law, std::min) into one with another target only when the arch is the same.
#define FURROW_V3_ISA "avx,avx2,bmi,bmi2,f16c,fma,lzcnt,movbe,xsave,popcnt,sse3,ssse3,sse4.1,sse4.2"
[[gnu::target(FURROW_V3_ISA)]] void PairBlockAvx2(const ContactLawParams& law, double dt,
                                                  int64_t begin, int64_t end,
                                                  const PairBlockArgs& args) {
  PairBlockBody(law, dt, begin, end, args);
}

// prefer-vector-width: GCC's default tuning keeps AVX-512 code 256 bits wide; eight lanes
// are what makes this path worth having (pair loop 1.4x the AVX2 path's speed, measured).
[[gnu::target(FURROW_V3_ISA
              ",avx512f,avx512bw,avx512cd,avx512dq,avx512vl,prefer-vector-width=512")]] void
PairBlockAvx512(const ContactLawParams& law, double dt, int64_t begin, int64_t end,
                const PairBlockArgs& args) {
  PairBlockBody(law, dt, begin, end, args);
}
#endif

Isa DetectIsa() {
#if defined(__x86_64__)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("x86-64-v4")) return Isa::kAvx512;
  if (__builtin_cpu_supports("x86-64-v3")) return Isa::kAvx2;
#endif
  return Isa::kSse2;
}

Isa InitialIsa() {
  const Isa machine = MachineIsa();
  Isa asked;
  const char* env = std::getenv("FURROW_ISA");
  if (env && ParseIsa(env, asked) && int(asked) < int(machine)) return asked;
  return machine;
}

Isa active_isa = InitialIsa();

}  // namespace

const char* IsaName(Isa isa) {
  switch (isa) {
    case Isa::kSse2:
      return "sse2";
    case Isa::kAvx2:
      return "avx2";
    case Isa::kAvx512:
      return "avx512";
  }
  return "?";
}

bool ParseIsa(const char* name, Isa& isa) {
  for (Isa candidate : {Isa::kSse2, Isa::kAvx2, Isa::kAvx512}) {
    if (std::strcmp(name, IsaName(candidate)) == 0) {
      isa = candidate;
      return true;
    }
  }
  return false;
}

Isa MachineIsa() {
  static const Isa machine = DetectIsa();
  return machine;
}

Isa KernelIsa() { return active_isa; }

void SetKernelIsa(Isa isa) { active_isa = int(isa) < int(MachineIsa()) ? isa : MachineIsa(); }

void PairBlock(Isa isa, const ContactLawParams& law, double dt, int64_t begin, int64_t end,
               const PairBlockArgs& args) {
  switch (isa) {
#if defined(__x86_64__)
    case Isa::kAvx512:
      return PairBlockAvx512(law, dt, begin, end, args);
    case Isa::kAvx2:
      return PairBlockAvx2(law, dt, begin, end, args);
#endif
    default:
      return PairBlockSse2(law, dt, begin, end, args);
  }
}

}  // namespace furrow
