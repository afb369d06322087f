// The scene schema's table (app/scene_schema.h): every key with its type, unit, default,
// range and the reason for it, choices and meaning; the ranges' own arithmetic. How the
// schema is said to people is in scene_schema_text.cc.
#include "app/scene_schema.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <type_traits>

#include "app/render_model.h"
#include "engine/time_step.h"

namespace furrow {

namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

constexpr std::string_view kFrictionReason =
    "above ~1 contacts hardly ever slide, so 10 is as good as infinitely rough; far larger "
    "values overflow the Coulomb cap mu F_n";
constexpr std::string_view kBoxReason =
    "a hundred metres, far beyond a laboratory's bin; a bed filling a larger box would hold "
    "more grains than a run can settle (the grain count and memory are checked against the "
    "machine's)";

// A getter for one Scene member, as the plain function pointer SceneField holds.
#define FURROW_FIELD(type, member) \
  static_cast<type& (*)(Scene&)>([](Scene& s) -> type& { return s.member; })

std::vector<TableSpec> BuildSchema() {
  const auto paper = DefaultFrom::kPaper;
  const auto ours = DefaultFrom::kOurs;
  std::vector<TableSpec> schema;
  // One key a few lines, laid out as a table; clang-format would stretch it to one
  // designator a line.
  // clang-format off

  schema.push_back(TableSpec{"", "the whole run, outside any table", {
      {.name = "name", .field = FURROW_FIELD(std::string, name), .required = true,
       .meaning = "name of the run, shown in reports"},
      {.name = "seed", .field = FURROW_FIELD(uint64_t, seed), .range = AtLeast(0),
       .origin = ours,
       .meaning = "random seed of the bed; scenes with the same seed and bed share a prepared bed"},
      {.name = "threads", .field = FURROW_FIELD(int, threads), .range = Between(1, kMaxThreads),
       .meaning = "OpenMP threads; results are the same for any count; a run uses at most the "
                  "machine's cores",
       .range_reason = "the threads meet at a barrier every step: beyond a few hundred they only "
                       "wait for each other, and tens of thousands exhaust the threads' stacks"},
      {.name = "quality", .field = FURROW_FIELD(std::string, quality),
       .choices = {"paper", "fast", "preview"}, .default_text = "none",
       .meaning = "a preset of the speed knobs (docs/TRADEOFF.md): paper (the paper's step, "
                  "0.272 t_c); fast (0.45 t_c: 1.2-1.4x faster, forces within what ten seeds "
                  "resolve, +2 % +- 2 %); preview (0.45 t_c, grains.radius 0.0075 m, "
                  "analysis.grid [100, 50], render.size [640, 360]: 2.5-2.9x faster, forces "
                  "8-16 % high). A key the scene gives overrides the preset's value"},
  }});

  schema.push_back(TableSpec{"grains", "the grains: disks standing for cylinders 1 m long", {
      {.name = "radius", .field = FURROW_FIELD(double, grains.mean_radius), .unit = "m",
       .range = Between(1e-5, 1), .origin = paper, .meaning = "mean grain radius r",
       .range_reason = "below 10 micrometres real grains stick together (van der Waals), which "
                       "the contact law leaves out; grains of a metre are boulders"},
      {.name = "polydispersity", .field = FURROW_FIELD(double, grains.polydispersity),
       .range = Between(0, 1, false, true), .origin = paper,
       .meaning = "p: radii uniform in [r (1 - p), r (1 + p)]",
       .range_reason = "p = 1 would allow grains of radius 0"},
      {.name = "density", .field = FURROW_FIELD(double, grains.density), .unit = "kg/m^3",
       .range = Between(10, 1e5), .origin = paper, .meaning = "grain material density rho_d",
       .range_reason = "from light polymer foams (~10 kg/m^3) to beyond the densest solids "
                       "(osmium, 22,590 kg/m^3)"},
  }});

  schema.push_back(TableSpec{"contact", "the contact law between grains and with the walls: the paper's Eq. 2, a linear spring-dashpot and a Cundall-Strack tangential spring capped by Coulomb friction", {
      {.name = "stiffness", .field = FURROW_FIELD(double, contact.normal_stiffness),
       .unit = "N/m", .range = Between(1, 1e12), .origin = paper,
       .meaning = "normal stiffness K_n",
       .range_reason = "per metre of cylinder, 1e12 N/m is stiffer than steel (E ~ 2e11 Pa); "
                       "the time step shrinks as 1 / sqrt(K_n), and the bed's weight sets the "
                       "softest that holds (scenes/README.md, Physical checks)"},
      {.name = "tangential_stiffness_ratio",
       .field = FURROW_FIELD(double, contact.tangential_stiffness_ratio),
       .range = Between(0.01, 2), .origin = ours,
       .meaning = "K_s / K_n (the paper gives no K_s)",
       .range_reason = "measured: below ~3e-4 the soft tangential spring, loaded up to the "
                       "Coulomb cap, (mu F_n)^2 / 2 K_s, by the rule that it keeps what the "
                       "dashpot leaves of the cap, gives back energy it never received and "
                       "the pour stops (energy appeared, whatever dt); 0.01 keeps a factor of "
                       "30; a grain material has K_s / K_n = 2 (1 - nu) / (2 - nu) <= 1"},
      {.name = "restitution", .field = FURROW_FIELD(double, contact.restitution),
       .range = Between(0, 1, true, false), .origin = ours,
       .meaning = "normal coefficient of restitution e, sets the damping ratio beta (the "
                  "paper gives no e)",
       .range_reason = "e = 0 is an infinitely damped contact, e > 1 would create energy"},
      {.name = "friction", .field = FURROW_FIELD(double, contact.friction),
       .range = Between(0, 10), .origin = paper,
       .meaning = "inter-particle friction coefficient mu_p",
       .range_reason = kFrictionReason},
      {.name = "tangential_damping", .field = FURROW_FIELD(double, contact.tangential_damping),
       .range = Between(0, 100), .origin = ours,
       .meaning = "tangential dashpot c_t as a multiple of c_n (the paper has none; without "
                  "it stuck contacts ring and a settled bed never comes to rest; 0.5 is "
                  "LAMMPS's gran/hooke/history default; 0 = the paper's law strictly)",
       .range_reason = "the Coulomb cap bounds the dashpot's force, so every value is stable "
                       "(measured up to 1e6 on the test bed); beyond 100 c_n the tangential "
                       "contact is a pure dashpot held by friction, and far larger values "
                       "overflow"},
      {.name = "damping_mass", .field = FURROW_FIELD(std::string, contact.damping_mass),
       .choices = {"reduced", "average"}, .origin = ours,
       .meaning = "mass m* in c_n = 2 beta sqrt(m* K_n): reduced m1 m2 / (m1 + m2), for which "
                  "a collision gives back exactly e (LAMMPS's), or average (m1 + m2) / 2 as the "
                  "paper writes; walls use the grain's mass"},
  }});

  schema.push_back(TableSpec{"container", "the box: left wall at x = 0, bottom at y = 0", {
      {.name = "width", .field = FURROW_FIELD(double, container.width), .unit = "m",
       .range = Between(0, 100, true), .origin = paper,
       .meaning = "inner width (right wall at x = width)", .range_reason = kBoxReason},
      {.name = "height", .field = FURROW_FIELD(double, container.height), .unit = "m",
       .range = Between(0, 100, true), .origin = paper, .meaning = "inner height",
       .range_reason = kBoxReason},
  }});

  schema.push_back(TableSpec{"bed", "the granular bed, prepared by settling under gravity", {
      {.name = "depth", .field = FURROW_FIELD(double, bed.depth), .unit = "m",
       .range = Above(0), .origin = ours,
       .meaning = "target settled depth; the free surface is taken at y = depth"},
      {.name = "packing_fraction", .field = FURROW_FIELD(double, bed.packing_fraction),
       .range = Between(0.5, 0.91), .origin = paper,
       .meaning = "sets the number of grains: phi * width * depth / <pi r^2>",
       .range_reason = "random disk packings lie between ~0.8 (loose) and ~0.86 (dense); below "
                       "0.5 the poured grains would hardly touch, and no disk packing passes the "
                       "hexagonal 0.9069"},
      {.name = "settle_friction", .field = FURROW_FIELD(double, bed.settle_friction),
       .range = Between(0, 10), .origin = ours,
       .meaning = "mu_p while settling: 0.5 packs the soft bed to 0.84 +- 0.01 (the paper's "
                  "0.46 packs it a little denser, 0 to ~0.88); the run then uses contact.friction",
       .range_reason = kFrictionReason},
      {.name = "settle_time_max", .field = FURROW_FIELD(double, bed.settle_time_max),
       .unit = "s", .range = Above(0), .origin = ours,
       .meaning = "simulated time before settling gives up; at least the time the pour takes "
                  "to land (Physical checks)"},
      {.name = "settle_kinetic_energy",
       .field = FURROW_FIELD(double, bed.settle_kinetic_energy), .unit = "J",
       .range = Above(0), .origin = ours,
       .meaning = "settled when the kinetic energy per grain is below this; at most a "
                  "hundredth of m g r (Physical checks)"},
      {.name = "drag", .field = FURROW_FIELD(double, bed.drag), .unit = "1/s",
       .range = AtLeast(0), .origin = ours,
       .meaning = "background drag -gamma m v on every grain while pouring, seating and "
                  "relaxing round the inserted plate, never while plowing (the paper does not "
                  "say how it prepared its bed; 20 gives a terminal speed g / gamma = 0.5 m/s)"},
      {.name = "cache", .field = FURROW_FIELD(bool, bed.cache), .origin = ours,
       .meaning = "reuse a prepared bed with the same parameters and seed"},
      {.name = "cache_dir", .field = FURROW_FIELD(std::string, bed.cache_dir),
       .meaning = "folder of prepared beds; \"\" = $XDG_CACHE_HOME/furrow or ~/.cache/furrow",
       .path = true},
      {.name = "file", .field = FURROW_FIELD(std::string, bed.file),
       .meaning = "read the bed from this file (relative to the working folder) instead of "
                  "preparing it (not settled, not "
                  "cached; the free surface is measured on it): a CSV with a header naming x, "
                  "y, radius [, vx, vy, omega] (SI units), a LAMMPS data file (atom_style "
                  "sphere, type-1 atoms; density = grains.density) or a furrow snapshot "
                  "(a bed-cache .h5, or run.h5:N for snapshot N); \"\" = prepare the bed",
       .path = true},
  }});

  schema.push_back(TableSpec{"plate", "the plate (the plow)", {
      {.name = "angle", .field = FURROW_FIELD(double, plate.angle), .unit = "degrees",
       .range = Between(0, 180, true, true), .scale = kDegree, .required = true,
       .meaning = "A from the horizontal: < 90 the top edge leads (the paper's plate), 90 "
                  "vertical, > 90 the top edge trails (a bulldozer blade)",
       .range_reason = "0 and 180 degrees are a horizontal plate"},
      {.name = "depth", .field = FURROW_FIELD(double, plate.depth), .unit = "m",
       .range = Above(0), .required = true,
       .meaning = "immersion depth Z: free surface to the plate's lowest point (paper: 0.08)"},
      {.name = "speed", .field = FURROW_FIELD(double, plate.speed), .unit = "m/s",
       .range = Above(0), .required = true,
       .meaning = "drag velocity V along +x (paper: 0.02, 0.1, 0.2)"},
      {.name = "travel", .field = FURROW_FIELD(double, plate.travel), .unit = "m",
       .range = Above(0), .origin = ours, .meaning = "plate displacement of the run"},
      {.name = "rear_gap", .field = FURROW_FIELD(double, plate.rear_gap), .unit = "m",
       .range = AtLeast(0), .origin = ours,
       .meaning = "left wall to the plate's rearmost point at the start",
       .range_reason = "a negative gap puts the plate behind the left wall, outside the box"},
      {.name = "height_above_surface", .field = FURROW_FIELD(double, plate.height_above_surface),
       .unit = "m", .range = AtLeast(0), .origin = ours,
       .meaning = "free surface to the plate's highest point"},
      {.name = "thickness", .field = FURROW_FIELD(double, plate.thickness), .unit = "m",
       .range = Above(0), .origin = ours, .meaning = "plate thickness"},
      {.name = "stiffness_factor", .field = FURROW_FIELD(double, plate.stiffness_factor),
       .range = Between(0, 1000, true), .origin = paper,
       .meaning = "plate K_n = factor * grain K_n",
       .range_reason = "a plate 1000 times stiffer than the grains is rigid already, and the "
                       "time step shrinks as 1 / sqrt of the factor"},
      {.name = "friction", .field = FURROW_FIELD(double, plate.friction),
       .range = Between(0, 10), .origin = paper,
       .meaning = "grain-plate friction coefficient (paper: frictionless)",
       .range_reason = kFrictionReason},
      {.name = "relax_steps", .field = FURROW_FIELD(int, plate.relax_steps),
       .range = Between(0, 1e6), .origin = ours,
       .meaning = "steps at rest after the plate is inserted, before it moves",
       .range_reason = "a million steps are a minute of simulated time at the paper's dt; the "
                       "bed comes to rest around the plate in far fewer"},
  }});

  schema.push_back(TableSpec{"time", "the time step: give dt or dt_fraction, not both", {
      {.name = "dt", .field = FURROW_FIELD(double, time.dt), .unit = "s", .range = Above(0),
       .default_text = "unset",
       .meaning = "time step (paper: 6.2e-5); must be <= 0.5 t_c, warned above 0.3 t_c"},
      {.name = "dt_fraction", .field = FURROW_FIELD(double, time.dt_fraction),
       .range = Between(0, kMaxStableTimeStepFraction, true), .origin = ours,
       .meaning = "dt = fraction * t_c, t_c = 2 sqrt(m_min / k_max) / pi from the lightest "
                  "grain and the stiffest contact (the plate); used when dt is unset",
       .range_reason = "above 0.5 t_c the explicit integrator cannot follow the stiffest "
                       "contact and the run blows up"},
  }});

  schema.push_back(TableSpec{"neighbors", "the Verlet list of candidate contacts", {
      {.name = "skin", .field = FURROW_FIELD(double, neighbors.skin), .unit = "of the mean radius",
       .range = Between(0.02, 4), .origin = ours,
       .meaning = "pairs closer than r_i + r_j + skin are listed, and the list is rebuilt once a "
                  "grain has moved half a skin: a cost, not an accuracy (docs/TRADEOFF.md)",
       .range_reason = "below 0.02 r the list is rebuilt every step or two; beyond 4 r it holds "
                       "tens of times the real contacts"},
  }});

  schema.push_back(TableSpec{"output", "what a run writes", {
      {.name = "log_interval", .field = FURROW_FIELD(double, output.log_interval), .unit = "s",
       .range = Above(0), .origin = ours,
       .meaning = "simulated time between force-log rows"},
      {.name = "snapshot_interval", .field = FURROW_FIELD(double, output.snapshot_interval),
       .unit = "m of travel", .range = AtLeast(0), .origin = ours,
       .meaning = "plate travel between snapshots in run.h5; 0 = none"},
      {.name = "windows", .field = FURROW_FIELD(int, output.windows), .range = Between(1, 100),
       .origin = ours, .meaning = "equal travel windows averaged in summary.json",
       .range_reason = "at least the whole travel; beyond 100 a window holds a few force-log "
                       "rows (a run warns when some hold none)"},
      {.name = "csv", .field = FURROW_FIELD(bool, output.csv), .meaning = "write forces.csv"},
      {.name = "hdf5", .field = FURROW_FIELD(bool, output.hdf5), .meaning = "write run.h5"},
      {.name = "fields", .field = FURROW_FIELD(std::string, output.fields),
       .choices = {"computed", "asked"}, .origin = ours,
       .meaning = "coarse-grained fields kept in run.h5: every one computed (the inertial "
                  "number's stress, shear rate, velocity, ...) or only those analysis.fields "
                  "names"},
  }});

  schema.push_back(TableSpec{"watchdog", "bounds that stop an unstable run", {
      {.name = "max_overlap", .field = FURROW_FIELD(double, watchdog.max_overlap),
       .unit = "of the radius", .range = Between(0, 1, true, false), .origin = ours,
       .meaning = "largest overlap / radius the linear spring is trusted to (pouring reaches "
                  "~0.4); beyond it see on_overlap. Past a whole radius a run always stops",
       .range_reason = "an overlap of a whole radius means two grains pass through each other"},
      {.name = "on_overlap", .field = FURROW_FIELD(std::string, watchdog.on_overlap),
       .choices = {"warn", "stop"}, .origin = ours,
       .meaning = "an overlap beyond max_overlap while the energy balance holds is soft grains "
                  "under load, not an instability: warn (the run goes on, summary.json's "
                  "largest_overlap says where) or stop the run"},
      {.name = "energy_tolerance", .field = FURROW_FIELD(double, watchdog.energy_tolerance),
       .range = Above(0), .origin = ours,
       .meaning = "stop when energy appears beyond the plate's work by more than this times the "
                  "energy scale (kinetic + elastic + lifting every grain one radius)"},
  }});

  schema.push_back(TableSpec{"analysis", "what is computed from the run (only when asked)", {
      {.name = "fields", .field = FURROW_FIELD(std::vector<std::string>, analysis.fields),
       .choices = {"density", "velocity", "strain_rate", "stress", "inertial_number"},
       .meaning = "coarse-grained fields on the grid; [] = none"},
      {.name = "kernel", .field = FURROW_FIELD(std::string, analysis.kernel),
       .choices = {"gaussian", "lucy"}, .origin = ours, .meaning = "coarse-graining kernel"},
      {.name = "kernel_width", .field = FURROW_FIELD(double, analysis.kernel_width),
       .unit = "m", .range = AtLeast(0), .origin = ours,
       .meaning = "kernel width; 0 = one mean grain diameter"},
      {.name = "kernel_cutoff", .field = FURROW_FIELD(double, analysis.kernel_cutoff),
       .unit = "kernel widths", .range = Between(1, 10), .origin = ours,
       .meaning = "kernel support radius",
       .range_reason = "cut inside one width the kernel loses most of its weight; beyond ten "
                       "its tail (e^-50) adds only cost"},
      {.name = "grid",
       .field = static_cast<IntPairField>([](Scene& s) {
         return std::pair<int*, int*>(&s.analysis.grid_nx, &s.analysis.grid_ny);
       }),
       .range = Between(2, 2000), .range2 = Between(2, 2000), .pair_names = "nx, ny",
       .origin = ours, .meaning = "field grid cells across the container",
       .range_reason = "gradients need two cells a side; 2000 x 2000 cells of every field "
                       "already take about a gigabyte"},
      {.name = "window", .field = FURROW_FIELD(double, analysis.window),
       .unit = "grain diameters of travel", .range = Between(0, 100), .origin = ours,
       .meaning = "time averaged from each snapshot on, as plate travel in mean grain "
                  "diameters (velocities from displacements over it), at most until the next "
                  "snapshot; 0 = one snapshot",
       .range_reason = "a field averaged over more than 100 grain diameters of travel (0.2 m "
                       "in the paper's bed, most of its plow) no longer belongs to one plate "
                       "position"},
      {.name = "shear_band", .field = FURROW_FIELD(bool, analysis.shear_band),
       .meaning = "locate the shear band and its angle theta"},
      {.name = "pile", .field = FURROW_FIELD(bool, analysis.pile),
       .meaning = "measure the pile height h and angle of repose alpha_r"},
      {.name = "wedge_model", .field = FURROW_FIELD(bool, analysis.wedge_model),
       .meaning = "evaluate the wedge model (Eqs. 3-8)"},
      {.name = "fit", .field = FURROW_FIELD(bool, analysis.fit),
       .meaning = "fit the dynamic friction angle phi_d to the force curve"},
      {.name = "printed_form", .field = FURROW_FIELD(bool, analysis.printed_form),
       .meaning = "use Eq. 6 as printed instead of the derived limit-equilibrium form"},
  }});

  schema.push_back(TableSpec{"render", "pictures and video", {
      {.name = "enabled", .field = FURROW_FIELD(bool, render.enabled),
       .meaning = "render frames"},
      {.name = "layers", .field = FURROW_FIELD(std::vector<std::string>, render.layers),
       .choices = {kLayerNames.begin(), kLayerNames.end()},
       .meaning = "layers drawn, bottom to top"},
      {.name = "size",
       .field = static_cast<IntPairField>([](Scene& s) {
         return std::pair<int*, int*>(&s.render.width, &s.render.height);
       }),
       .unit = "pixels", .range = Between(320, 3840), .range2 = Between(180, 2160),
       .even = true, .pair_names = "width, height",
       .meaning = "frame size; both even (H.264 video in yuv420p needs even sizes)",
       .range_reason = "below 320 x 180 the text and the chart do not fit; 3840 x 2160 is 4K "
                       "UHD, the largest frame H.264 players decode"},
      {.name = "frames_per_mm", .field = FURROW_FIELD(double, render.frames_per_mm),
       .unit = "per mm of travel", .range = AtLeast(0),
       .meaning = "frames per mm of plate travel; 0 = use frames_per_second"},
      {.name = "frames_per_second", .field = FURROW_FIELD(double, render.frames_per_second),
       .unit = "per s", .range = Above(0), .meaning = "frames per second of simulated time"},
      {.name = "colormap", .field = FURROW_FIELD(std::string, render.colormap),
       .choices = {"viridis", "magma", "cividis", "diverging"},
       .meaning = "colour map of scalar layers"},
      {.name = "grain_color", .field = FURROW_FIELD(std::string, render.grain_color),
       .choices = {kGrainColoringNames.begin(), kGrainColoringNames.end()},
       .meaning = "what the grains' colour shows"},
      {.name = "arrow_scale", .field = FURROW_FIELD(double, render.arrow_scale),
       .range = Between(0, 1e4), .origin = ours,
       .meaning = "metres drawn per metre of displacement; 0 = chosen per frame so that the "
                  "largest displacements are drawn about 2.5 grain diameters long (a 1-2-5 "
                  "value, stated in the legend)",
       .range_reason = "1e4 draws a displacement of 10 micrometres 10 cm long; longer arrows "
                       "leave the picture"},
      {.name = "video", .field = FURROW_FIELD(bool, render.video),
       .meaning = "encode the frames to video.mp4 (needs ffmpeg)"},
      {.name = "video_fps", .field = FURROW_FIELD(double, render.video_fps), .unit = "per s",
       .range = Between(1, 240),
       .meaning = "frame rate of the video, rounded to whole frames per second",
       .range_reason = "below one frame a second there is no video (it would round to 0), and "
                       "players show no more than 240"},
  }});

  schema.push_back(TableSpec{"lesson", "the classroom's additions to the frames and the video (scenes/teaching/README.md)", {
      {.name = "title", .field = FURROW_FIELD(std::string, lesson.title),
       .meaning = "title over every frame; \"\" = the run's own (name, A, V, Z)"},
      {.name = "notes", .field = FURROW_FIELD(std::vector<TravelSpan>, lesson.notes),
       .unit = "m of travel", .span_key = "text",
       .meaning = "short notes, each shown on a band under the title while the plate's travel "
                  "is in [from, to); keep each to one line"},
      {.name = "playback", .field = FURROW_FIELD(std::vector<TravelSpan>, lesson.playback),
       .unit = "m of travel", .range = Above(0), .span_key = "frames_per_mm",
       .meaning = "frames per mm of travel over [from, to), e.g. slow motion of the first "
                  "centimetre; elsewhere render.frames_per_mm (or frames_per_second); the "
                  "spans may not overlap. A replay (furrow render) follows it too, its frames "
                  "between snapshots interpolated"},
      {.name = "wedge_still", .field = FURROW_FIELD(bool, lesson.wedge_still),
       .meaning = "end with a still of the last frame with the wedge model (Eqs. 3-5: pile "
                  "height h, band angle theta, the wedge triangle) drawn over the grains: "
                  "wedge_still.png, and held at the end of the video; needs analysis.pile "
                  "(alpha_r is measured)"},
      {.name = "still_seconds", .field = FURROW_FIELD(double, lesson.still_seconds),
       .unit = "s", .range = AtLeast(0),
       .meaning = "how long the video holds the wedge still (0 = the PNG only)"},
  }});
  // clang-format on
  return schema;
}

#undef FURROW_FIELD

}  // namespace

bool ValueRange::Contains(double value) const {
  const bool above_min = min_open ? value > min : value >= min;
  const bool below_max = max_open ? value < max : value <= max;
  return above_min && below_max;
}

bool ValueRange::IsUnbounded() const { return std::isinf(min) && std::isinf(max); }

ValueRange Above(double min) { return ValueRange{.min = min, .min_open = true}; }
ValueRange AtLeast(double min) { return ValueRange{.min = min}; }
ValueRange Between(double min, double max, bool min_open, bool max_open) {
  return ValueRange{.min = min, .max = max, .min_open = min_open, .max_open = max_open};
}

const KeySpec* TableSpec::Find(std::string_view key) const {
  for (const KeySpec& spec : keys) {
    if (spec.name == key) return &spec;
  }
  return nullptr;
}

std::vector<std::string> TableSpec::KeyNames() const {
  std::vector<std::string> names;
  for (const KeySpec& spec : keys) names.emplace_back(spec.name);
  return names;
}

const std::vector<TableSpec>& SceneSchema() {
  static const std::vector<TableSpec> schema = BuildSchema();
  return schema;
}

const TableSpec* FindSceneTable(std::string_view name) {
  for (const TableSpec& table : SceneSchema()) {
    if (table.name == name) return &table;
  }
  return nullptr;
}

const KeySpec* FindSceneKey(std::string_view dotted) {
  const size_t dot = dotted.find('.');
  const std::string_view table = dot == std::string_view::npos ? "" : dotted.substr(0, dot);
  const std::string_view key = dot == std::string_view::npos ? dotted : dotted.substr(dot + 1);
  const TableSpec* spec = FindSceneTable(table);
  return spec ? spec->Find(key) : nullptr;
}

void ResetToDefault(const KeySpec& key, Scene* scene) {
  Scene defaults;
  std::visit(
      [&](auto field) {
        using F = decltype(field);
        if constexpr (std::is_same_v<F, IntPairField>) {
          auto [a, b] = field(*scene);
          auto [da, db] = field(defaults);
          *a = *da;
          *b = *db;
        } else {
          field(*scene) = field(defaults);
        }
      },
      key.field);
}

std::vector<std::string> SceneTableNames() {
  std::vector<std::string> names;
  for (const TableSpec& table : SceneSchema()) {
    if (!table.name.empty()) names.emplace_back(table.name);
  }
  return names;
}

}  // namespace furrow
