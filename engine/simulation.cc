#include "engine/simulation.h"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <thread>
#include <unordered_map>
#include <utility>

#include "engine/dissipation_chunks.h"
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
  BuildNeighborListsAlone(model_, state_);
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
  BuildNeighborListsAlone(model_, state_);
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

// A core's L2 cache, bytes (1 MB when the system does not say).
size_t L2Bytes() {
  static const size_t bytes = [] {
    const long reported = sysconf(_SC_LEVEL2_CACHE_SIZE);
    return reported > 0 ? size_t(reported) : size_t(1) << 20;
  }();
  return bytes;
}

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

// The pair blocks' dissipation of a step (PairList::block_dissipation, three a block), block
// by block.
struct BlockDissipation {
  const double* d;
  StepDissipation operator()(int64_t b) const { return {d[3 * b], d[3 * b + 1], d[3 * b + 2]}; }
};

// A boundary list's dissipation of a step, entry by entry.
struct EntryDissipation {
  const BoundaryList* list;
  StepDissipation operator()(int64_t c) const { return list->dissipated[size_t(c)]; }
};

// A thread's part of a step's dissipation: the chunks (engine/dissipation_chunks.h) that
// lie wholly in its pair blocks and in the boundary entries of its grains, summed; `summed`
// says which they are (blocks, walls, plate).
void SumOwnChunks(State& state, int buffer, Range blocks, Range grains, Range (&summed)[3]) {
  const std::vector<double>& block_sums = state.pairs.block_dissipation[buffer];
  const int64_t all = int64_t(block_sums.size() / 3);
  summed[0] = WholeChunks(blocks, all, kBlockChunk);
  SumChunks(summed[0], all, kBlockChunk, BlockDissipation{block_sums.data()},
            state.pairs.chunk_dissipation.data());
  BoundaryList* lists[2] = {&state.walls, &state.plate_contacts};
  for (int l = 0; l < 2; ++l) {
    BoundaryList& list = *lists[l];
    const int64_t count = int64_t(list.dissipated.size());
    summed[l + 1] = WholeChunks(EntriesOf(list, grains), count, kWallChunk);
    SumChunks(summed[l + 1], count, kWallChunk, EntryDissipation{&list},
              list.chunk_dissipation.data());
  }
}

}  // namespace

// The stage times, kept by the master thread alone: each lap adds the time since the last
// one to a stage. A line of its own: the other threads read the locals of the master's
// Advance beside it.
struct alignas(64) Simulation::StageClock {
  using Clock = std::chrono::steady_clock;
  StageTimes& times;
  Clock::time_point mark = Clock::now();
  void Lap(Stage stage) {
    const auto now = Clock::now();
    times.seconds[int(stage)] += std::chrono::duration<double>(now - mark).count();
    mark = now;
  }
};

// Grains [begin, end) whose pairs are all done: their forces, the walls', the kick that
// ends the step, then as `end` says (the next drift's largest displacement squared, else 0).
// Forces that no one reads after the step stay in `window`, a stretch of grains at a time.
double Simulation::FinishGrains(Range grains, const PairForceSlots& slots, const Plate& plate,
                                StepEnd end, GrainForceWindow& window, StageClock* clock) {
  const auto lap = [clock](Stage stage) {
    if (clock) clock->Lap(stage);
  };
  double max_d2 = 0.0;
  // Forces the caller reads in one part, in Grains' own arrays; the others a window at a time.
  const int64_t stretch = end.forces ? grains.end - grains.begin : GrainForceWindow::kGrains;
  for (int64_t first = grains.begin; first < grains.end; first += stretch) {
    const Range part{first, std::min(grains.end, first + stretch)};
    const GrainForces forces = end.forces ? OwnForces(state_.grains) : window.At(first);
    GatherForces(model_, state_, part, slots, forces);
    lap(Stage::kGather);
    AddBoundaryForces(model_, state_, part, plate, forces, &window.boundaries);
    lap(Stage::kBoundaries);
    if (end.store) {
      Kick(model_, state_, part, forces);
      StoreKinematics(state_, part);
      if (end.drift) max_d2 = std::max(max_d2, KickDrift(model_, state_, part, forces));
    } else {
      max_d2 = std::max(max_d2, KickKickDrift(model_, state_, part, forces));
    }
    lap(Stage::kIntegrate);
  }
  return max_d2;
}

// Pair blocks `blocks` in groups of kGroupBlocks: after each group, the grains of `grains`
// (from its start) whose pairs are all done, those below the next block's first i, are
// finished (FinishGrains) while they are still in the cache. The pair list is sorted by i
// and j > i, so no later pair reads a finished grain. With `sync`, the first grain waits for
// the serial end of the step before.
// Returns where the finished grains end (at most grains.end) and the next drift's largest
// displacement squared.
Simulation::Finished Simulation::StepInGroups(Range blocks, Range grains, int buffer,
                                              const PairForceSlots& slots, const Plate& plate,
                                              StepEnd end, GrainForceWindow& window,
                                              StageClock* clock, const SweepSync& sync) {
  const int64_t all_blocks = PairBlockCount(state_);
  const int32_t* pair_i = state_.pairs.i.data();
  Finished done{grains.begin, 0.0};
  bool first = true;
  for (int64_t b = blocks.begin; b < blocks.end; b += kGroupBlocks) {
    const int64_t b_end = std::min(blocks.end, b + kGroupBlocks);
    ComputePairForces(model_, state_, buffer, {b, b_end}, slots);
    if (clock) clock->Lap(Stage::kPairForces);
    const int64_t ready =
        b_end < all_blocks ? std::min<int64_t>(grains.end, pair_i[b_end * kPairBlock]) : grains.end;
    if (ready <= done.end) continue;
    if (first && sync.await) sync.await();
    first = false;
    done.max_d2 =
        std::max(done.max_d2, FinishGrains({done.end, ready}, slots, plate, end, window, clock));
    done.end = ready;
  }
  return done;
}

void Simulation::Advance(int64_t steps) {
  using Clock = std::chrono::steady_clock;
  StageClock clock{times_};
  const auto lap = [&clock](Stage stage) { clock.Lap(stage); };

  // Several threads: one parallel region for all the steps, one barrier a step (a rebuild
  // adds one, a watchdog look two), after the drift: the rebuild decision needs every
  // grain's. Then each thread takes the pair blocks of its slice of the grains in groups and
  // finishes the grains whose pairs all lie there while it goes (StepInGroups). Its first
  // grains are also j of the blocks of the threads before it: it finishes them last, once
  // those threads have said that these blocks are done (no thread's pairs read another's
  // grains but these). The serial end of a step (the plate's reaction, the ledger, the clock)
  // waits for the next step's barrier, where every thread has finished the step. Every
  // grain's and every pair's arithmetic is its own, and sums run over fixed blocks: the same
  // numbers whatever the thread count and the cuts.
  const int threads = omp_get_max_threads();
  // The steps move the grains in State::kinematics, one line a grain (engine/state.h); they
  // start from Grains, which the caller may have changed.
  SyncKinematics(state_);
  // Asking the memory ahead pays once the grains' lines do not all fit in a core's L2: for
  // the pair blocks it cost the pair stage 0.4 ns a grain-step at 1e3 and 1e4 grains (their
  // lines in the L2 or L3), and saved 2.5 ns at a million (interleaved benches).
  state_.fetch_ahead = state_.kinematics.size() * sizeof(GrainKinematics) > L2Bytes();
  looked_.reset();
  const int64_t first_step = state_.step;
  // Each written by the master every step, on a line of its own (the other threads read the
  // locals around them).
  OwnLine<bool> unfinished;  // a step whose serial end is still to do (master only)
  // The barriers of every step and of a watchdog look (engine/spin_barrier.h); a rebuild's
  // is OpenMP's.
  SpinBarrier step_barrier;
  // The last step (of this Advance, from 0) whose serial end of the step before is done.
  OwnLine<std::atomic<int64_t>> serial_end_done{-1};
  // What each thread tells the others, a line of its own that it alone writes. A step reads
  // what the step before wrote, by the step's parity: a thread a step ahead writes the other.
  struct alignas(64) ThreadPost {
    // The last step whose pair blocks that reach the later threads' grains it has done.
    std::atomic<int64_t> crossing_done{-1};
    double max_d2[2] = {0.0, 0.0};   // m^2, its grains' largest drift into the step
    double seconds[2] = {0.0, 0.0};  // its work in the step before the step
    Range summed[2][3];              // the step before's dissipation chunks it summed
  };
  std::vector<ThreadPost> posts(static_cast<size_t>(threads));
  // The chunk sums sized to the lists (those of a restored or trimmed state may not be).
  SizeChunkSums(state_.pairs);
  for (BoundaryList* list : {&state_.walls, &state_.plate_contacts}) SizeChunkSums(*list);
  // The serial end of a step on several threads, with the chunks of its dissipation that
  // they summed (posted by the parity of the step after it).
  std::vector<Range> summed(3 * posts.size());
  const auto serial_end = [&](const Diagnostics* diagnosis) {
    const int parity = int((state_.step - first_step + 1) & 1);
    const size_t count = posts.size();
    for (size_t t = 0; t < count; ++t) {
      for (size_t l = 0; l < 3; ++l) summed[l * count + t] = posts[t].summed[parity][l];
    }
    FinishStep(diagnosis, {{summed.data(), count},
                           {summed.data() + count, count},
                           {summed.data() + 2 * count, count}});
  };
  const auto run_steps = [&] {
    const int me = omp_get_thread_num();
    const bool master = me == 0;
    // The team the runtime gave, which may be smaller than asked (OMP_THREAD_LIMIT): a
    // barrier that waits for threads that are not there would never return.
    const int team = omp_get_num_threads();
    const int64_t n = int64_t(state_.grains.size());
    // Each thread's own copy of the cut (engine/work_split.h), updated alike.
    WorkSplit grain_split = grain_split_;
    grain_split.Size(team);
    // Slices cut at whole cache lines of the grains' arrays: no line written by two threads.
    constexpr int64_t kLine = 64 / sizeof(double);
    Range slice = grain_split.Of(me, n, kLine);
    // Each thread moves its own copy of the plate (the same arithmetic, the same
    // numbers), so that no thread reads the plate while the master updates the shared one.
    Plate plate = state_.plate;
    ThreadPost& post = posts[size_t(me)];
    GrainForceWindow window;
    if (master) step_barrier.SetThreads(team);
#pragma omp barrier
    // A thread's work in a step runs from the barrier to the next step's, less its waits for
    // the others; a rebuild's or a watchdog look's barriers spoil that time, and so does the
    // region's start.
    auto mark = Clock::now();
    double waited = 0.0;  // s, of this step's time since the mark
    const auto await = [&](const std::atomic<int64_t>& value, int64_t at_least) {
      if (value.load(std::memory_order_acquire) >= at_least) return;
      const auto from = Clock::now();
      AwaitAtLeast(value, at_least);
      waited += std::chrono::duration<double>(Clock::now() - from).count();
    };
    std::vector<double> work(size_t(team), 0.0);  // every thread's, read from the posts
    bool work_timed = false;
    for (int64_t s = 0; s < steps; ++s) {
      const bool check = (first_step + s + 1) % kCheckInterval == 0;
      const int now = int(s & 1), next = int((s + 1) & 1);  // the posts' parities
      AdvancePlate(model_, plate);
      // Every later step's kick and drift the step before has done.
      if (s == 0) post.max_d2[now] = KickDrift(model_, state_, slice);
      post.seconds[now] = std::chrono::duration<double>(Clock::now() - mark).count() - waited;
      step_barrier.Wait();
      mark = Clock::now();
      waited = 0.0;
      if (instability_) break;  // the verdict of the look that ended the step before
      double max_d2 = 0.0;
      for (int t = 0; t < team; ++t) {
        max_d2 = std::max(max_d2, posts[size_t(t)].max_d2[now]);
        work[size_t(t)] = posts[size_t(t)].seconds[now];
      }
      if (work_timed) {
        grain_split.Update(work.data());
        slice = grain_split.Of(me, n, kLine);
      }
      const bool rebuild = NeedsRebuild(model_, plate, std::sqrt(max_d2));  // same everywhere
      if (master) {
        if (unfinished.value) serial_end(nullptr);  // the step before: every thread is done
        unfinished.value = false;
        serial_end_done.value.store(s, std::memory_order_release);
        state_.plate.pose = plate.pose;
        state_.plate.displacement = plate.displacement;
        lap(Stage::kIntegrate);
      }
      if (rebuild) {
        // The search reads Grains' positions: each thread stores its slice's.
        StoreKinematics(state_, slice);
        // After the serial end of the step before: it reads the lists' force buffers.
#pragma omp barrier
        BuildNeighborLists(model_, state_);
        plate.x_at_build = plate.pose.lower_x;
      }
      if (master) lap(Stage::kNeighbors);
      work_timed = !rebuild && !check;
      const bool last = s + 1 == steps;
      const StepEnd end{check || last, last, !last};
      // This thread's pair blocks: from the first whose pairs all have their i in its
      // slice to the next thread's first. Those that reach the later threads' grains (j beyond
      // the slice: the last few) come first, and it says so; they are what those threads wait
      // for before they finish their first grains (their head), which they do last. Then the
      // rest, in groups, finishing its grains whose pairs all lie in them (above the largest j
      // of the blocks before, and below the first i of the crossing ones) while it goes; then
      // its grains beyond those, whose pairs are all done now, and its head.
      const PairList& pairs = state_.pairs;
      const int64_t blocks = PairBlockCount(state_);
      const auto first_block = [&](int t) -> int64_t {
        if (t == 0) return 0;
        if (t >= team) return blocks;
        const int64_t first_pair = pairs.i_start[size_t(grain_split.Of(t, n, kLine).begin)];
        return (first_pair + kPairBlock - 1) / kPairBlock;
      };
      const int64_t b_begin = first_block(me), b_end = first_block(me + 1);
      // max_j_before[b + 1] is the largest j up to block b: the first block past the slice.
      const int64_t b_cross =
          std::upper_bound(pairs.max_j_before.begin() + (b_begin + 1),
                           pairs.max_j_before.begin() + (b_end + 1), int32_t(slice.end - 1)) -
          pairs.max_j_before.begin() - 1;
      const int64_t after_j = b_begin > 0 ? pairs.max_j_before[size_t(b_begin)] + 1 : 0;
      const int64_t own_i = std::lower_bound(pairs.i_start.begin(), pairs.i_start.end(),
                                             int32_t(b_begin * kPairBlock)) -
                            pairs.i_start.begin();
      const int64_t interior = std::clamp(std::max(after_j, own_i), slice.begin, slice.end);
      const int buffer = int((first_step + s + 1) & 1);
      StageClock* const stages = master ? &clock : nullptr;
      // The crossing blocks read the next thread's grain lines, which it wrote: asked for a
      // block ahead, they come from its core while the block before computes.
      ComputePairForces(model_, state_, buffer, {b_cross, b_end}, OwnSlots(state_), slice.end);
      post.crossing_done.store(s, std::memory_order_release);
      if (stages) stages->Lap(Stage::kPairForces);
      // The serial end of the step before reads the boundary lists and the drag's work,
      // which finishing a grain writes: the other threads wait for it before their first
      // grain (it is short, and they have a group of pairs to do first).
      const auto await_serial_end = [&] { await(serial_end_done.value, s); };
      SweepSync sync;
      if (!master) sync.await = await_serial_end;
      const Finished swept = StepInGroups({b_begin, b_cross}, {interior, slice.end}, buffer,
                                          OwnSlots(state_), plate, end, window, stages, sync);
      double next_max = swept.max_d2;
      const Range tail{swept.end, slice.end}, head{slice.begin, interior};
      if (!master && (tail.begin < tail.end || head.begin < head.end))
        await(serial_end_done.value, s);
      next_max =
          std::max(next_max, FinishGrains(tail, OwnSlots(state_), plate, end, window, stages));
      if (head.begin < head.end) {
        for (int t = 0; t < me; ++t) await(posts[size_t(t)].crossing_done, s);
        next_max =
            std::max(next_max, FinishGrains(head, OwnSlots(state_), plate, end, window, stages));
      }
      // Its part of the step's dissipation, while it is in this core's cache, once the serial
      // end of the step before has read the sums it writes over.
      if (!master) await(serial_end_done.value, s);
      SumOwnChunks(state_, buffer, {b_begin, b_end}, slice, post.summed[next]);
      if (end.drift) post.max_d2[next] = next_max;
      if (master) unfinished.value = true;
      if (!check) continue;
      // The watchdog reads the whole state: once every grain is finished, each thread takes
      // its share of the look's blocks; the master sums them and gives the verdict, which the
      // others read after the next step's barrier (all stop or all go on).
      if (master) look_parts_.resize(size_t(DiagnoseBlockCount(state_)));
      step_barrier.Wait();
      const Range own_pairs{std::min(b_begin * kPairBlock, int64_t(pairs.size())),
                            std::min(b_end * kPairBlock, int64_t(pairs.size()))};
      for (const Range share : DiagnoseBlocksOf(state_, slice, own_pairs)) {
        for (int64_t b = share.begin; b < share.end; ++b)
          DiagnoseBlock(model_, state_, b, look_parts_[size_t(b)]);
      }
      step_barrier.Wait();
      if (master) {
        const Diagnostics diagnosis = DiagnoseTotal(model_, state_, look_parts_);
        serial_end(&diagnosis);
        looked_ = Look{state_.step, diagnosis};
        unfinished.value = false;
        lap(Stage::kCheck);
      }
    }
    if (master && team > 1) grain_split_ = grain_split;
  };
  // One thread, outside any parallel region (in a team of one, every barrier is still a
  // futex wake-up, a system call: 1 to 2 us each on these machines), takes each step in
  // groups of pair blocks: after a group's pairs, the grains whose pairs are all done (those
  // below the next pair's i: the list is sorted by i, and j > i) gather, meet the walls, take
  // their kick and the next step's kick and drift, while their grains and pairs are still in
  // the cache; no later pair of the step reads them (its i and j are larger). One pass over
  // the state a step instead of five: at a million grains each pass waited on memory. Before
  // a watchdog look and at the Advance's end the grains store the step's end in Grains
  // first, which is what the look and the caller read (StepEnd). Each grain's arithmetic is
  // the same, in the same order: the same numbers.
  const auto run_in_groups = [&] {
    Plate plate = state_.plate;
    const int64_t n = int64_t(state_.grains.size());
    GrainForceWindow window;
    double max_d2 = 0.0;
    for (int64_t s = 0; s < steps; ++s) {
      const bool check = (first_step + s + 1) % kCheckInterval == 0;
      AdvancePlate(model_, plate);
      // Every later step's kick and drift the step before has done.
      if (s == 0) max_d2 = KickDrift(model_, state_);
      state_.plate.pose = plate.pose;
      state_.plate.displacement = plate.displacement;
      lap(Stage::kIntegrate);
      if (NeedsRebuild(model_, plate, std::sqrt(max_d2))) {
        StoreKinematics(state_);
        BuildNeighborListsAlone(model_, state_);
        plate.x_at_build = plate.pose.lower_x;
      }
      lap(Stage::kNeighbors);
      const bool last = s + 1 == steps;
      const StepEnd end{check || last, last, !last};
      const PairForceSlots slots = end.forces ? OwnSlots(state_) : RingSlots(state_);
      const Finished swept =
          StepInGroups({0, PairBlockCount(state_)}, {0, n}, int((first_step + s + 1) & 1), slots,
                       plate, end, window, &clock, SweepSync{});
      max_d2 =
          std::max(swept.max_d2, FinishGrains({swept.end, n}, slots, plate, end, window, &clock));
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
  if (unfinished.value) serial_end(nullptr);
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
// watchdog. Sums run in a fixed order (chunks of blocks, then of list entries, then grains;
// the threads' chunks summed by them: engine/dissipation_chunks.h), so the ledger is the
// same whatever the thread count.
void Simulation::FinishStep(const Diagnostics* diagnosis, const SummedChunks& summed) {
  SumPlateReaction(state_);
  EnergyLedger& e = state_.energy;
  // Work done on the grains by the plate this step: their force from it times its speed.
  e.plate_work += -state_.plate.fx * state_.plate.vx * model_.dt;
  StepDissipation ledger{e.normal_damping, e.tangential_damping, e.sliding};
  const std::vector<double>& block_sums = state_.pairs.block_dissipation[(state_.step + 1) & 1];
  AddInChunks(int64_t(block_sums.size() / 3), kBlockChunk, BlockDissipation{block_sums.data()},
              state_.pairs.chunk_dissipation.data(), summed.blocks, ledger);
  for (const BoundaryList* list : {&state_.walls, &state_.plate_contacts}) {
    const std::span<const Range> done = list == &state_.walls ? summed.walls : summed.plate;
    AddInChunks(int64_t(list->dissipated.size()), kWallChunk, EntryDissipation{list},
                list->chunk_dissipation.data(), done, ledger);
  }
  e.normal_damping = ledger.normal;
  e.tangential_damping = ledger.tangential;
  e.sliding = ledger.sliding;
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
  BuildNeighborListsAlone(model_, state_);
  SyncKinematics(state_);
}

void Simulation::RestoreState(State state) {
  looked_.reset();
  state_ = std::move(state);
  // The grains' lines follow from Grains (a checkpoint does not hold them).
  SyncKinematics(state_);
  IndexPairGroups(state_.pairs);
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
    if (dist >= g.radius[a] + g.radius[b]) continue;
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
