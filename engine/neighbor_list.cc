#include "engine/neighbor_list.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "engine/contact_law.h"
#include "engine/forces.h"
#include "engine/pair_kernel.h"
#include "engine/parallel.h"

namespace furrow {

// Block by block, the maxima in registers: kept in the arrays, each pair's update waited on
// the last one's store (at a million grains the rebuild's index by i 13 -> 2.5 ms).
void IndexPairGroups(PairList& pairs) {
  const int64_t m = int64_t(pairs.size());
  const int32_t* i_start = pairs.i_start.data();
  const int32_t* j = pairs.j.data();
  int64_t span = 0;
  pairs.max_j_before.resize(size_t((m + kPairBlock - 1) / kPairBlock + 1));
  int32_t before = -1;
  pairs.max_j_before[0] = before;
  for (int64_t first = 0; first < m; first += kPairBlock) {
    const int64_t end = std::min(m, first + kPairBlock);
    for (int64_t p = first; p < end; ++p) {
      span = std::max(span, int64_t(i_start[j[p] + 1]) - p);
      before = std::max(before, j[p]);
    }
    pairs.max_j_before[size_t(first / kPairBlock + 1)] = before;
  }
  pairs.force_span = span;
}

bool NeedsRebuild(const Model& model, const Plate& plate, double max_d) {
  const double plate_d = std::abs(plate.pose.lower_x - plate.x_at_build);
  return 2.0 * max_d > model.skin || max_d + plate_d > model.skin;
}

namespace {

// A list's array sized for n entries, with an eighth more room when it must grow: a list
// grows by a few per cent between rebuilds, and std::vector's own growth (twice the old
// room) had left the pair arrays at up to twice the list after a dozen rebuilds of a
// million grains (443 -> 510 bytes a grain).
template <typename T>
void Size(std::vector<T>& v, size_t n) {
  if (n > v.capacity()) v.reserve(n + n / 8);
  v.resize(n);
}

std::unordered_map<uint64_t, double> HistoryByKey(const Grains& g, const BoundaryList& list) {
  std::unordered_map<uint64_t, double> history;
  for (size_t k = 0; k < list.grain.size(); ++k) {
    if (list.xi[k] != 0.0) {
      history[PairKey(g.id[list.grain[k]], BoundaryKeyId(list.wall[k]))] = list.xi[k];
    }
  }
  return history;
}

double Lookup(const std::unordered_map<uint64_t, double>& history, uint64_t key) {
  auto it = history.find(key);
  return it == history.end() ? 0.0 : it->second;
}

void BinGrains(const Model& model, const Grains& g, double cutoff, CellGrid& grid) {
  const size_t n = g.size();
  double y_lo = 0.0, y_hi = model.height;
  for (size_t k = 0; k < n; ++k) {
    y_lo = std::min(y_lo, g.y[k]);
    y_hi = std::max(y_hi, g.y[k]);
  }
  grid.y_min = y_lo;
  grid.nx = std::max(1, int(model.width / cutoff));
  grid.ny = std::max(1, int((y_hi - y_lo) / cutoff));
  // Bound the grid's size: a grain far outside the box (the watchdog stops such runs)
  // must not make the grid huge.
  grid.ny = std::min(grid.ny, 100000);
  grid.cell_w = model.width / grid.nx;
  grid.cell_h = std::max((y_hi - y_lo) / grid.ny, cutoff);
  grid.start.assign(size_t(grid.nx) * grid.ny + 1, 0);
  std::vector<int32_t>& cell_of = grid.cell_of;
  cell_of.resize(n);
  for (size_t k = 0; k < n; ++k) {
    cell_of[k] = grid.CellY(g.y[k]) * grid.nx + grid.CellX(g.x[k]);
    ++grid.start[cell_of[k] + 1];
  }
  for (size_t c = 1; c < grid.start.size(); ++c) grid.start[c] += grid.start[c - 1];
  grid.grains.resize(n);
  std::vector<int32_t>& fill = grid.fill;
  fill.assign(grid.start.begin(), grid.start.end() - 1);
  for (size_t k = 0; k < n; ++k) grid.grains[fill[cell_of[k]]++] = int32_t(k);
}

// The pairs whose i is a grain of `slice`, in (i, j) order, each with its place in the old
// list (sorted by (i, j); RemoveGrains and ReorderGrains keep its indices those of the grains
// now), found by a merge walk: there are its spring and its damping.
void FindPairs(const Model& model, const Grains& g, const CellGrid& grid, const PairList& old,
               Range slice, ListPiece& piece) {
  for (auto* v : {&piece.i, &piece.j, &piece.origin}) v->clear();
  size_t cursor =
      size_t(std::lower_bound(old.i.begin(), old.i.end(), int32_t(slice.begin)) - old.i.begin());
  // Room for the old list's pairs of the slice and an eighth more (see Size).
  const size_t old_end =
      size_t(std::lower_bound(old.i.begin(), old.i.end(), int32_t(slice.end)) - old.i.begin());
  const size_t room = old_end - cursor + (old_end - cursor) / 8 + 64;
  for (auto* v : {&piece.i, &piece.j, &piece.origin}) {
    if (v->capacity() < room) v->reserve(room);
  }
  std::vector<int32_t> candidates;
  for (int64_t k = slice.begin; k < slice.end; ++k) {
    const int32_t a = int32_t(k);
    const int cx = grid.CellX(g.x[a]), cy = grid.CellY(g.y[a]);
    const int y0 = std::max(cy - 1, 0), y1 = std::min(cy + 1, grid.ny - 1);
    const int x0 = std::max(cx - 1, 0), x1 = std::min(cx + 1, grid.nx - 1);
    // The cells of a row are consecutive in the grid: their grains are one range.
    int32_t first[3], last[3];
    size_t room = 0;
    for (int ny = y0; ny <= y1; ++ny) {
      first[ny - y0] = grid.start[ny * grid.nx + x0];
      last[ny - y0] = grid.start[ny * grid.nx + x1 + 1];
      room += size_t(last[ny - y0] - first[ny - y0]);
    }
    if (candidates.size() < room) candidates.resize(room);
    // Written always, kept when close: no branch for the processor to guess wrong.
    size_t count = 0;
    const double xa = g.x[a], ya = g.y[a], ra = g.radius[a];
    for (int row = 0; row <= y1 - y0; ++row) {
      for (int32_t s = first[row]; s < last[row]; ++s) {
        const int32_t b = grid.grains[s];
        const double reach = ra + g.radius[b] + model.skin;
        const double dx = g.x[b] - xa, dy = g.y[b] - ya;
        candidates[count] = b;
        count += size_t((b > a) & (dx * dx + dy * dy < reach * reach));
      }
    }
    // Pair order depends only on the grains' indices, not on how the grid was cut.
    std::sort(candidates.begin(), candidates.begin() + std::ptrdiff_t(count));
    for (size_t c = 0; c < count; ++c) {
      const int32_t b = candidates[c];
      while (cursor < old.size() &&
             (old.i[cursor] < a || (old.i[cursor] == a && old.j[cursor] < b))) {
        ++cursor;
      }
      const bool kept = cursor < old.size() && old.i[cursor] == a && old.j[cursor] == b;
      piece.i.push_back(a);
      piece.j.push_back(b);
      piece.origin.push_back(kept ? int32_t(cursor) : -1);
    }
  }
}

// Work-shared (see BuildNeighborLists): the threads search their own slices of the grains,
// then each copies its piece into place; the list is the same whatever the thread count.
void BuildPairs(const Model& model, State& state) {
  Grains& g = state.grains;
  ListBuild& build = state.list_build;
  const int64_t n = int64_t(g.size());
  const int thread = omp_get_thread_num();
  // Two pieces of serial work, one thread each when there are two.
#pragma omp sections
  {
#pragma omp section
    BinGrains(model, g, 2.0 * model.grains.max_radius + model.skin, build.grid);
#pragma omp section
    {
      // The old list, read while the new one is written in place: the two trade arrays, and
      // the new list is written over the one before the old (no copy: at a million grains
      // 43 MB at every rebuild).
      build.old.i.swap(state.pairs.i);
      build.old.j.swap(state.pairs.j);
      build.old.xi.swap(state.pairs.xi);
      build.old.damping.swap(state.pairs.damping);
      build.pieces.resize(size_t(omp_get_num_threads()));
    }
  }
  FindPairs(model, g, build.grid, build.old, ThreadSlice(n), build.pieces[thread]);
#pragma omp barrier
#pragma omp single
  {
    build.offsets.assign(build.pieces.size() + 1, 0);
    for (size_t t = 0; t < build.pieces.size(); ++t) {
      build.offsets[t + 1] = build.offsets[t] + build.pieces[t].size();
    }
    const size_t m = build.offsets.back();
    PairList& pairs = state.pairs;
    for (auto* v : {&pairs.i, &pairs.j}) Size(*v, m);
    for (auto* v : {&pairs.damping, &pairs.xi}) Size(*v, m);
    // Zeroed by the threads. Sized exactly, as they were, a growing list took three new
    // arrays (57 MB at a million grains) and their pages' first touches at most rebuilds:
    // this serial part 41 -> 11 ms a rebuild there.
    for (auto* v : {&pairs.fx, &pairs.fy, &pairs.fs}) Size(*v, m);
    state.x_build.resize(g.size());
    state.y_build.resize(g.size());
  }
  {
    const ListPiece& piece = build.pieces[thread];
    PairList& pairs = state.pairs;
    const size_t at = build.offsets[thread];
    std::copy(piece.i.begin(), piece.i.end(), pairs.i.begin() + at);
    std::copy(piece.j.begin(), piece.j.end(), pairs.j.begin() + at);
    // A kept pair keeps its spring and its damping; a new one has no spring, and its damping
    // is computed (two divisions, one more and a square root: at 1e5 grains 1.2 % of the run
    // when every pair did it at every rebuild).
    const PairList& old = build.old;
    for (size_t q = 0; q < piece.size(); ++q) {
      const int32_t from = piece.origin[q];
      pairs.xi[at + q] = from >= 0 ? old.xi[size_t(from)] : 0.0;
      pairs.damping[at + q] =
          from >= 0 ? old.damping[size_t(from)]
                    : NormalDamping(model.contact.beta,
                                    PairDampingMass(g.Mass(piece.i[q]), g.Mass(piece.j[q]),
                                                    model.contact.average_mass),
                                    model.contact.kn);
    }
  }
#pragma omp barrier
}

// The lists' indexes once the pairs are in place, in two independent parts (each serial).
// Where each grain's pairs as i begin (the list is sorted by i), then what the step needs of
// the blocks (IndexPairGroups).
void IndexPairsByI(State& state) {
  PairList& pairs = state.pairs;
  const int64_t n = int64_t(state.grains.size());
  pairs.i_start.assign(n + 1, 0);
  for (const int32_t i : pairs.i) ++pairs.i_start[i + 1];
  for (int64_t k = 1; k <= n; ++k) pairs.i_start[k] += pairs.i_start[k - 1];
  IndexPairGroups(pairs);
}

// Gather lists: for each grain the pairs it is j of, in pair order.
void IndexPairsByJ(State& state) {
  PairList& pairs = state.pairs;
  const size_t m = pairs.i.size();
  const int64_t n = int64_t(state.grains.size());
  pairs.j_start.assign(n + 1, 0);
  for (const int32_t j : pairs.j) ++pairs.j_start[j + 1];
  for (int64_t k = 1; k <= n; ++k) pairs.j_start[k] += pairs.j_start[k - 1];
  Size(pairs.j_pair, m);
  std::vector<int32_t>& fill = state.list_build.j_fill;
  fill.assign(pairs.j_start.begin(), pairs.j_start.end() - 1);
  for (size_t p = 0; p < m; ++p) pairs.j_pair[fill[pairs.j[p]]++] = int32_t(p);
}

// Every per-entry array the size of the list, the damping set.
void SizeEntries(const Model& model, const Grains& g, BoundaryList& list) {
  SetBoundaryDamping(model, g, list);
  for (auto* v : {&list.fx, &list.fy, &list.cx, &list.cy}) v->assign(list.grain.size(), 0.0);
  list.dissipated.assign(list.grain.size(), StepDissipation{});
  SizeChunkSums(list);
  list.at_edge.assign(list.grain.size(), 0);
}

void BuildWallList(const Model& model, State& state) {
  Grains& g = state.grains;
  const auto history = HistoryByKey(g, state.walls);
  BoundaryList& list = state.walls;
  list.grain.clear();
  list.wall.clear();
  list.xi.clear();
  auto add = [&](size_t k, BoundaryId wall) {
    list.grain.push_back(int32_t(k));
    list.wall.push_back(wall);
    list.xi.push_back(Lookup(history, PairKey(g.id[k], BoundaryKeyId(wall))));
  };
  for (size_t k = 0; k < g.size(); ++k) {
    const double reach = g.radius[k] + model.skin;
    if (g.x[k] < reach) add(k, kWallLeft);
    if (model.width - g.x[k] < reach) add(k, kWallRight);
    if (g.y[k] < reach) add(k, kWallBottom);
  }
  SizeEntries(model, g, list);
}

void BuildPlateList(const Model& model, State& state) {
  Grains& g = state.grains;
  const auto history = HistoryByKey(g, state.plate_contacts);
  BoundaryList& list = state.plate_contacts;
  list.grain.clear();
  list.wall.clear();
  list.xi.clear();
  SizeEntries(model, g, list);
  if (!state.plate.present) return;
  for (size_t k = 0; k < g.size(); ++k) {
    double cx, cy;
    const double d = state.plate.pose.DistanceToCentreLine(g.x[k], g.y[k], cx, cy);
    if (d < g.radius[k] + state.plate.pose.half_thickness + model.skin) {
      list.grain.push_back(int32_t(k));
      list.wall.push_back(kPlate);
      list.xi.push_back(Lookup(history, PairKey(g.id[k], BoundaryKeyId(kPlate))));
    }
  }
  SizeEntries(model, g, list);
}

}  // namespace

void BuildNeighborLists(const Model& model, State& state) {
  BuildPairs(model, state);
  // Each thread its share of the build positions and of the pairs' zeroed forces: one
  // thread's pass over every grain's or pair's had left each line of the others' in its
  // cache, and their next stores took it back (at 1e4 grains some 4,500 lines of pair forces
  // a rebuild, from the other core). The sections' barrier makes them seen.
  const Range slice = ThreadSlice(int64_t(state.grains.size()));
  std::copy(state.grains.x.begin() + slice.begin, state.grains.x.begin() + slice.end,
            state.x_build.begin() + slice.begin);
  std::copy(state.grains.y.begin() + slice.begin, state.grains.y.begin() + slice.end,
            state.y_build.begin() + slice.begin);
  const Range pair_slice = ThreadSlice(int64_t(state.pairs.size()));
  for (auto* v : {&state.pairs.fx, &state.pairs.fy, &state.pairs.fs}) {
    std::fill(v->begin() + pair_slice.begin, v->begin() + pair_slice.end, 0.0);
  }
  // The serial rest in four independent parts, shared out among the threads (as three, the
  // whole index one of them, two threads took 0.025 s of a ten-thousand-grain bench's 0.086 s
  // of rebuilds over them).
#pragma omp sections
  {
#pragma omp section
    IndexPairsByI(state);
#pragma omp section
    IndexPairsByJ(state);
#pragma omp section
    PrepareForceBuffers(state);
#pragma omp section
    {
      BuildWallList(model, state);
      BuildPlateList(model, state);
      state.plate.x_at_build = state.plate.pose.lower_x;
      ++state.rebuilds;
    }
  }
}

void SetBoundaryDamping(const Model& model, const Grains& g, BoundaryList& list) {
  list.damping.resize(list.grain.size());
  for (size_t c = 0; c < list.grain.size(); ++c) {
    const double kn = list.wall[c] == kPlate ? model.plate.kn : model.contact.kn;
    list.damping[c] =
        NormalDamping(model.contact.beta, 1.0 / g.inv_mass[size_t(list.grain[c])], kn);
  }
}

void BuildNeighborListsAlone(const Model& model, State& state) {
  if (!omp_in_parallel()) {
    BuildNeighborLists(model, state);
    return;
  }
  // A region of one thread inside the caller's: the build's constructs bind to it.
#pragma omp parallel num_threads(1)
  BuildNeighborLists(model, state);
}

}  // namespace furrow
