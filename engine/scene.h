// The validated description of one run: what the scene file says, in SI units (angles
// in radians), choices as the file names them. Built once by the scene parser
// (app/scene_file.h), never changed afterwards, and compiled once into the Model
// (engine/model.h) that everything downstream reads.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace furrow {

struct GrainSpec {
  double mean_radius = 0.005;   // m
  double polydispersity = 0.2;  // radii uniform in [r(1-p), r(1+p)], p in [0, 1)
  double density = 2550.0;      // kg/m^3 (disks stand for cylinders 1 m long)
};

// Contact law between grains and between grains and the container walls: the paper's
// Eq. 2, a linear spring-dashpot and a Cundall-Strack tangential spring (the only law
// so far; a scene key chooses one when there is a second).
struct ContactSpec {
  double normal_stiffness = 1e5;            // K_n, N/m
  double tangential_stiffness_ratio = 1.0;  // K_s / K_n (the paper gives no K_s: ours)
  double restitution = 0.5;                 // e in (0, 1] (the paper gives no e: ours)
  double friction = 0.46;                   // mu_p
  // c_t / c_n. The paper's Eq. 2 has no tangential dashpot; without one, stuck contacts
  // ring for ever and a settled bed never comes to rest (I ~ 1e-3 everywhere instead of
  // the paper's quasi-static bulk). 0.5 is LAMMPS's gran/hooke/history default; 0 = strict.
  double tangential_damping = 0.5;
  // The mass in c_n = 2 beta sqrt(m* K_n): "reduced" m1 m2 / (m1 + m2) (ours: a binary
  // collision then gives back exactly e; LAMMPS's choice) or "average" (m1 + m2) / 2 (the
  // paper's m*). A wall contact uses the grain's mass either way.
  std::string damping_mass = "reduced";
};

struct ContainerSpec {
  double width = 0.6;   // m, left wall at x = 0, right wall at x = width
  double height = 0.3;  // m, bottom at y = 0
};

struct BedSpec {
  double depth = 0.2;              // m, target settled depth (ours: the paper does not say)
  double packing_fraction = 0.84;  // sets the number of grains: phi * width * depth / <pi r^2>
  double settle_friction = 0.5;    // mu_p while settling: 0.5 packs the soft (K_n = 1e5) bed
                                   // to 0.832-0.842 (seeds 1-6); the paper's 0.46 to 0.838-0.853
  double settle_time_max = 3.0;    // s of simulated time before settling gives up
  double settle_kinetic_energy = 1e-7;  // J per grain: settled below this
  double drag = 20.0;          // 1/s, -gamma m v on every grain while pouring, seating and relaxing
                               // round the inserted plate (never while plowing); ours
  bool cache = true;           // reuse a prepared bed with the same parameters and seed
  std::string cache_dir = "";  // "" = $XDG_CACHE_HOME/furrow or ~/.cache/furrow
  std::string file = "";       // a packing to read instead (app/bed_file.h); "" = prepare
};

struct PlateSpec {
  double angle = 1.0471975511965976;   // rad, A in (0, pi): < pi/2 the top edge leads
  double depth = 0.08;                 // m, Z: free surface to the plate's lowest point
  double speed = 0.1;                  // m/s, V, along +x
  double travel = 0.1;                 // m of plate displacement
  double rear_gap = 0.12;              // m, left wall to the plate's rearmost point at start
  double height_above_surface = 0.10;  // m, free surface to the plate's highest point
  double thickness = 0.004;            // m
  double stiffness_factor = 10.0;      // plate K_n = factor * grain K_n
  double friction = 0.0;               // grain-plate mu (paper: frictionless)
  int relax_steps = 2000;              // steps at rest after insertion, before it moves
};

struct TimeSpec {
  double dt = 0.0;            // s; 0 = use dt_fraction
  double dt_fraction = 0.07;  // dt = fraction * t_c, t_c = 2 sqrt(m_min / k_max) / pi
};

// The Verlet list: pairs closer than r_i + r_j + skin are kept until a grain has moved
// half a skin. The skin changes the cost only: the list is rebuilt before a contact can be
// missed, and a listed pair that does not touch adds an exact zero, so no grain moves
// differently (only the energy ledger's sums over pairs differ, at round-off).
struct NeighborSpec {
  double skin = 0.35;  // of the mean radius: 1.75 mm for the paper's grains (docs/TRADEOFF.md)
};

struct OutputSpec {
  double log_interval = 1e-3;       // s of simulated time between force-log rows
  double snapshot_interval = 0.01;  // m of plate travel between snapshots; 0 = none
  int windows = 4;                  // equal travel windows averaged in summary.json
  bool csv = true;
  bool hdf5 = true;
  std::string fields = "computed";  // fields saved in run.h5: "computed" or "asked"
};

struct WatchdogSpec {
  double max_overlap = 0.5;         // largest overlap / radius the model is trusted to (settling
                                    // impacts at K_n = 1e5 reach ~0.4)
  std::string on_overlap = "warn";  // beyond max_overlap under load: "warn" or "stop"
  double energy_tolerance = 0.1;    // stop when energy appears beyond the work put in by more
                                    // than this x the energy scale (engine/watchdog.h)
};

struct AnalysisSpec {
  std::vector<std::string> fields;  // of: "density", "velocity", "strain_rate", "stress",
                                    // "inertial_number"; empty = none computed
  std::string kernel = "gaussian";  // "gaussian" or "lucy"
  double kernel_width = 0.0;        // m; 0 = one mean diameter
  double kernel_cutoff = 4.0;       // in kernel widths (3 leaves 2-5 % errors in gradients)
  int grid_nx = 200;
  int grid_ny = 100;
  double window = 1.0;  // mean grain diameters of plate travel averaged from each snapshot on;
                        // 0 = one snapshot (velocities are then instantaneous)
  bool shear_band = false;
  bool pile = false;
  bool wedge_model = false;
  bool fit = false;           // fit phi_d to the force curve
  bool printed_form = false;  // Eq. 6 as printed instead of derived
};

struct RenderSpec {
  bool enabled = false;
  std::vector<std::string> layers = {"grains", "walls", "text"};  // see scenes/README.md
  int width = 1280;
  int height = 720;
  double frames_per_mm = 0.0;       // frames per mm of travel; 0 = use frames_per_second
  double frames_per_second = 30.0;  // frames per s of simulated time
  std::string colormap = "viridis";
  std::string grain_color = "flat";  // "flat", "speed", "displacement", "size"
  double arrow_scale = 0.0;          // m drawn per m of displacement; 0 = automatic
  bool video = true;
  double video_fps = 30.0;
};

// A span of plate travel and what happens in it: a lesson's note, or a playback speed.
struct TravelSpan {
  double from = 0.0, to = 0.0;  // m of plate travel, from < to
  std::string text;             // a note: the text shown
  double value = 0.0;           // a playback span: frames per mm of travel
  bool operator==(const TravelSpan&) const = default;
};

// The classroom's additions to the pictures (scenes/teaching/README.md).
struct LessonSpec {
  std::string title;                 // over the frames; "" = the run's own title
  std::vector<TravelSpan> notes;     // shown while the travel is in [from, to)
  std::vector<TravelSpan> playback;  // frames per mm over [from, to) (slow motion)
  bool wedge_still = false;          // end with a still of the wedge model over the grains
  double still_seconds = 3.0;        // how long the video holds that still
};

struct Scene {
  std::string name = "unnamed";
  std::string source_path;  // file it came from ("" when built in code)
  std::string source_text;  // the file's full text, saved in run.h5
  uint64_t seed = 1;
  int threads = 1;  // OpenMP threads; results are deterministic per count
  std::string quality;  // a preset of app/quality_presets.h, "" = none; applied by the parser
  GrainSpec grains;
  ContactSpec contact;
  ContainerSpec container;
  BedSpec bed;
  PlateSpec plate;
  TimeSpec time;
  NeighborSpec neighbors;
  OutputSpec output;
  WatchdogSpec watchdog;
  AnalysisSpec analysis;
  RenderSpec render;
  LessonSpec lesson;
};

}  // namespace furrow
