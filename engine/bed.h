// Bed preparation: random polydisperse grains dropped into the container and settled
// under gravity until their kinetic energy is small; and the measures of a bed.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "engine/model.h"
#include "engine/scene.h"
#include "engine/snapshot.h"

namespace furrow {

// Deterministic uniform numbers in [0, 1) from a 64-bit seed (SplitMix64): the same on
// every compiler and library, unlike std::uniform_real_distribution.
class Random {
 public:
  explicit Random(uint64_t seed) : state_(seed) {}
  uint64_t Next();
  double Uniform() { return double(Next() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }

 private:
  uint64_t state_;
};

// Number of grains that fill width x depth at the packing fraction, for radii uniform
// in [r(1-p), r(1+p)] (mean area pi r^2 (1 + p^2/3)). A double: validation must see a
// count too large for any integer before it is rounded.
double EstimatedGrainCount(const Scene& scene);

// Grains on a loose jittered lattice above the floor, not touching, at small random
// velocities; the first step of PrepareBed.
Snapshot LooseGrains(const Model& model);

// A contact's tangential spring elongation, keyed by its bodies' ids: two grain ids, or a
// grain's id and a wall's BoundaryKeyId (engine/neighbor_list.h). A bed keeps these so
// that a run starts from it with every stuck contact loaded as it was.
struct ContactHistory {
  uint32_t a = 0, b = 0;
  double xi = 0.0;  // m
};

struct PreparedBed {
  Snapshot grains;                      // settled grains (velocities of the last step)
  std::vector<ContactHistory> history;  // every loaded contact's spring (empty: unknown, a
                                        // bed read from a file; the run re-seats it)
  double packing_fraction = 0.0;        // in the bulk, see BulkPackingFraction
  double free_surface = 0.0;            // m
  double settle_time = 0.0;             // s of simulated time it took
  bool settled = false;                 // false: settle_time_max ran out first, or it went unstable
  std::string unstable;                 // the watchdog's message when settling went unstable
  std::string note;                     // how it was settled (for logs and summary.json)
  bool from_cache = false;              // read from a store of prepared beds, not settled now
};

// Called every few hundred steps with the fraction of the settling budget used and the
// kinetic energy per grain; returning false stops early (an interrupt).
using SettleProgress = std::function<bool(double fraction, double kinetic_per_grain)>;

// Pours and settles the grains with bed.settle_friction, then seats them under the run's
// friction (ReseatBed) and keeps every contact's history: a run starts from the bed as
// from a checkpoint, at rest under its own friction, with nothing to re-seat.
PreparedBed PrepareBed(const Model& model, const SettleProgress& progress = {});

class Simulation;

// Brings a bed to rest under the run's friction, with the pour's air-like drag, until
// its kinetic energy is below 1e-12 J a grain (or 1 s of simulated time); returns the
// simulated time it took. The end of PrepareBed; and the run's seat phase for a bed
// without contact history (one read from a file), whose stuck contacts all start
// unloaded and would otherwise slip and creep for a second (I ~ 1e-4 in the bulk).
double ReseatBed(Simulation& sim);

// Mean over 2 cm wide columns (away from the walls by 3 mean diameters) of the top of
// the highest grain in the column (max of y + r).
double FreeSurfaceHeight(const Snapshot& grains, double container_width, double mean_radius);

// Area fraction of the grains whose centres lie in the bulk window: 5 mean diameters
// away from the walls, the floor and the free surface. Counting whole disks by their
// centres is unbiased for a homogeneous packing (disks cut by the window's edge are
// as often counted whole as left out). NaN for a bed too small to have such a window.
double BulkPackingFraction(const Snapshot& grains, double container_width, double mean_radius,
                           double free_surface);

}  // namespace furrow
