// The mutable simulation state: what each step changes. Hot per-grain data is a
// structure of arrays; contacts live in lists rebuilt by the neighbour search.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "engine/boundary.h"
#include "engine/contact_law.h"
#include "engine/plate_pose.h"

namespace furrow {

// Grains are indexed 0..n-1 in these arrays; `id` is stable across removals and
// re-orderings (ReorderGrains, engine/plate.h), and the contact lists follow the grains
// through both, so that a contact's history belongs to its two grains, not to their
// positions in the arrays.
struct Grains {
  std::vector<uint32_t> id;
  std::vector<double> x, y;          // m, centre
  std::vector<double> vx, vy;        // m/s
  std::vector<double> omega;         // rad/s, counter-clockwise
  std::vector<double> fx, fy;        // N, total force of the current step (gravity included)
  std::vector<double> torque;        // N m
  std::vector<double> radius;        // m
  std::vector<double> inv_mass;      // 1/kg
  std::vector<double> inv_inertia;   // 1/(kg m^2), disk: I = m r^2 / 2
  std::vector<double> x_ref, y_ref;  // m, positions when the plate started (displacement field)

  size_t size() const { return x.size(); }
  double Mass(size_t i) const { return 1.0 / inv_mass[i]; }
};

// A grain's motion and what moves it, packed in one 64-byte line: a pair costs two line
// reads instead of twelve scattered ones, and a grain's step one line. Inside
// Simulation::Advance these are the grains' positions and velocities (the integrator moves
// them here); Grains' own copies are brought up to date at each rebuild, each watchdog
// look and the end of the Advance (StoreKinematics, engine/forces.h).
struct alignas(64) GrainKinematics {
  double x, y, vx, vy, omega, radius, inv_mass, inv_inertia;
};

// Half neighbour list: each pair once, i < j by index, sorted by (i, j). The damping is
// computed when a pair enters the list (a square root the force pass need not redo) and kept
// with it, like xi, while it stays (a grain's mass is set once, with the grain); the sum
// of the radii the pair loop takes from the grains' lines, which it reads anyway (a stream
// of memory fewer). A rebuild carries xi and the damping over by a merge walk on (i, j);
// removing or reordering grains remaps i and j first (engine/plate.h), so both stay with
// their grains.
struct PairList {
  std::vector<int32_t> i, j;
  std::vector<double> damping;  // c_n = 2 beta sqrt(m* K_n), N s/m (m* reduced mass)
  std::vector<double> xi;       // m, tangential spring elongation along the tangent
  std::vector<double> fx, fy;   // N, force on i from j (this step)
  std::vector<double> fs;       // N, tangential force magnitude (signed) for torques
  // Per-grain gather lists: grain g is i of pairs [i_start[g], i_start[g+1]) (the list
  // is sorted by i) and j of pairs j_pair[j_start[g] .. j_start[g+1]), in pair order.
  std::vector<int32_t> i_start;
  std::vector<int32_t> j_start;
  std::vector<int32_t> j_pair;
  // The furthest a pair's force is needed ahead of it: max over pairs p = (i, j) of
  // i_start[j + 1] - p, the pairs up to the last one of j (engine/simulation.cc, the
  // one-thread step's ring of forces).
  int64_t force_span = 0;
  // The largest j of the pairs before block b (blocks of kPairBlock pairs), b = 0..blocks: a
  // thread's grains above it are j of no other thread's pair (engine/simulation.cc).
  std::vector<int32_t> max_j_before;
  // J, per block of the pair loop (engine/forces.h): normal, tangential, sliding; two
  // buffers, by the parity of the step that wrote them.
  std::vector<double> block_dissipation[2];
  // A step's block dissipation a chunk of blocks at a time (engine/dissipation_chunks.h).
  std::vector<StepDissipation> chunk_dissipation;

  size_t size() const { return i.size(); }
};

// Grains close to one of the container walls or to the plate.
struct BoundaryList {
  std::vector<int32_t> grain;
  std::vector<int32_t> wall;    // BoundaryId (engine/boundary.h): a wall, or kPlate
  std::vector<double> xi;       // m, tangential history
  std::vector<double> damping;  // N s/m, c_n = 2 beta sqrt(m K_n) of the grain against it
                                // (set with the list: SetBoundaryDamping)
  std::vector<double> fx, fy;   // N, force on the grain this step (0 when apart)
  std::vector<double> cx, cy;   // m, contact point this step
  std::vector<StepDissipation> dissipated;         // J, this step
  std::vector<StepDissipation> chunk_dissipation;  // J, this step, a chunk of entries at a time
  std::vector<uint8_t> at_edge;  // the plate list: the grain faces a rounded edge (1) or the
                                 // flat face (0) this step
};

struct Plate {
  bool present = false;
  PlatePose pose;
  double vx = 0.0;                      // m/s, imposed horizontal velocity
  double displacement = 0.0;            // m since it started moving
  double fx = 0.0, fy = 0.0;            // N, force of the grains on the plate (this step)
  double edge_fx = 0.0, edge_fy = 0.0;  // N, the part of it on the two rounded edges
  double x_at_build = 0.0;              // m, pose.lower_x when the plate list was built
};

// Where the energy went, J per m of cylinder, summed step by step since the simulation
// began (engine/diagnostics.h turns it and the state's energies into the budget).
struct EnergyLedger {
  double plate_work = 0.0;          // work done on the grains by the moving plate
  double normal_damping = 0.0;      // dissipated by the normal dashpots
  double tangential_damping = 0.0;  // by the tangential dashpots
  double sliding = 0.0;             // by Coulomb sliding (and springs let go at separation)
  double drag = 0.0;                // by the background drag (the pour and the relaxation)
  double dissipated() const { return normal_damping + tangential_damping + sliding + drag; }
};

// Grains binned in a uniform grid over x in [0, width], y in [y_min, y_max]; cells at
// least one cut-off wide so that every pair within the cut-off is in adjacent cells.
struct CellGrid {
  double y_min = 0.0, cell_w = 1.0, cell_h = 1.0;
  int nx = 1, ny = 1;
  std::vector<int32_t> start;          // nx*ny + 1
  std::vector<int32_t> grains;         // grain indices sorted by cell, by index within a cell
  std::vector<int32_t> cell_of, fill;  // the binning's own, kept (see ListBuild::j_fill)

  int CellX(double x) const { return std::clamp(int(x / cell_w), 0, nx - 1); }
  int CellY(double y) const { return std::clamp(int((y - y_min) / cell_h), 0, ny - 1); }
};

// The neighbour search's working data while the threads rebuild the lists together
// (engine/neighbor_list.cc): the grid, the old list's pairs and springs (i, j, xi), and
// each thread's piece of the new one (i, j, xi).
// One thread's pairs of a rebuild, in (i, j) order, each with its index in the old list (-1:
// new), where its spring and damping are. A line of its own: side by side, the threads' pieces
// shared the line of their vectors' ends, which every pair found moves (in the host's slow
// spells the two threads' search of a 1e4-grain bed took as long as one thread's).
struct alignas(64) ListPiece {
  std::vector<int32_t> i, j, origin;
  size_t size() const { return i.size(); }
};

struct ListBuild {
  CellGrid grid;
  PairList old;
  std::vector<ListPiece> pieces;
  std::vector<size_t> offsets;
  // The gather index's scratch (IndexPairsByJ), kept from rebuild to rebuild like the grid's:
  // a big bed's arrays of megabytes, made at every rebuild, each took its pages afresh from
  // the system (app/main.cc gives such arrays pages of their own).
  std::vector<int32_t> j_fill;
};

// Where the pair loop writes its forces and the gather reads them: PairList::fx, fy, fs
// (mask -1: every pair its own slot), or a ring whose slot p & mask a later pair reuses once
// both grains of p have gathered (engine/simulation.cc, Advance).
struct PairForceSlots {
  double* fx = nullptr;
  double* fy = nullptr;
  double* fs = nullptr;
  int64_t mask = -1;
};

// Where the force stages put the grains' forces and the kicks read them: Grains::fx, fy and
// torque (OwnForces), or a window of up to GrainForceWindow::kGrains grains, k at
// [k - first], that stays in the cache: for a step's grains whose forces neither a watchdog
// look nor the caller reads (Simulation::FinishGrains). At a million grains Grains' own arrays
// were 48 bytes a grain-step to memory and back.
struct GrainForces {
  double* fx = nullptr;
  double* fy = nullptr;
  double* torque = nullptr;
  int64_t first = 0;
};

inline GrainForces OwnForces(Grains& g) { return {g.fx.data(), g.fy.data(), g.torque.data(), 0}; }

// The window's storage, one a thread.
// Where a thread's last pass over the boundary lists ended (AddBoundaryForces): the next,
// if it starts at the grain after, starts there instead of searching the lists (at a
// million grains the two searches of every group's pass were 1.3 % of a step).
struct BoundaryCursor {
  int64_t next_grain = -1;       // the grain after the last pass's
  int64_t rebuilds = -1;         // State::rebuilds of the lists it points into
  int64_t walls = 0, plate = 0;  // the lists' first entries of next_grain and beyond
};

struct GrainForceWindow {
  static constexpr int64_t kGrains = 1024;  // 24 kB: in the L1 beside the grains' lines
  std::vector<double> fx = std::vector<double>(kGrains), fy = fx, torque = fx;
  BoundaryCursor boundaries;  // the grains' finish goes through the lists in order too
  GrainForces At(int64_t first) { return {fx.data(), fy.data(), torque.data(), first}; }
};

// The ring's storage: a power of two of slots.
struct PairForceRing {
  std::vector<double> fx, fy, fs;
};

struct State {
  Grains grains;
  std::vector<GrainKinematics> kinematics;  // the grains' motion inside an Advance
  PairList pairs;
  PairForceRing force_ring;
  BoundaryList walls;
  BoundaryList plate_contacts;
  alignas(64) Plate plate;
  alignas(64) double time = 0.0;   // s since the simulation began
  double plate_start_time = -1.0;  // s; < 0 until the plate moves
  int64_t step = 0;
  EnergyLedger energy;
  alignas(64) double friction = 0.0;  // grain-grain and grain-wall mu now (settling may lower it)
  double background_damping = 0.0;    // 1/s, drag -gamma m v on every grain (bed
                                      // preparation and relaxation only: see engine/bed.h)
  std::vector<double> x_build, y_build;  // positions when the lists were built
  std::vector<double> drag_dissipated;   // J, per grain this step (when there is a drag)
  int64_t rebuilds = 0;
  ListBuild list_build;
  // The grains' lines do not fit in a core's L2 (Simulation::Advance decides): the step's
  // loops ask the memory ahead for what they read next, which the hardware did not fetch
  // by itself (engine/forces.cc, engine/integrator.cc).
  bool fetch_ahead = false;
};

// How far ahead, in grains, the per-grain loops ask for their arrays when fetch_ahead.
inline constexpr int64_t kFetchAheadGrains = 512;

// In a loop over grains k of arrays a and b: below `below` (n - kFetchAheadGrains when
// fetch_ahead, else 0), asks for their lines kFetchAheadGrains on, once a line (8 doubles).
inline void FetchAhead(int64_t k, int64_t below, const double* a, const double* b) {
  if (k < below && k % 8 == 0) {
    __builtin_prefetch(a + k + kFetchAheadGrains);
    __builtin_prefetch(b + k + kFetchAheadGrains);
  }
}

// Bytes the state holds (its arrays' capacities): the memory of a run, nearly all of it.
size_t StateBytes(const State& state);

}  // namespace furrow
