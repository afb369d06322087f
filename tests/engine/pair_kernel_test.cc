// The pair kernel's instruction-set paths (engine/pair_kernel.h) against each other on
// the same pairs: AVX-512 and AVX2 must agree to the last bit (both round a*b + c once),
// SSE2 (no FMA) to round-off. Each path is only run where the machine has it; the test
// says which it compared.
#include "engine/pair_kernel.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace furrow {
namespace {

// Pairs of grains of a 5 mm bed: most touching, some apart, with velocities, spins and
// springs of every sign so that sliding, sticking and opening all occur.
struct RandomPairs {
  std::vector<GrainKinematics> kin;
  std::vector<int32_t> i, j;
  std::vector<double> damping, xi;

  explicit RandomPairs(int count) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int p = 0; p < count; ++p) {
      const double ra = 0.005 * (1.0 + 0.2 * u(rng)), rb = 0.005 * (1.0 + 0.2 * u(rng));
      const double angle = M_PI * u(rng), gap = 0.0008 * u(rng) - 0.0002;
      GrainKinematics a{0.3 + 0.2 * u(rng),
                        0.1 + 0.1 * u(rng),
                        0.1 * u(rng),
                        0.1 * u(rng),
                        20.0 * u(rng),
                        ra,
                        0.0,
                        0.0};
      GrainKinematics b = a;
      b.x += (ra + rb + gap) * std::cos(angle);
      b.y += (ra + rb + gap) * std::sin(angle);
      b.vx = 0.1 * u(rng);
      b.vy = 0.1 * u(rng);
      b.omega = 20.0 * u(rng);
      b.radius = rb;
      i.push_back(int32_t(kin.size()));
      kin.push_back(a);
      j.push_back(int32_t(kin.size()));
      kin.push_back(b);
      damping.push_back(0.5 + 0.3 * u(rng));
      xi.push_back(1e-4 * u(rng));
    }
  }
};

struct Output {
  std::vector<double> xi, fx, fy, fs, dissipated;
};

Output RunPath(Isa isa, const RandomPairs& pairs, int64_t begin, int64_t end) {
  const ContactLawParams law = MakeContactLaw(1e5, 0.8e5, 0.46, 0.0);
  const size_t n = pairs.i.size();
  Output out{pairs.xi, std::vector<double>(n), std::vector<double>(n), std::vector<double>(n),
             std::vector<double>(3)};
  PairBlock(
      isa, law, 6.2e-5, begin, end,
      {pairs.i.data(), pairs.j.data(), pairs.kin.data(), pairs.damping.data(), out.xi.data(),
       out.fx.data() + begin, out.fy.data() + begin, out.fs.data() + begin, out.dissipated.data()});
  return out;
}

// Every block length from 1 to a full block (the vector loops' remainders differ by width,
// and the AVX-512 path loads eight pairs' grains at a time, the rest one by one), starting
// at several places in the list: each path the machine has against SSE2's scalar code, bit
// for bit.
TEST(PairKernel, EveryPathGivesTheSameNumbersToTheLastBit) {
  const RandomPairs pairs(kPairBlock);
  const Isa machine = MachineIsa();
  std::printf("this machine's widest path: %s\n", IsaName(machine));
  int compared = 0;
  for (int64_t count = 1; count <= kPairBlock; count += (count < 40 ? 1 : 24)) {
    const int64_t begin = std::min<int64_t>(count % 5, kPairBlock - count), end = begin + count;
    SCOPED_TRACE("block of " + std::to_string(count) + " pairs from " + std::to_string(begin));
    const Output reference = RunPath(Isa::kSse2, pairs, begin, end);
    for (Isa isa : {Isa::kAvx2, Isa::kAvx512}) {
      if (int(isa) > int(machine)) continue;
      SCOPED_TRACE(IsaName(isa));
      const Output out = RunPath(isa, pairs, begin, end);
      for (int64_t p = begin; p < end; ++p) {
        EXPECT_EQ(out.fx[p], reference.fx[p]);
        EXPECT_EQ(out.fy[p], reference.fy[p]);
        EXPECT_EQ(out.fs[p], reference.fs[p]);
        EXPECT_EQ(out.xi[p], reference.xi[p]);
      }
      for (int c = 0; c < 3; ++c) EXPECT_EQ(out.dissipated[c], reference.dissipated[c]);
      ++compared;
    }
  }
  if (machine == Isa::kSse2) GTEST_SKIP() << "this machine has only the SSE2 path";
  EXPECT_GT(compared, 0);
}

// The pairs above exercise the whole law: most touch, springs load, some slide at the
// Coulomb cap, some open, and every channel dissipates.
TEST(PairKernel, TheTestPairsExerciseTheWholeLaw) {
  const RandomPairs pairs(kPairBlock);
  const Output out = RunPath(Isa::kSse2, pairs, 0, kPairBlock);
  int touching = 0, at_cap = 0, opened = 0;
  for (int p = 0; p < kPairBlock; ++p) {
    const GrainKinematics& a = pairs.kin[pairs.i[p]];
    const GrainKinematics& b = pairs.kin[pairs.j[p]];
    const double dist = std::hypot(b.x - a.x, b.y - a.y);
    const double nx = (b.x - a.x) / dist, ny = (b.y - a.y) / dist;
    const double fn = -(out.fx[p] * nx + out.fy[p] * ny);  // the force on a is -F_n n + F_s t
    if (dist < a.radius + b.radius) {
      ++touching;
      at_cap += fn > 0.0 && std::abs(out.fs[p]) >= 0.46 * fn * (1.0 - 1e-12);
    } else {
      opened += pairs.xi[p] != 0.0 && out.xi[p] == 0.0 && out.fx[p] == 0.0;
    }
  }
  EXPECT_GT(touching, kPairBlock / 2);
  EXPECT_GT(opened, 5);
  EXPECT_GT(at_cap, 5);
  EXPECT_GT(out.dissipated[0], 0.0);
  EXPECT_GT(out.dissipated[2], 0.0);
}

}  // namespace
}  // namespace furrow
