#include "engine/pair_kernel.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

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
// `furrow bench`, AVX-512 and AVX2 alike): the loads overlap the arithmetic. The AVX-512
// path goes further: a pass of its own loads each grain's whole line and transposes eight
// at a time (LoadRelativeAvx512), where the compiler loaded and inserted every field alone
// (the pair stage 0.214 -> 0.185 s per 20,000 bench steps, the same numbers).

// What a pair needs of its two grains: b - a in position and velocity, the two surface
// speeds of the spins summed, a.omega a.r + b.omega b.r (one fma, as below), and the radii
// summed.
struct RelativeBlock {
  alignas(64) double dx[kPairBlock], dy[kPairBlock], dvx[kPairBlock], dvy[kPairBlock],
      spin[kPairBlock], radius_sum[kPairBlock];
};

// kGiven: the relative motion is in `given` (filled by a path's own loader), else the
// loop reads the two grains itself.
template <bool kGiven>
[[gnu::always_inline]] inline void PairBlockBody(const ContactLawParams& shared_law, double dt,
                                                 int64_t begin, int64_t end,
                                                 const PairBlockArgs& args,
                                                 const RelativeBlock* given = nullptr) {
  // A copy: the compiler cannot tell that the stores below never change the caller's.
  const ContactLawParams law = shared_law;
  // Per-pair dissipation, summed after the loop.
  alignas(64) double dn[kPairBlock], dtan[kPairBlock], dsl[kPairBlock];
  const int count = int(end - begin);
  const int32_t* __restrict pi = args.pi + begin;
  const int32_t* __restrict pj = args.pj + begin;
  const GrainKinematics* __restrict kin = args.kinematics;
  const double* __restrict cn = args.damping + begin;
  double* __restrict hist = args.xi + begin;
  double* __restrict ox = args.fx;
  double* __restrict oy = args.fy;
  double* __restrict os = args.fs;
#pragma omp simd
  for (int q = 0; q < count; ++q) {
    double dx, dy, dvx, dvy, spin, radius_sum;
    if constexpr (kGiven) {
      dx = given->dx[q], dy = given->dy[q], dvx = given->dvx[q], dvy = given->dvy[q];
      spin = given->spin[q];
      radius_sum = given->radius_sum[q];
    } else {
      const GrainKinematics& a = kin[pi[q]];
      const GrainKinematics& b = kin[pj[q]];
      dx = b.x - a.x, dy = b.y - a.y, dvx = b.vx - a.vx, dvy = b.vy - a.vy;
      spin = std::fma(a.omega, a.radius, b.omega * b.radius);
      radius_sum = a.radius + b.radius;
    }
    const double dist = std::sqrt(std::fma(dx, dx, dy * dy));
    // Normal n from a to b, tangent t = n rotated by +90 degrees.
    const double inv = 1.0 / dist;
    const double nx = dx * inv, ny = dy * inv;
    const double overlap = radius_sum - dist;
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

// The next block's grain lines, all asked for at once (the paths whose loop loads the grains
// itself; the AVX-512 path spreads them over its line loads).
void FetchNextLines(const PairBlockArgs& args) {
  for (int64_t k = args.fetch_first; k <= args.fetch_last; ++k) {
    __builtin_prefetch(args.kinematics + k);
  }
}

void PairBlockSse2(const ContactLawParams& law, double dt, int64_t begin, int64_t end,
                   const PairBlockArgs& args) {
  FetchNextLines(args);
  PairBlockBody<false>(law, dt, begin, end, args);
}

#if defined(__x86_64__)
// The instruction sets of x86-64-v3 and v4 by name, not "arch=": GCC inlines a function
// (the contact law, std::min) into one with another target only when the arch is the same.
#define FURROW_V3_ISA "avx,avx2,bmi,bmi2,f16c,fma,lzcnt,movbe,xsave,popcnt,sse3,ssse3,sse4.1,sse4.2"
[[gnu::target(FURROW_V3_ISA)]] void PairBlockAvx2(const ContactLawParams& law, double dt,
                                                  int64_t begin, int64_t end,
                                                  const PairBlockArgs& args) {
  FetchNextLines(args);
  PairBlockBody<false>(law, dt, begin, end, args);
}

#define FURROW_V4_ISA FURROW_V3_ISA ",avx512f,avx512bw,avx512cd,avx512dq,avx512vl"

// GCC 12's AVX-512 headers start the unpack and shuffle results from an undefined value
// (_mm512_undefined_pd) and then warn that it may be used uninitialised: it is not.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// Eight grains' lines (x, y, vx, vy, omega, radius, pad, pad), one per row, to their first
// six fields, one per vector of eight grains: a transpose in 22 shuffles. The compiler's
// own version of these loads (each field of each grain loaded alone and inserted) was
// half of the pair loop's instructions.
[[gnu::target(FURROW_V4_ISA)]] inline void Transpose8x6(const __m512d r[8], __m512d c[6]) {
  __m512d t[8], u[8];
  for (int k = 0; k < 8; k += 2) {
    t[k] = _mm512_unpacklo_pd(r[k], r[k + 1]);      // fields 0 2 4 6 of rows k, k+1
    t[k + 1] = _mm512_unpackhi_pd(r[k], r[k + 1]);  // fields 1 3 5 7
  }
  const __m512i lo = _mm512_set_epi64(13, 12, 5, 4, 9, 8, 1, 0);
  const __m512i hi = _mm512_set_epi64(15, 14, 7, 6, 11, 10, 3, 2);
  for (int k = 0; k < 8; k += 4) {
    u[k] = _mm512_permutex2var_pd(t[k], lo, t[k + 2]);          // fields 0, 4 of 4 rows
    u[k + 1] = _mm512_permutex2var_pd(t[k], hi, t[k + 2]);      // 2, 6
    u[k + 2] = _mm512_permutex2var_pd(t[k + 1], lo, t[k + 3]);  // 1, 5
    u[k + 3] = _mm512_permutex2var_pd(t[k + 1], hi, t[k + 3]);  // 3, 7
  }
  c[0] = _mm512_shuffle_f64x2(u[0], u[4], _MM_SHUFFLE(1, 0, 1, 0));
  c[4] = _mm512_shuffle_f64x2(u[0], u[4], _MM_SHUFFLE(3, 2, 3, 2));
  c[2] = _mm512_shuffle_f64x2(u[1], u[5], _MM_SHUFFLE(1, 0, 1, 0));
  c[1] = _mm512_shuffle_f64x2(u[2], u[6], _MM_SHUFFLE(1, 0, 1, 0));
  c[5] = _mm512_shuffle_f64x2(u[2], u[6], _MM_SHUFFLE(3, 2, 3, 2));
  c[3] = _mm512_shuffle_f64x2(u[3], u[7], _MM_SHUFFLE(1, 0, 1, 0));
}

// The list's own arrays, asked for this many pairs ahead (two blocks) on the AVX-512 path.
constexpr int64_t kListAhead = 2 * kPairBlock;

// The relative motion of pairs [begin, begin + count), eight at a time by whole lines, the
// rest one by one: the same operations as PairBlockBody's own loads, so the same numbers.
// Every eight pairs it also asks the memory for a share of the next block's grain lines
// (args.fetch_first .. fetch_last) and, when there are such lines, for the list's arrays
// kListAhead pairs on. Spread so, at a million grains, the pair stage took 7.0-7.3 ns a
// grain-step; with the lines all asked for at the block's start 8.9-9.9, and with the
// list's arrays asked for too, all at once, slower still (interleaved benches).
[[gnu::target(FURROW_V4_ISA)]] void LoadRelativeAvx512(const PairBlockArgs& args, int64_t begin,
                                                       int count, RelativeBlock& out) {
  static_assert(sizeof(GrainKinematics) == 64 && alignof(GrainKinematics) == 64);
  const int32_t* __restrict pi = args.pi + begin;
  const int32_t* __restrict pj = args.pj + begin;
  const GrainKinematics* __restrict kin = args.kinematics;
  const double* base = &kin[0].x;
  int64_t fetch = args.fetch_first;
  const int64_t fetch_last = args.fetch_last;
  const int64_t rounds = std::max(1, count / 8);
  const int64_t per_round = (fetch_last - fetch + rounds) / rounds;
  // Pairs of the list from this block's start on: how far ahead its arrays may be asked for.
  const int64_t list_left = fetch <= fetch_last ? args.list_size - begin : 0;
  const auto ask = [](const void* p) { _mm_prefetch(static_cast<const char*>(p), _MM_HINT_T0); };
  int q = 0;
  for (; q + 8 <= count; q += 8) {
    for (int64_t e = 0; e < per_round && fetch <= fetch_last; ++e, ++fetch) ask(kin + fetch);
    if (q + kListAhead < list_left) {
      const int64_t ahead = begin + q + kListAhead;
      if (q % 16 == 0) {  // 16 indices a line
        ask(args.pi + ahead);
        ask(args.pj + ahead);
      }
      ask(args.damping + ahead);
      ask(args.xi + ahead);
    }
    __m512d ra[8], rb[8], a[6], b[6];
    for (int k = 0; k < 8; ++k) {
      ra[k] = _mm512_load_pd(base + 8 * int64_t(pi[q + k]));
      rb[k] = _mm512_load_pd(base + 8 * int64_t(pj[q + k]));
    }
    Transpose8x6(ra, a);
    Transpose8x6(rb, b);
    _mm512_store_pd(out.dx + q, _mm512_sub_pd(b[0], a[0]));
    _mm512_store_pd(out.dy + q, _mm512_sub_pd(b[1], a[1]));
    _mm512_store_pd(out.dvx + q, _mm512_sub_pd(b[2], a[2]));
    _mm512_store_pd(out.dvy + q, _mm512_sub_pd(b[3], a[3]));
    _mm512_store_pd(out.spin + q, _mm512_fmadd_pd(a[4], a[5], _mm512_mul_pd(b[4], b[5])));
    _mm512_store_pd(out.radius_sum + q, _mm512_add_pd(a[5], b[5]));
  }
  for (; fetch <= fetch_last; ++fetch) ask(kin + fetch);
  for (; q < count; ++q) {
    const GrainKinematics& a = kin[pi[q]];
    const GrainKinematics& b = kin[pj[q]];
    out.dx[q] = b.x - a.x, out.dy[q] = b.y - a.y, out.dvx[q] = b.vx - a.vx;
    out.dvy[q] = b.vy - a.vy;
    out.spin[q] = std::fma(a.omega, a.radius, b.omega * b.radius);
    out.radius_sum[q] = a.radius + b.radius;
  }
}

#pragma GCC diagnostic pop

// prefer-vector-width: GCC's default tuning keeps AVX-512 code 256 bits wide; eight lanes
// are what makes this path worth having (with the line loads, the pair stage 1.5x the AVX2
// path's speed, measured with `FURROW_ISA=avx2 furrow bench`).
[[gnu::target(FURROW_V4_ISA ",prefer-vector-width=512")]] void PairBlockAvx512(
    const ContactLawParams& law, double dt, int64_t begin, int64_t end, const PairBlockArgs& args) {
  RelativeBlock relative;
  LoadRelativeAvx512(args, begin, int(end - begin), relative);
  PairBlockBody<true>(law, dt, begin, end, args, &relative);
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
