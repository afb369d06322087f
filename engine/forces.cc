#include "engine/forces.h"

#include <algorithm>
#include <cmath>

#if defined(__AVX2__)
#include <immintrin.h>
#endif

#include "engine/contact_law.h"
#include "engine/dissipation_chunks.h"
#include "engine/neighbor_list.h"
#include "engine/pair_kernel.h"

namespace furrow {

void PrepareForceBuffers(State& state) {
  const size_t blocks = (state.pairs.size() + kPairBlock - 1) / kPairBlock;
  for (auto& buffer : state.pairs.block_dissipation) buffer.assign(3 * blocks, 0.0);
  SizeChunkSums(state.pairs);
}

void SizeChunkSums(PairList& pairs) {
  const int64_t blocks = int64_t(pairs.block_dissipation[0].size() / 3);
  pairs.chunk_dissipation.resize(size_t(ChunkCount(blocks, kBlockChunk)));
}

void SizeChunkSums(BoundaryList& list) {
  list.chunk_dissipation.resize(size_t(ChunkCount(int64_t(list.dissipated.size()), kWallChunk)));
}

int64_t PairBlockCount(const State& state) {
  return int64_t((state.pairs.size() + kPairBlock - 1) / kPairBlock);
}

PairForceSlots OwnSlots(State& state) {
  return {state.pairs.fx.data(), state.pairs.fy.data(), state.pairs.fs.data(), -1};
}

void ComputePairForces(const Model& model, State& state, int buffer) {
  ComputePairForces(model, state, buffer, {0, PairBlockCount(state)}, OwnSlots(state));
}

void ComputePairForces(const Model& model, State& state, int buffer, Range blocks,
                       const PairForceSlots& slots, int64_t fetch_from) {
  PairList& pairs = state.pairs;
  double* dissipated = pairs.block_dissipation[buffer].data();
  const ContactLawParams law = MakeContactLaw(model.contact.kn, model.contact.ks, state.friction,
                                              model.contact.tangential_damping);
  const int64_t m = int64_t(pairs.size());
  const Isa isa = KernelIsa();
  const PairBlockArgs args{pairs.i.data(),
                           pairs.j.data(),
                           state.kinematics.data(),
                           pairs.damping.data(),
                           pairs.xi.data(),
                           nullptr,
                           nullptr,
                           nullptr,
                           nullptr};
  const int64_t all_blocks = PairBlockCount(state);
  const int64_t grains = int64_t(state.kinematics.size());
  for (int64_t block = blocks.begin; block < blocks.end; ++block) {
    const int64_t begin = block * kPairBlock, end = std::min(m, begin + kPairBlock);
    PairBlockArgs block_args = args;
    // The grains' lines the next block reads, from its first i to its largest j, asked of
    // the memory while this block computes: the lines of the j, up to a column of the bed
    // ahead of the i, the hardware did not fetch ahead (at a million grains the pair stage
    // 11.9 -> 9.4 ns a grain-step, all asked for at the block's start; asking two or three
    // blocks ahead was slower). How the kernel spreads the requests: engine/pair_kernel.cc.
    if (block + 1 < all_blocks &&
        (state.fetch_ahead || pairs.max_j_before[size_t(block + 2)] >= fetch_from)) {
      block_args.fetch_first = pairs.i[size_t(end)];
      block_args.fetch_last = std::min(int64_t(pairs.max_j_before[size_t(block + 2)]), grains - 1);
      block_args.list_size = m;
    }
    block_args.fx = slots.fx + (begin & slots.mask);
    block_args.fy = slots.fy + (begin & slots.mask);
    block_args.fs = slots.fs + (begin & slots.mask);
    block_args.dissipated = dissipated + 3 * block;
    PairBlock(isa, law, model.dt, begin, end, block_args);
  }
}

void SyncKinematics(State& state) {
  state.kinematics.resize(state.grains.size());
  SyncKinematics(state, {0, int64_t(state.grains.size())});
}

// With AVX2 four grains at a time: four loads of each array, a 4 x 4 transpose, two stores a
// grain (not eight); the same values either way.
void SyncKinematics(State& state, Range slice) {
  const Grains& g = state.grains;
  const double* __restrict x = g.x.data();
  const double* __restrict y = g.y.data();
  const double* __restrict vx = g.vx.data();
  const double* __restrict vy = g.vy.data();
  const double* __restrict w = g.omega.data();
  const double* __restrict r = g.radius.data();
  const double* __restrict im = g.inv_mass.data();
  const double* __restrict ii = g.inv_inertia.data();
  GrainKinematics* __restrict kin = state.kinematics.data();
  int64_t k = slice.begin;
  const int64_t end = slice.end;
#if defined(__AVX2__)
  for (; k + 4 <= end; k += 4) {
    const __m256d xy02 = _mm256_unpacklo_pd(_mm256_loadu_pd(x + k), _mm256_loadu_pd(y + k));
    const __m256d xy13 = _mm256_unpackhi_pd(_mm256_loadu_pd(x + k), _mm256_loadu_pd(y + k));
    const __m256d v02 = _mm256_unpacklo_pd(_mm256_loadu_pd(vx + k), _mm256_loadu_pd(vy + k));
    const __m256d v13 = _mm256_unpackhi_pd(_mm256_loadu_pd(vx + k), _mm256_loadu_pd(vy + k));
    const __m256d wr02 = _mm256_unpacklo_pd(_mm256_loadu_pd(w + k), _mm256_loadu_pd(r + k));
    const __m256d wr13 = _mm256_unpackhi_pd(_mm256_loadu_pd(w + k), _mm256_loadu_pd(r + k));
    const __m256d m02 = _mm256_unpacklo_pd(_mm256_loadu_pd(im + k), _mm256_loadu_pd(ii + k));
    const __m256d m13 = _mm256_unpackhi_pd(_mm256_loadu_pd(im + k), _mm256_loadu_pd(ii + k));
    // GrainKinematics is 64-byte aligned: x at 0, omega at 32.
    _mm256_store_pd(&kin[k].x, _mm256_permute2f128_pd(xy02, v02, 0x20));
    _mm256_store_pd(&kin[k + 1].x, _mm256_permute2f128_pd(xy13, v13, 0x20));
    _mm256_store_pd(&kin[k + 2].x, _mm256_permute2f128_pd(xy02, v02, 0x31));
    _mm256_store_pd(&kin[k + 3].x, _mm256_permute2f128_pd(xy13, v13, 0x31));
    _mm256_store_pd(&kin[k].omega, _mm256_permute2f128_pd(wr02, m02, 0x20));
    _mm256_store_pd(&kin[k + 1].omega, _mm256_permute2f128_pd(wr13, m13, 0x20));
    _mm256_store_pd(&kin[k + 2].omega, _mm256_permute2f128_pd(wr02, m02, 0x31));
    _mm256_store_pd(&kin[k + 3].omega, _mm256_permute2f128_pd(wr13, m13, 0x31));
  }
#endif
  for (; k < end; ++k) kin[k] = {x[k], y[k], vx[k], vy[k], w[k], r[k], im[k], ii[k]};
}

void StoreKinematics(State& state) { StoreKinematics(state, {0, int64_t(state.grains.size())}); }

void StoreKinematics(State& state, Range slice) {
  Grains& g = state.grains;
  const GrainKinematics* __restrict kin = state.kinematics.data();
  double* __restrict x = g.x.data();
  double* __restrict y = g.y.data();
  double* __restrict vx = g.vx.data();
  double* __restrict vy = g.vy.data();
  double* __restrict w = g.omega.data();
  for (int64_t k = slice.begin; k < slice.end; ++k) {
    x[k] = kin[k].x;
    y[k] = kin[k].y;
    vx[k] = kin[k].vx;
    vy[k] = kin[k].vy;
    w[k] = kin[k].omega;
  }
}

void GatherForces(const Model& model, State& state) {
  GatherForces(model, state, {0, int64_t(state.grains.size())}, OwnSlots(state),
               OwnForces(state.grains));
}

namespace {

// Gravity, the background drag and the torque arm on the pair sums already in the grains'
// forces (the torque holds the sum of F_s).
void FinishGrainForces(const Model& model, State& state, Range slice, const GrainForces& out) {
  const Grains& g = state.grains;
  double* __restrict fx = out.fx;
  double* __restrict fy = out.fy;
  double* __restrict torque = out.torque;
  const int64_t o = out.first;
  double* __restrict drag_dissipated = state.drag_dissipated.data();
  const GrainKinematics* __restrict kin = state.kinematics.data();
  const double* __restrict inv_mass = g.inv_mass.data();
  const double* __restrict radius = g.radius.data();
  const double gravity = model.gravity, gamma = state.background_damping, dt = model.dt;
  if (gamma == 0.0) {
#pragma omp simd
    for (int64_t k = slice.begin; k < slice.end; ++k) {
      const double mass = 1.0 / inv_mass[k];
      fy[k - o] = fy[k - o] - mass * gravity;
      // Both grains of a pair feel the same-signed torque r F_s (see ComputePairForces).
      torque[k - o] = radius[k] * torque[k - o];
    }
    return;
  }
#pragma omp simd
  for (int64_t k = slice.begin; k < slice.end; ++k) {
    const double mass = 1.0 / inv_mass[k];
    fx[k - o] = fx[k - o] - gamma * mass * kin[k].vx;
    fy[k - o] = fy[k - o] - mass * (gravity + gamma * kin[k].vy);
    torque[k - o] = radius[k] * torque[k - o];
  }
  // The drag's work on the velocities it acts on (the pour and the relaxation only).
  for (int64_t k = slice.begin; k < slice.end; ++k) {
    const double mass = 1.0 / inv_mass[k];
    const double vx = kin[k].vx, vy = kin[k].vy;
    drag_dissipated[k] = gamma * mass * (vx * vx + vy * vy) * dt;
  }
}

// Each grain of the slice sums its own pairs (no thread writes another's grains); the
// rest of its force comes after, in a loop that vectorises (the division for the mass
// kept this one from it: the gather stage 15 % faster apart). Adding the pairs in list
// order to their two grains instead gives the same sums but was 1.4x slower: the stores
// to a grain wait on each other.
void GatherPairForces(State& state, Range slice, const PairForceSlots& slots,
                      const GrainForces& out) {
  const PairList& pairs = state.pairs;
  const int32_t* i_start = pairs.i_start.data();
  const int32_t* j_start = pairs.j_start.data();
  const int32_t* j_pair = pairs.j_pair.data();
  const double* pfx = slots.fx;
  const double* pfy = slots.fy;
  const double* pfs = slots.fs;
  const int64_t mask = slots.mask;
  // On a bed beyond the caches, the constants the force finish reads next (1/m, r), asked
  // for kFetchAheadGrains ahead, a line every eight grains: at a million grains the gather
  // stage 3.9 -> 3.5 ns a grain-step. (The same for the gather's own lists, and for the
  // forces it writes, was slower or no faster.)
  const double* inv_mass = state.grains.inv_mass.data();
  const double* radius = state.grains.radius.data();
  const int64_t fetch_below =
      state.fetch_ahead ? int64_t(state.grains.size()) - kFetchAheadGrains : 0;
  for (int64_t k = slice.begin; k < slice.end; ++k) {
    FetchAhead(k, fetch_below, inv_mass, radius);
    // In pair order: the pairs k is j of have the smaller i, so they come first.
    double fx = 0.0, fy = 0.0, fs = 0.0;
    for (int32_t e = j_start[k]; e < j_start[k + 1]; ++e) {
      const int64_t p = j_pair[e] & mask;
      fx -= pfx[p];
      fy -= pfy[p];
      fs += pfs[p];
    }
    for (int64_t q = i_start[k]; q < i_start[k + 1]; ++q) {
      const int64_t p = q & mask;
      fx += pfx[p];
      fy += pfy[p];
      fs += pfs[p];
    }
    out.fx[k - out.first] = fx;
    out.fy[k - out.first] = fy;
    out.torque[k - out.first] = fs;
  }
}

}  // namespace

void GatherForces(const Model& model, State& state, Range slice, const PairForceSlots& slots,
                  const GrainForces& out) {
  GatherPairForces(state, slice, slots, out);
  FinishGrainForces(model, state, slice, out);
}

namespace {

// Contact c of a boundary list: grain k against a flat or curved boundary whose surface
// moves with velocity (bvx, bvy); n points from the grain's centre to the contact.
// Same law as a grain pair with the other body's radius and mass taken to infinity.
void BoundaryContact(const ContactLawParams& law, double dt, const GrainKinematics& q,
                     const GrainForces& out, int32_t k, double nx, double ny, double overlap,
                     double bvx, double bvy, BoundaryList& list, size_t c) {
  const double dvx = bvx - q.vx, dvy = bvy - q.vy;
  const double approach = -(dvx * nx + dvy * ny);
  const double slip = (-dvx * ny + dvy * nx) - q.omega * q.radius;
  const double damping = list.damping[c];
  const double before = list.xi[c];
  double s;
  const double fn = LinearContactForce(law, damping, overlap, approach, slip, dt, list.xi[c], s);
  list.fx[c] = -fn * nx - s * ny;
  list.fy[c] = -fn * ny + s * nx;
  out.fx[k - out.first] += list.fx[c];
  out.fy[k - out.first] += list.fy[c];
  out.torque[k - out.first] += q.radius * s;
  const StepDissipation d =
      ContactDissipation(law, damping, overlap, approach, slip, dt, before, list.xi[c], s);
  list.dissipated[c] = d;
}

}  // namespace

void AddBoundaryForces(const Model& model, State& state) {
  AddBoundaryForces(model, state, {0, int64_t(state.grains.size())}, state.plate,
                    OwnForces(state.grains));
  SumPlateReaction(state);
}

Range EntriesOf(const BoundaryList& list, Range grains) {
  const auto first = std::lower_bound(list.grain.begin(), list.grain.end(), grains.begin);
  const auto last = std::lower_bound(first, list.grain.end(), grains.end);
  return {first - list.grain.begin(), last - list.grain.begin()};
}

namespace {
// The entries of `grains` from `first`, the list's first entry of grains.begin and beyond.
Range EntriesFrom(const BoundaryList& list, int64_t first, Range grains) {
  int64_t end = first;
  while (end < int64_t(list.grain.size()) && list.grain[size_t(end)] < grains.end) ++end;
  return {first, end};
}
}  // namespace

void AddBoundaryForces(const Model& model, State& state, Range slice, const Plate& plate,
                       const GrainForces& out, BoundaryCursor* cursor) {
  const GrainKinematics* kin = state.kinematics.data();
  const ContactModel& contact = model.contact;
  const ContactLawParams wall_law =
      MakeContactLaw(contact.kn, contact.ks, state.friction, contact.tangential_damping);
  BoundaryList& walls = state.walls;
  BoundaryList& list = state.plate_contacts;
  const bool follows =
      cursor && cursor->next_grain == slice.begin && cursor->rebuilds == state.rebuilds;
  const Range wall_entries =
      follows ? EntriesFrom(walls, cursor->walls, slice) : EntriesOf(walls, slice);
  const Range plate_entries =
      follows ? EntriesFrom(list, cursor->plate, slice) : EntriesOf(list, slice);
  if (cursor) *cursor = {slice.end, state.rebuilds, wall_entries.end, plate_entries.end};
  for (size_t c = size_t(wall_entries.begin); c < size_t(wall_entries.end); ++c) {
    const int32_t k = walls.grain[c];
    const GrainKinematics& q = kin[k];
    double nx = 0.0, ny = 0.0, overlap = 0.0;
    switch (walls.wall[c]) {
      case kWallLeft:
        nx = -1.0;
        overlap = q.radius - q.x;
        break;
      case kWallRight:
        nx = 1.0;
        overlap = q.radius - (model.width - q.x);
        break;
      case kWallBottom:
        ny = -1.0;
        overlap = q.radius - q.y;
        break;
    }
    BoundaryContact(wall_law, model.dt, q, out, k, nx, ny, overlap, 0.0, 0.0, walls, c);
    walls.cx[c] = q.x + q.radius * nx;
    walls.cy[c] = q.y + q.radius * ny;
  }

  if (!plate.present) return;
  const ContactLawParams plate_law = MakeContactLaw(
      model.plate.kn, model.plate.ks, model.plate.friction, contact.tangential_damping);
  const PlatePose& pose = plate.pose;
  for (size_t c = size_t(plate_entries.begin); c < size_t(plate_entries.end); ++c) {
    const int32_t k = list.grain[c];
    const GrainKinematics& q = kin[k];
    double cx, cy;
    bool at_edge = false;
    const double dist = pose.DistanceToCentreLine(q.x, q.y, cx, cy, &at_edge);
    const double overlap = q.radius + pose.half_thickness - dist;
    list.cx[c] = cx;
    list.cy[c] = cy;
    list.at_edge[c] = at_edge;
    if (overlap <= 0.0) {
      // Apart: a stretched spring lets its energy go (ContactDissipation).
      list.dissipated[c] = {0.0, 0.0, 0.5 * plate_law.ks * list.xi[c] * list.xi[c]};
      list.xi[c] = list.fx[c] = list.fy[c] = 0.0;
      continue;
    }
    // The plate is a capsule: a grain facing its flat face is pushed along the face
    // normal, one at a rounded edge along the line from the edge's centre to its own.
    // (Both are the line from the closest point of the centre line; on the face its
    // direction is the face normal exactly, not to round-off.) So drag / lift is what the
    // contacts give: tan A from the faces, something else from the edges.
    double nx, ny;
    if (at_edge) {
      nx = (cx - q.x) / dist;
      ny = (cy - q.y) / dist;
    } else {
      const double face_nx = pose.normal_x(), face_ny = pose.normal_y();
      const double side = (q.x - cx) * face_nx + (q.y - cy) * face_ny >= 0.0 ? 1.0 : -1.0;
      nx = -side * face_nx;
      ny = -side * face_ny;
    }
    BoundaryContact(plate_law, model.dt, q, out, k, nx, ny, overlap, plate.vx, 0.0, list, c);
  }
}

// The plate's reaction: minus the sum of its contacts' forces on the grains, in list order.
void SumPlateReaction(State& state) {
  Plate& plate = state.plate;
  plate.fx = plate.fy = plate.edge_fx = plate.edge_fy = 0.0;
  const BoundaryList& list = state.plate_contacts;
  for (size_t c = 0; c < list.grain.size(); ++c) {
    plate.fx -= list.fx[c];
    plate.fy -= list.fy[c];
    if (list.at_edge[c]) {
      plate.edge_fx -= list.fx[c];
      plate.edge_fy -= list.fy[c];
    }
  }
}

}  // namespace furrow
