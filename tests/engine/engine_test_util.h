// Small scenes and helpers shared by the engine tests.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

#include "engine/bed.h"
#include "engine/forces.h"
#include "engine/model.h"
#include "engine/pipeline.h"
#include "engine/scene.h"
#include "engine/simulation.h"
#include "engine/snapshot.h"
#include "engine/state.h"

namespace furrow::testing {

struct Disk {
  double x = 0.0, y = 0.0, radius = 0.005;
  double vx = 0.0, vy = 0.0, omega = 0.0;
};

inline Snapshot MakeDisks(const std::vector<Disk>& disks) {
  Snapshot s;
  for (size_t k = 0; k < disks.size(); ++k) {
    s.id.push_back(uint32_t(k));
    s.x.push_back(disks[k].x);
    s.y.push_back(disks[k].y);
    s.radius.push_back(disks[k].radius);
    s.vx.push_back(disks[k].vx);
    s.vy.push_back(disks[k].vy);
    s.omega.push_back(disks[k].omega);
  }
  return s;
}

// The scene's model without gravity: collisions and contacts on their own.
inline Model Weightless(const Scene& scene) {
  Model model = CompileModel(scene);
  model.gravity = 0.0;
  return model;
}

// For RecordProperty: std::to_string prints 6 fixed decimals.
inline std::string Sci(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3e", value);
  return text;
}

inline double DiskMass(double density, double radius) {
  return density * std::numbers::pi * radius * radius;
}

// A small bed for the property tests: 0.2 m x 0.08 m, ~170 grains of the paper's kind,
// settled with the paper's time step (a second or so of wall time).
inline Scene SmallBedScene() {
  Scene scene;
  scene.container.width = 0.2;
  scene.container.height = 0.2;
  scene.bed.depth = 0.08;
  scene.time.dt = 6.2e-5;
  scene.plate.depth = 0.03;
  scene.plate.rear_gap = 0.04;
  scene.plate.height_above_surface = 0.03;
  scene.plate.travel = 0.02;
  scene.plate.relax_steps = 200;
  return scene;
}

// FNV-1a over the bytes of a few arrays: equal hashes mean bit-identical arrays.
class StateHash {
 public:
  template <typename T>
  void Add(const std::vector<T>& v) {
    const auto* p = reinterpret_cast<const unsigned char*>(v.data());
    for (size_t k = 0; k < v.size() * sizeof(T); ++k) {
      hash_ ^= p[k];
      hash_ *= 1099511628211ull;
    }
  }
  void Add(double value) { Add(std::vector<double>{value}); }
  uint64_t value() const { return hash_; }

 private:
  uint64_t hash_ = 14695981039346656037ull;
};

// Everything of the state that the next step reads or that a run reports.
inline uint64_t HashState(const State& s) {
  StateHash h;
  const Grains& g = s.grains;
  for (const auto* v : {&g.x, &g.y, &g.vx, &g.vy, &g.omega, &g.fx, &g.fy, &g.torque}) h.Add(*v);
  h.Add(g.id);
  h.Add(s.pairs.i);
  h.Add(s.pairs.j);
  h.Add(s.pairs.xi);
  h.Add(s.walls.xi);
  h.Add(s.plate_contacts.xi);
  h.Add(s.plate.pose.lower_x);
  h.Add(s.plate.fx);
  h.Add(s.plate.fy);
  h.Add(s.energy.plate_work);
  // The ledger: on several threads its dissipation is summed in chunks, some by the threads.
  h.Add(s.energy.normal_damping);
  h.Add(s.energy.tangential_damping);
  h.Add(s.energy.sliding);
  h.Add(s.energy.drag);
  h.Add(s.time);
  return h.value();
}

// The drag and lift after every plow step of a run, and the state it ends in.
struct PlowRecord {
  std::vector<double> drag, lift;  // N/m
  uint64_t final_hash = 0;
  RunOutcome outcome;
};

class PlowRecorder : public RunObserver {
 public:
  explicit PlowRecorder(PlowRecord* record) : record_(record) {}
  void Advanced(const PhaseTick& tick, const Simulation& sim) override {
    if (tick.phase != Phase::kPlow) return;
    record_->drag.push_back(sim.drag());
    record_->lift.push_back(sim.lift());
  }

 private:
  PlowRecord* record_;
};

// The run's own pipeline (engine/pipeline.h) on a given bed, with `plow_steps` steps of
// plow, observed after every step.
inline PlowRecord RunPlow(Model model, const PreparedBed& bed, int64_t plow_steps) {
  model.plan.plow_steps = plow_steps;
  model.plan.log_every = 1;
  Pipeline pipeline(model, [&bed](const Model&, const SettleProgress&) { return bed; });
  PlowRecord record;
  PlowRecorder recorder(&record);
  pipeline.Observe(&recorder);
  record.outcome = pipeline.Run();
  record.final_hash = HashState(pipeline.simulation().state());
  return record;
}

}  // namespace furrow::testing
