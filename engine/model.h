// The compiled scene (MuJoCo's mjModel): every number a run needs, derived once from the
// validated Scene, in SI units, with every choice an enum or a bit mask and the plate's
// geometry from the one placement function. Everything downstream of the scene file
// reads the Model; no step changes it (what a step changes is in State, engine/state.h).
//
// The analysis choices sit here as plain values (engine/analysis/analysis_options.h);
// the picture's choices are compiled next to it by the app (app/render_model.h), since
// the engine knows nothing of drawing.
#pragma once

#include <cstdint>
#include <string>

#include "engine/analysis/analysis_options.h"
#include "engine/scene.h"

namespace furrow {

inline constexpr double kGravity = 9.81;  // m/s^2

struct GrainModel {
  double mean_radius = 0.0;                   // m
  double polydispersity = 0.0;                // radii uniform in [min_radius, max_radius]
  double min_radius = 0.0, max_radius = 0.0;  // m
  double density = 0.0;                       // kg/m^3 (disks stand for cylinders 1 m long)
  bool operator==(const GrainModel&) const = default;
};

// The contact law of grain-grain and grain-wall contacts (engine/contact_law.h).
struct ContactModel {
  double kn = 0.0, ks = 0.0;        // N/m
  double beta = 0.0;                // damping ratio, from the restitution e
  double friction = 0.0;            // mu_p of the run
  double tangential_damping = 0.0;  // c_t / c_n
  bool average_mass = false;        // m* = (m1 + m2) / 2 in c_n instead of the reduced mass
  bool operator==(const ContactModel&) const = default;
};

// Where the plate goes, before a bed says where its surface is (PlacePlate).
struct PlateShape {
  double angle = 0.0;                 // rad, A
  double depth = 0.0;                 // m, Z: free surface to the capsule's lowest point
  double height_above_surface = 0.0;  // m, free surface to its highest point
  double rear_gap = 0.0;              // m, left wall to its rearmost point
  double thickness = 0.0;             // m
  bool operator==(const PlateShape&) const = default;
};

// The plate's shape as the scene gives it.
PlateShape PlateShapeOf(const PlateSpec& plate);

struct PlateModel {
  PlateShape shape;
  double speed = 0.0;         // m/s, V along +x
  double travel = 0.0;        // m
  double kn = 0.0, ks = 0.0;  // N/m
  double friction = 0.0;      // grain-plate mu
  bool operator==(const PlateModel&) const = default;
};

struct BedModel {
  // The pour's own time step: one prepared bed serves every plate (the bed cache is keyed
  // without the plate), so its t_c takes the default plate's stiffness, not the scene's.
  double dt = 0.0, critical_dt = 0.0;  // s
  double depth = 0.0;                  // m, target settled depth
  double packing_fraction = 0.0;       // sets the grain count
  int64_t grain_count = 0;             // grains poured
  double settle_friction = 0.0;        // mu_p while settling
  double settle_time_max = 0.0;        // s
  double settle_kinetic_energy = 0.0;  // J per grain
  double drag = 0.0;                   // 1/s, background drag of the pour, seat and relaxation
  bool cache = true;
  std::string cache_dir;  // "" = the default folder (app/bed_cache.h)
  std::string file;       // a packing to read instead of settling (app/bed_file.h)
  bool operator==(const BedModel&) const = default;
};

// How many steps each phase of a run takes (engine/pipeline.h), and how often it logs.
struct RunPlan {
  int64_t settle_steps_max = 0;  // bed preparation gives up after these (of bed.dt)
  int64_t settle_steps_min = 0;  // and settles at least these (the grains must land)
  int64_t relax_steps = 0;       // the plate at rest in the bed
  int64_t plow_steps = 0;        // the plate moving over its travel
  int64_t log_every = 1;         // steps between force-log rows
  bool operator==(const RunPlan&) const = default;
};

struct OutputModel {
  double log_interval = 0.0;       // s
  double snapshot_interval = 0.0;  // m of travel; 0 = none
  int windows = 1;                 // travel windows of summary.json
  bool csv = true, hdf5 = true;
  FieldMask saved_fields = 0;  // of the fields computed, those run.h5 keeps
  bool operator==(const OutputModel&) const = default;
};

struct WatchdogModel {
  double max_overlap = 0.0;       // of the radius
  double energy_tolerance = 0.0;  // engine/watchdog.h
  bool overlap_stops = false;     // beyond max_overlap: stop (true) or record and go on
  bool operator==(const WatchdogModel&) const = default;
};

struct AnalysisModel {
  FieldMask fields = 0;  // with their dependencies; 0 = no fields
  KernelShape kernel = KernelShape::kGaussian;
  double kernel_width = 0.0;   // m; 0 = one mean diameter
  double kernel_cutoff = 0.0;  // kernel widths
  int grid_nx = 0, grid_ny = 0;
  double time_window = 0.0;  // s averaged from each snapshot on; 0 = one snapshot
  bool shear_band = false, pile = false, wedge_model = false, fit = false;
  WedgeForm form = WedgeForm::kDerived;
  // Anything at all to analyse at the snapshots?
  bool wanted() const { return fields != 0 || pile || wedge_model || fit; }
  bool operator==(const AnalysisModel&) const = default;
};

struct Model {
  std::string name;
  uint64_t seed = 0;
  int threads = 1;
  double dt = 0.0;                   // s
  double critical_dt = 0.0;          // s, t_c of the lightest grain and the stiffest contact
  double gravity = kGravity;         // m/s^2, along -y
  double width = 0.0, height = 0.0;  // m, the container
  double skin = 0.0;                 // m, Verlet list skin
  GrainModel grains;
  ContactModel contact;
  PlateModel plate;
  BedModel bed;
  RunPlan plan;
  OutputModel output;
  WatchdogModel watchdog;
  AnalysisModel analysis;
  bool operator==(const Model&) const = default;
};

// Compiles a validated scene (app/scene_file.h checks that every count fits). Any scene
// with finite values compiles (a count too large for an int64 becomes INT64_MAX), so
// that the scene checks can judge the very numbers a run would use.
Model CompileModel(const Scene& scene);

}  // namespace furrow
