#include "engine/simulation.h"

#include <omp.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <unordered_map>
#include <utility>

#include "engine/forces.h"
#include "engine/integrator.h"
#include "engine/lane_sum.h"
#include "engine/neighbor_list.h"
#include "engine/parallel.h"
#include "engine/plate.h"
#include "engine/spin_barrier.h"

namespace furrow {

const char* StageName(Stage stage) {
  switch (stage) {
    case Stage::kIntegrate:
      return "integrate";
    case Stage::kNeighbors:
      return "neighbours";
    case Stage::kPairForces:
      return "pair forces";
    case Stage::kGather:
      return "gather";
    case Stage::kBoundaries:
      return "walls+plate";
    case Stage::kCheck:
      return "check";
    case Stage::kCount:
      break;
  }
  return "?";
}

Simulation::Simulation(const Model& model, const Snapshot& bed,
                       const std::vector<ContactHistory>& history)
    : model_(model), watchdog_(model_) {
  Grains& g = state_.grains;
  const size_t n = bed.x.size();
  auto or_zero = [n](const std::vector<double>& v) {
    return v.size() == n ? v : std::vector<double>(n, 0.0);
  };
  g.x = bed.x;
  g.y = bed.y;
  g.radius = bed.radius;
  g.vx = or_zero(bed.vx);
  g.vy = or_zero(bed.vy);
  g.omega = or_zero(bed.omega);
  g.id.resize(n);
  g.inv_mass.resize(n);
  g.inv_inertia.resize(n);
  for (size_t k = 0; k < n; ++k) {
    g.id[k] = bed.id.size() == n ? bed.id[k] : uint32_t(k);
    // Disks stand for cylinders 1 m long: m = rho pi r^2 (1 m), I = m r^2 / 2.
    const double mass = model_.grains.density * M_PI * g.radius[k] * g.radius[k];
    g.inv_mass[k] = 1.0 / mass;
    g.inv_inertia[k] = 2.0 / (mass * g.radius[k] * g.radius[k]);
  }
  g.fx.assign(n, 0.0);
  g.fy.assign(n, 0.0);
  g.torque.assign(n, 0.0);
  g.x_ref = g.x;
  g.y_ref = g.y;
  state_.drag_dissipated.assign(n, 0.0);
  state_.friction = model_.contact.friction;
  BuildNeighborLists(model_, state_);
  RestoreHistory(history);
  Rebuild();
}

// The springs by their bodies' ids onto the lists just built (a contact the lists do not
// hold is one beyond the skin: not touching, so no spring).
void Simulation::RestoreHistory(const std::vector<ContactHistory>& history) {
  if (history.empty()) return;
  std::unordered_map<uint64_t, double> xi;
  xi.reserve(history.size());
  for (const ContactHistory& h : history) xi[PairKey(h.a, h.b)] = h.xi;
  const Grains& g = state_.grains;
  auto find = [&](uint64_t key) {
    const auto it = xi.find(key);
    return it == xi.end() ? 0.0 : it->second;
  };
  PairList& pairs = state_.pairs;
  for (size_t p = 0; p < pairs.size(); ++p) {
    pairs.xi[p] = find(PairKey(g.id[pairs.i[p]], g.id[pairs.j[p]]));
  }
  BoundaryList& walls = state_.walls;
  for (size_t c = 0; c < walls.grain.size(); ++c) {
    walls.xi[c] = find(PairKey(g.id[walls.grain[c]], BoundaryKeyId(walls.wall[c])));
  }
}

std::vector<ContactHistory> Simulation::ContactHistories() const {
  std::vector<ContactHistory> out;
  const Grains& g = state_.grains;
  const PairList& pairs = state_.pairs;
  for (size_t p = 0; p < pairs.size(); ++p) {
    if (pairs.xi[p] != 0.0) out.push_back({g.id[pairs.i[p]], g.id[pairs.j[p]], pairs.xi[p]});
  }
  const BoundaryList& walls = state_.walls;
  for (size_t c = 0; c < walls.grain.size(); ++c) {
    if (walls.xi[c] != 0.0) {
      out.push_back({g.id[walls.grain[c]], BoundaryKeyId(walls.wall[c]), walls.xi[c]});
    }
  }
  return out;
}

// Lists, then the forces of the current positions (the next half kick uses them), then
// the watchdog's energy reference: after construction and after grains are removed.
// The force pass only looks: the tangential springs keep the elongation they had, so that
// the next step advances them once, as every step does.
void Simulation::Rebuild() {
  looked_.reset();
  BuildNeighborLists(model_, state_);
  SyncKinematics(state_);
  const std::vector<double> pair_xi = state_.pairs.xi, wall_xi = state_.walls.xi,
                            plate_xi = state_.plate_contacts.xi;
  ComputePairForces(model_, state_);
  GatherForces(model_, state_);
  AddBoundaryForces(model_, state_);
  state_.pairs.xi = pair_xi;
  state_.walls.xi = wall_xi;
  state_.plate_contacts.xi = plate_xi;
  watchdog_.Arm(state_, Diagnose());
}

Diagnostics Simulation::Diagnose() const {
  if (looked_ && looked_->step == state_.step) return looked_->diagnosis;
  return furrow::Diagnose(model_, state_);
}

void Simulation::Step() { Advance(1); }

namespace {

// Pair blocks a group of the one-thread step takes (Simulation::Advance): 2,048 pairs, some
// 500 grains, a quarter of a megabyte of their state.
constexpr int64_t kGroupBlocks = 8;

// Where a grouped step writes its pair forces: a ring just long enough that no slot is
// reused before both grains of its pair have gathered. A pair's force is last read when its
// j gathers, at the latest one group after the pairs up to j's last one
// (PairList::force_span). The pairs' own slots when the ring would be no shorter: a small
// bed, or one whose grains are not in spatial order. At a million grains the pairs' own
// forces were 24 bytes a pair written to memory and read back (pair stage 13.2 -> 12.2 ns a
// grain-step with the ring).
PairForceSlots RingSlots(State& state) {
  const uint64_t need = uint64_t(state.pairs.force_span + (kGroupBlocks + 1) * kPairBlock);
  const size_t slots = std::bit_ceil(need);
  if (slots >= state.pairs.size()) return OwnSlots(state);
  PairForceRing& ring = state.force_ring;
  if (ring.fx.size() < slots) {
    for (auto* v : {&ring.fx, &ring.fy, &ring.fs}) v->assign(slots, 0.0);
  }
  return {ring.fx.data(), ring.fy.data(), ring.fs.data(), int64_t(slots) - 1};
}

}  // namespace

void Simulation::Advance(int64_t steps) {
  using Clock = std::chrono::steady_clock;
  auto mark = Clock::now();
  // The stage clock is kept by the master thread alone.
  auto lap = [&](Stage stage) {
    const auto now = Clock::now();
    times_.seconds[int(stage)] += std::chrono::duration<double>(now - mark).count();
    mark = now;
  };

  // One parallel region for all the steps, two barriers a step (a rebuild adds one, a
  // watchdog check two): each thread keeps one slice of the grains for drift, gather,
  // boundaries and kick, so those need no barrier between them; the pair loop is shared
  // by pairs. The serial end of a step (the plate's reaction, the clock) waits for the
  // next step's first barrier, where every thread has finished the step. The same slices
  // and sums whatever the thread count, so the same numbers.
  const int threads = omp_get_max_threads();
  thread_max_.assign(size_t(threads), 0.0);
  grain_seconds_.assign(size_t(threads), 0.0);
  pair_seconds_.assign(size_t(threads), 0.0);
  looked_.reset();
  const int64_t first_step = state_.step;
  bool unfinished = false;  // a step whose serial end is still to do (master only)
  // The two barriers every step meets (engine/spin_barrier.h); the rarer ones, around a
  // rebuild and a watchdog look, are OpenMP's.
  SpinBarrier step_barrier;
  // The steps, on the team (or alone); the barriers and the pair loop's `omp for` bind to
  // the region they run in.
  const auto run_steps = [&] {
    const int me = omp_get_thread_num();
    const bool master = me == 0;
    // The team the runtime gave, which may be smaller than asked (OMP_THREAD_LIMIT): a
    // barrier that waits for threads that are not there would never return.
    const int team = omp_get_num_threads();
    const bool timed = team > 1;
    const int64_t n = int64_t(state_.grains.size());
    // Each thread's own copies of the cuts (engine/work_split.h), updated alike.
    WorkSplit grain_split = grain_split_, pair_split = pair_split_;
    grain_split.Size(team);
    pair_split.Size(team);
    // Slices cut at whole cache lines of the grains' arrays: no line written by two threads.
    constexpr int64_t kLine = 64 / sizeof(double);
    Range slice = grain_split.Of(me, n, kLine);
    // Each thread moves its own copy of the plate (the same arithmetic, the same
    // numbers), so that no thread reads the plate while the master updates the shared one.
    Plate plate = state_.plate;
    if (master) step_barrier.SetThreads(team);
#pragma omp barrier
    // The per-grain stages run from the pair barrier to the next step's first barrier; a
    // watchdog look, with its barriers, spoils that time, and so does the region's start.
    auto mark = Clock::now();
    bool slice_timed = false;
    for (int64_t s = 0; s < steps; ++s) {
      const bool check = (first_step + s + 1) % kCheckInterval == 0;
      AdvancePlate(model_, plate);
      thread_max_[me] = KickDrift(model_, state_, slice);
      if (timed) grain_seconds_[me] = std::chrono::duration<double>(Clock::now() - mark).count();
      step_barrier.Wait();
      if (timed) mark = Clock::now();
      if (slice_timed) {
        grain_split.Update(grain_seconds_.data());
        slice = grain_split.Of(me, n, kLine);
      }
      const double max_d2 = *std::max_element(thread_max_.begin(), thread_max_.end());
      const bool rebuild = NeedsRebuild(model_, plate, std::sqrt(max_d2));  // same everywhere
      if (master) {
        if (unfinished) FinishStep();  // the step before, now that every thread is done
        unfinished = false;
        state_.plate.pose = plate.pose;
        state_.plate.displacement = plate.displacement;
        lap(Stage::kIntegrate);
      }
      if (rebuild) {
        // After the serial end of the step before: it reads the lists' force buffers.
#pragma omp barrier
        BuildNeighborLists(model_, state_);
        plate.x_at_build = plate.pose.lower_x;
      }
      if (master) lap(Stage::kNeighbors);
      // Shared by pairs, then a barrier: the gather reads every thread's pairs. The
      // dissipation goes to the buffer of this step's parity: the serial end of the step
      // before reads the other one meanwhile.
      ComputePairForces(model_, state_, int((first_step + s + 1) & 1),
                        pair_split.Of(me, PairBlockCount(state_)), OwnSlots(state_));
      if (timed) pair_seconds_[me] = std::chrono::duration<double>(Clock::now() - mark).count();
      step_barrier.Wait();
      if (timed) mark = Clock::now();
      // A rebuild's own barriers spoil the pair loop's time.
      if (timed && !rebuild) pair_split.Update(pair_seconds_.data());
      slice_timed = timed && !check;
      if (master) lap(Stage::kPairForces);
      GatherForces(model_, state_, slice);
      if (master) lap(Stage::kGather);
      AddBoundaryForces(model_, state_, slice, plate);
      if (master) lap(Stage::kBoundaries);
      Kick(model_, state_, slice);
      if (master) unfinished = true;
      if (!check) continue;
      // The watchdog reads the whole state: every thread takes part in the look
      // (Diagnose starts by waiting for them all), then waits for its verdict, and all
      // stop or all go on.
      if (master) lap(Stage::kIntegrate);
      const Diagnostics diagnosis = furrow::Diagnose(model_, state_);
      if (master) {
        FinishStep(&diagnosis);
        looked_ = Look{state_.step, diagnosis};
        unfinished = false;
        lap(Stage::kCheck);
      }
#pragma omp barrier
      if (instability_) break;
    }
    if (master && timed) {
      grain_split_ = grain_split;
      pair_split_ = pair_split;
    }
  };
  // One thread, outside any parallel region (in a team of one, every barrier is still a
  // futex wake-up, a system call: 1 to 2 us each on these machines), takes each step in
  // groups of pair blocks: after a group's pairs, the grains whose pairs are all done (those
  // below the next pair's i: the list is sorted by i, and j > i) gather, meet the walls, take
  // their kick and the next step's kick and drift, while their grains and pairs are still in
  // the cache; no later pair of the step reads them (its i and j are larger). One pass over
  // the state a step instead of five: at a million grains each pass waited on memory. The
  // next drift waits for the step's end when something reads the state between the two (the
  // watchdog's look, the end of the Advance). Each grain's arithmetic is the same, in the
  // same order: the same numbers.
  const auto run_in_groups = [&] {
    Plate plate = state_.plate;
    const int64_t n = int64_t(state_.grains.size());
    bool drifted = false;  // the step's kick and drift done by the step before
    double max_d2 = 0.0;
    for (int64_t s = 0; s < steps; ++s) {
      const bool check = (first_step + s + 1) % kCheckInterval == 0;
      AdvancePlate(model_, plate);
      if (!drifted) max_d2 = KickDrift(model_, state_);
      state_.plate.pose = plate.pose;
      state_.plate.displacement = plate.displacement;
      lap(Stage::kIntegrate);
      if (NeedsRebuild(model_, plate, std::sqrt(max_d2))) {
        BuildNeighborLists(model_, state_);
        plate.x_at_build = plate.pose.lower_x;
      }
      lap(Stage::kNeighbors);
      drifted = !check && s + 1 < steps;
      max_d2 = 0.0;
      const int buffer = int((first_step + s + 1) & 1);
      const int64_t blocks = PairBlockCount(state_);
      const int32_t* pair_i = state_.pairs.i.data();
      const PairForceSlots slots = drifted ? RingSlots(state_) : OwnSlots(state_);
      int64_t done = 0;  // grains [0, done) have their forces and kicks
      for (int64_t b = 0; done < n; b += kGroupBlocks) {
        const int64_t b_end = std::min(blocks, b + kGroupBlocks);
        if (b < b_end) ComputePairForces(model_, state_, buffer, {b, b_end}, slots);
        lap(Stage::kPairForces);
        const Range ready{done, b_end < blocks ? pair_i[b_end * kPairBlock] : n};
        GatherForces(model_, state_, ready, slots);
        lap(Stage::kGather);
        AddBoundaryForces(model_, state_, ready, plate);
        lap(Stage::kBoundaries);
        Kick(model_, state_, ready);
        if (drifted) max_d2 = std::max(max_d2, KickDrift(model_, state_, ready));
        lap(Stage::kIntegrate);
        done = ready.end;
      }
      if (!check) {
        FinishStep();
        continue;
      }
      const Diagnostics diagnosis = furrow::Diagnose(model_, state_);
      FinishStep(&diagnosis);
      looked_ = Look{state_.step, diagnosis};
      lap(Stage::kCheck);
      if (instability_) break;
    }
  };
  if (threads > 1) {
#pragma omp parallel
    run_steps();
  } else {
    run_in_groups();
  }
  if (unfinished) FinishStep();
  lap(Stage::kIntegrate);
  // The watchdog also looks at the last step, whatever step that is, so that no phase
  // and no run ends between two of its looks (it only reads the state: no number changes).
  if (!instability_ && state_.step > first_step && state_.step % kCheckInterval != 0) {
    const Diagnostics diagnosis = furrow::Diagnose(model_, state_);
    instability_ = watchdog_.Check(state_, diagnosis);
    looked_ = Look{state_.step, diagnosis};
    lap(Stage::kCheck);
  }
}

// The serial end of a step: the plate's reaction, the energy ledger, the clock, the
// watchdog. Sums run in a fixed order (blocks, then list entries, then grains), so the
// ledger is the same whatever the thread count.
void Simulation::FinishStep(const Diagnostics* diagnosis) {
  SumPlateReaction(state_);
  EnergyLedger& e = state_.energy;
  // Work done on the grains by the plate this step: their force from it times its speed.
  e.plate_work += -state_.plate.fx * state_.plate.vx * model_.dt;
  const std::vector<double>& blocks = state_.pairs.block_dissipation[(state_.step + 1) & 1];
  for (size_t b = 0; b < blocks.size(); b += 3) {
    e.normal_damping += blocks[b];
    e.tangential_damping += blocks[b + 1];
    e.sliding += blocks[b + 2];
  }
  for (const BoundaryList* list : {&state_.walls, &state_.plate_contacts}) {
    for (const StepDissipation& d : list->dissipated) {
      e.normal_damping += d.normal;
      e.tangential_damping += d.tangential;
      e.sliding += d.sliding;
    }
  }
  if (state_.background_damping > 0.0)
    e.drag += LaneSum(state_.drag_dissipated.data(), state_.drag_dissipated.size());
  state_.time += model_.dt;
  ++state_.step;
  ++times_.steps;
  if (state_.step % kCheckInterval == 0 && !instability_) {
    instability_ = watchdog_.Check(state_, diagnosis ? *diagnosis : Diagnose());
  }
}

int Simulation::InsertPlate(double free_surface) {
  free_surface_ = free_surface;
  state_.plate = Plate{};
  state_.plate.present = true;
  state_.plate.pose = PlacePlate(model_.plate.shape, free_surface);
  state_.plate.x_at_build = state_.plate.pose.lower_x;
  const std::vector<bool> under = GrainsUnderPlate(state_.grains, state_.plate.pose);
  int removed = 0;
  for (bool u : under) removed += u;
  RemoveGrains(state_, under);
  Rebuild();
  return removed;
}

void Simulation::StartPlate() {
  looked_.reset();
  state_.plate.vx = model_.plate.speed;
  state_.plate.displacement = 0.0;
  state_.plate_start_time = state_.time;
  state_.grains.x_ref = state_.grains.x;
  state_.grains.y_ref = state_.grains.y;
}

void Simulation::Reorder(const std::vector<int32_t>& order) {
  looked_.reset();
  ReorderGrains(state_, order);
  BuildNeighborLists(model_, state_);
  SyncKinematics(state_);
}

void Simulation::RestoreState(State state) {
  looked_.reset();
  state_ = std::move(state);
  instability_.reset();
  watchdog_.Arm(state_, Diagnose());
}

double Simulation::plate_time() const {
  return state_.plate_start_time < 0.0 ? -1.0 : state_.time - state_.plate_start_time;
}

Snapshot Simulation::TakeSnapshot(bool with_contacts) const {
  const Grains& g = state_.grains;
  Snapshot s;
  s.time = plate_time();
  s.plate_displacement = state_.plate.displacement;
  s.drag = drag();
  s.lift = lift();
  s.has_plate = state_.plate.present;
  if (s.has_plate) s.plate = state_.plate.pose;
  s.free_surface = free_surface_;
  s.container_width = model_.width;
  s.container_height = model_.height;
  s.grain_density = model_.grains.density;
  s.id = g.id;
  s.x = g.x;
  s.y = g.y;
  s.vx = g.vx;
  s.vy = g.vy;
  s.omega = g.omega;
  s.radius = g.radius;
  s.mass.resize(g.size());
  s.dx.resize(g.size());
  s.dy.resize(g.size());
  for (size_t k = 0; k < g.size(); ++k) {
    s.mass[k] = g.Mass(k);
    s.dx[k] = g.x[k] - g.x_ref[k];
    s.dy[k] = g.y[k] - g.y_ref[k];
  }
  if (!with_contacts) return s;
  const PairList& pairs = state_.pairs;
  for (size_t p = 0; p < pairs.size(); ++p) {
    const int32_t a = pairs.i[p], b = pairs.j[p];
    const double dx = g.x[b] - g.x[a], dy = g.y[b] - g.y[a];
    const double dist = std::sqrt(dx * dx + dy * dy);
    if (dist >= pairs.radius_sum[p]) continue;
    const double ra = g.radius[a] / dist;
    s.contacts.push_back({a, b, pairs.fx[p], pairs.fy[p], g.x[a] + ra * dx, g.y[a] + ra * dy});
  }
  for (const BoundaryList* list : {&state_.walls, &state_.plate_contacts}) {
    for (size_t c = 0; c < list->grain.size(); ++c) {
      if (list->fx[c] == 0.0 && list->fy[c] == 0.0) continue;
      s.contacts.push_back(
          {list->grain[c], list->wall[c], list->fx[c], list->fy[c], list->cx[c], list->cy[c]});
    }
  }
  return s;
}

}  // namespace furrow
