// The scene as a whole, continued (app/scene_checks.cc has the geometry and the time
// step): whether a run of it fits the machine, what it costs in steps, whether its
// contacts can hold the bed and the plate's impact, whether the pour lands and settles,
// and whether what it writes and draws says something.
#include <algorithm>
#include <cmath>
#include <string>

#include "app/machine.h"
#include "app/scene_checks.h"
#include "app/scene_validator.h"
#include "engine/bed.h"
#include "engine/model.h"
#include "engine/time_step.h"

namespace furrow {

namespace {

using namespace scene_checks;

// Fewer grains than this are not a granular flow; more make a run of many hours.
constexpr double kFewestGrains = 100;
constexpr double kMostGrains = 1e6;

// Memory a run needs per grain: 0.8 kB measured (the largest resident size of runs of
// 5,000 and 14,000 grains, less that of a run of none); 2 kB leaves room for the
// contacts of a dense bed and for the analysis' window of snapshots.
constexpr double kBytesPerGrain = 2048;
// What a run needs before its first grain (the libraries, the renderer).
constexpr double kBytesBase = 100e6;
// Per cell of a field grid: a few dozen fields and their gradients, in doubles.
constexpr double kBytesPerFieldCell = 30 * 8;

// Steps one phase may take: beyond a billion a run takes days even for a small bed.
constexpr double kMostSteps = 1e9;
// Above these a run is legal but expensive, or its files large: warn.
constexpr double kManySteps = 1e7;
constexpr double kManyGrainSteps = 1e11;
constexpr double kManyLogRows = 1e6;
constexpr double kManySnapshots = 1000;

// A contact's overlap beyond a whole radius means the grains pass through each other:
// no watchdog.max_overlap (at most 1) can allow it.
constexpr double kThroughGrain = 1.0;

// The plow's duration, s: its steps of dt.
double PlowTime(const Model& m) { return double(m.plan.plow_steps) * m.dt; }

// Memory a run of this scene needs, bytes: its grains, the neighbour grid over the box
// and the pour, and the field grid.
double RunBytes(const Scene& s) {
  const double grains = EstimatedGrainCount(s);
  const double cutoff = 2.0 * MaxRadius(s) + 0.35 * s.grains.mean_radius;
  const double cells =
      std::max(1.0, s.container.width / cutoff) * std::clamp(s.container.height / cutoff, 1.0, 1e5);
  const double field_cells = double(s.analysis.grid_nx) * double(s.analysis.grid_ny);
  return kBytesBase + grains * kBytesPerGrain + 4.0 * cells + kBytesPerFieldCell * field_cells;
}

// The static overlap at the bottom of the bed, of the smallest radius: the bed's weight
// over a grain's width, phi rho g depth x 2 r_max, on one contact of stiffness K_n.
double WeightOverlap(const Scene& s) {
  const double pressure = s.bed.packing_fraction * s.grains.density * kGravity * s.bed.depth;
  return pressure * 2.0 * MaxRadius(s) / (s.contact.normal_stiffness * MinRadius(s));
}

// How far the plate at speed V sinks into the heaviest grain before it rebounds, of the
// smallest radius: V sqrt(m / K_plate) (an undamped collision with a wall).
double ImpactOverlap(const Scene& s) {
  const double r = MaxRadius(s);
  const double mass = s.grains.density * M_PI * r * r;
  const double k = s.contact.normal_stiffness * s.plate.stiffness_factor;
  return s.plate.speed * std::sqrt(mass / k) / MinRadius(s);
}

// How long the pour takes to land, s: its highest grain falls at most the terminal speed
// of the pour's drag (g / gamma, bed.drag) down to the bed's depth, after 1 / gamma to
// reach it, or in free fall without drag; and never less than the settling the pour
// always does (engine/model.cc, 0.2 s). The pour
// starts on LooseGrains' lattice (engine/bed.cc): rows of width / (2.2 r_max) grains,
// 2.2 r_max apart, whose top is at most rows x pitch high.
double LandingTime(const Scene& s, double* pour_top) {
  const double pitch = 2.2 * MaxRadius(s);
  const double columns = std::max(1.0, std::floor(s.container.width / pitch));
  const double rows = std::ceil(std::round(EstimatedGrainCount(s)) / columns);
  *pour_top = rows * pitch;
  const double fall = std::max(0.0, *pour_top - s.bed.depth);
  if (s.bed.drag <= 0.0) return std::max(0.2, std::sqrt(2.0 * fall / kGravity));
  const double terminal = kGravity / s.bed.drag;
  return std::max(0.2, fall / terminal + 1.0 / s.bed.drag);
}

// The energy of lifting a mean grain by its radius, J: the scale of "at rest".
double LiftEnergy(const Scene& s) {
  const double r = s.grains.mean_radius, p = s.grains.polydispersity;
  const double mass = s.grains.density * M_PI * r * r * (1.0 + p * p / 3.0);
  return mass * kGravity * r;
}

}  // namespace

void SceneValidator::CheckGrainCount(const Scene& s) {
  if (!Usable({"grains.radius", "grains.polydispersity", "bed.packing_fraction", "bed.depth",
               "container.width", "container.height"})) {
    return;
  }
  const std::initializer_list<const char*> keys = {
      "grains.radius",         "container.width",  "bed.depth",    "bed.packing_fraction",
      "grains.polydispersity", "container.height", "analysis.grid"};
  const double n = EstimatedGrainCount(s);
  const int64_t memory = AvailableMemoryBytes();
  const auto fits = [memory](const Scene& c) { return memory <= 0 || RunBytes(c) <= memory; };
  if (!fits(s)) {
    bad_.insert(
        ErrorAt(keys, s, fits,
                "a run of this scene needs about " + Number(RunBytes(s) / 1e9) + " GB of memory (" +
                    Number(n) +
                    " grains at about 2 kB each, the neighbour grid and the field grid), "
                    "more than this machine's " +
                    Number(double(memory) / 1e9) +
                    " GB; use larger grains.radius, a smaller container or bed, or a coarser "
                    "analysis.grid"));
    return;
  }
  if (!s.bed.file.empty()) return;  // the file says how many grains
  const auto some = [](const Scene& c) { return EstimatedGrainCount(c) >= 0.5; };
  if (!some(s)) {
    bad_.insert(ErrorAt(
        keys, s, some,
        "the bed holds no grain (about " + Number(n) +
            ": phi * width * depth / <pi r^2>); use smaller grains.radius or a larger bed"));
    return;
  }
  auto [key, at] = Where({"grains.radius", "bed.depth", "container.width"});
  if (n < kFewestGrains) {
    Warn(at, key,
         "the bed holds only about " + FormatNumber(std::round(n), 3) +
             " grains (fewer than 100): too few for a granular flow; use smaller "
             "grains.radius or a larger bed");
  } else if (n > kMostGrains) {
    Warn(at, key,
         "the bed holds about " + Number(n) +
             " grains (more than 1e6): a run will take very long; use larger grains.radius "
             "or a smaller bed");
  }
}

// Every phase's steps fit: at least one of plowing, at most kMostSteps of any phase.
void SceneValidator::CheckSteps(const Scene& s) {
  if (!Usable({"grains.radius", "grains.polydispersity", "grains.density", "contact.stiffness",
               "contact.tangential_stiffness_ratio", "plate.stiffness_factor", "time.dt",
               "time.dt_fraction", "plate.speed", "plate.travel", "bed.settle_time_max",
               "plate.relax_steps"})) {
    return;
  }
  const Model m = CompileModel(s);
  const std::string most = FormatNumber(kMostSteps);
  if (s.bed.file.empty()) {
    const auto settle_fits = [](const Scene& c) {
      return double(CompileModel(c).plan.settle_steps_max) <= kMostSteps;
    };
    if (!settle_fits(s)) {
      bad_.insert(
          ErrorAt({"bed.settle_time_max", "time.dt", "time.dt_fraction", "grains.radius",
                   "grains.polydispersity", "grains.density", "contact.stiffness",
                   "contact.tangential_stiffness_ratio"},
                  s, settle_fits,
                  "settling for bed.settle_time_max = " + Amount(s.bed.settle_time_max, "s") +
                      " takes " + Number(s.bed.settle_time_max / m.bed.dt) +
                      " steps of the pour's dt = " + Amount(m.bed.dt, "s") + ", more than " + most +
                      "; shorten bed.settle_time_max or raise the time step"));
      return;
    }
  }
  // The re-seating of a restarted bed takes up to 1 s (engine/bed.h, ReseatBed).
  const auto reseat_fits = [](const Scene& c) { return 1.0 / SceneTimeStep(c) <= kMostSteps; };
  if (!reseat_fits(s)) {
    bad_.insert(ErrorAt({"time.dt", "time.dt_fraction", "grains.radius", "grains.polydispersity",
                         "grains.density", "contact.stiffness", "plate.stiffness_factor"},
                        s, reseat_fits,
                        "dt = " + Amount(m.dt, "s") + " makes the 1 s re-seating of the bed " +
                            Number(1.0 / m.dt) + " steps, more than " + most +
                            "; raise the time step"));
    return;
  }
  const auto plow_fits = [](const Scene& c) {
    const int64_t steps = CompileModel(c).plan.plow_steps;
    return steps >= 1 && double(steps) <= kMostSteps;
  };
  if (!plow_fits(s)) {
    bad_.insert(ErrorAt(
        {"plate.speed", "plate.travel", "time.dt", "time.dt_fraction", "grains.radius",
         "grains.polydispersity", "grains.density", "contact.stiffness", "plate.stiffness_factor"},
        s, plow_fits,
        "plowing plate.travel = " + Amount(s.plate.travel, "m") +
            " at plate.speed = " + Amount(s.plate.speed, "m/s") + " takes " +
            Number(s.plate.travel / (s.plate.speed * m.dt)) +
            " steps of dt = " + Amount(m.dt, "s") + "; a run has from 1 to " + most +
            " steps of plowing; change plate.speed or plate.travel"));
    return;
  }
  // The whole run's cost: grains times the steps of settling, re-seating, relaxing, plowing.
  const auto grain_steps = [](const Scene& c) {
    const Model cm = CompileModel(c);
    const double settle = c.bed.file.empty() ? double(cm.plan.settle_steps_max) : 0.0;
    return double(cm.bed.grain_count) *
           (settle + 1.0 / cm.dt + double(cm.plan.relax_steps) + double(cm.plan.plow_steps));
  };
  if (grain_steps(s) > kManyGrainSteps) {
    WarnAt(
        {"container.width", "bed.depth", "grains.radius", "plate.speed", "plate.travel",
         "bed.settle_time_max", "time.dt", "time.dt_fraction", "plate.relax_steps"},
        s, [&](const Scene& c) { return grain_steps(c) <= kManyGrainSteps; },
        "a run of this scene takes up to " + Number(grain_steps(s)) +
            " grain-steps (grains x steps of settling, re-seating, relaxing and plowing): "
            "hours even at tens of millions a second (furrow bench measures the speed)");
    return;
  }
  const double run_steps = double(m.plan.relax_steps) + double(m.plan.plow_steps);
  if (run_steps > kManySteps) {
    const auto few = [](const Scene& c) {
      const Model cm = CompileModel(c);
      return double(cm.plan.relax_steps) + double(cm.plan.plow_steps) <= kManySteps;
    };
    WarnAt({"plate.speed", "plate.travel", "plate.relax_steps", "time.dt", "time.dt_fraction"}, s,
           few,
           "the plate's relaxation and travel take " + Number(run_steps) + " steps of dt = " +
               Amount(m.dt, "s") + ": a long run (furrow bench measures the speed)");
  }
}

// The bed's own weight, on the softest contact that carries it, must not push the grains
// through each other; well below that the pour may still stop on the overlap bound.
void SceneValidator::CheckBedWeight(const Scene& s) {
  if (!Usable({"contact.stiffness", "grains.polydispersity", "grains.density", "bed.depth",
               "bed.packing_fraction", "watchdog.max_overlap", "grains.radius"})) {
    return;
  }
  const double overlap = WeightOverlap(s);
  const std::string what =
      "the bed's weight presses the grains at its bottom about " + Number(overlap) +
      " of a radius into each other (phi rho g depth x 2 r_max / (K_n r_min), r_min = r (1 - p))";
  const std::string fix =
      "stiffen contact.stiffness, lower grains.polydispersity or grains.density, or make the "
      "bed shallower";
  const auto below = [](double bound) {
    return [bound](const Scene& c) { return WeightOverlap(c) <= bound; };
  };
  const std::initializer_list<const char*> keys = {"contact.stiffness", "grains.polydispersity",
                                                   "grains.density", "bed.depth",
                                                   "bed.packing_fraction"};
  if (overlap > kThroughGrain) {
    ErrorAt(keys, s, below(kThroughGrain),
            what + ": more than a whole radius, no contact holds it; " + fix);
  } else if (overlap > s.watchdog.max_overlap / 3.0) {
    WarnAt(keys, s, below(s.watchdog.max_overlap / 3.0),
           what +
               ", more than a third of watchdog.max_overlap = " + Number(s.watchdog.max_overlap) +
               ": force chains carry a few times the mean force, and overlaps are likely to pass "
               "the bound the linear spring is trusted to (a warning at the end of the run, or a "
               "stop with watchdog.on_overlap = \"stop\"); " +
               fix);
  }
}

// A grain the plate hits must not be pushed through it.
void SceneValidator::CheckPlateImpact(const Scene& s) {
  if (!Usable({"plate.speed", "plate.stiffness_factor", "contact.stiffness", "grains.density",
               "grains.polydispersity", "grains.radius", "watchdog.max_overlap"})) {
    return;
  }
  const double overlap = ImpactOverlap(s);
  const std::string what =
      "a grain hit by the plate at " + Amount(s.plate.speed, "m/s") + " sinks about " +
      Number(overlap) +
      " of its radius into it before it rebounds (V sqrt(m / K_plate) for the heaviest grain, "
      "of the smallest radius)";
  const std::string fix = "lower plate.speed or raise plate.stiffness_factor";
  const auto below = [](double bound) {
    return [bound](const Scene& c) { return ImpactOverlap(c) <= bound; };
  };
  const std::initializer_list<const char*> keys = {
      "plate.speed",    "plate.stiffness_factor", "contact.stiffness",
      "grains.density", "grains.polydispersity",  "grains.radius"};
  if (overlap > kThroughGrain) {
    ErrorAt(keys, s, below(kThroughGrain), what + ": through it; " + fix);
  } else if (overlap > s.watchdog.max_overlap / 2.0) {
    WarnAt(keys, s, below(s.watchdog.max_overlap / 2.0),
           what + ", more than half of watchdog.max_overlap = " + Number(s.watchdog.max_overlap) +
               ": overlaps are likely to pass the bound the linear spring is trusted to (a "
               "warning at the end of the run, or a stop with watchdog.on_overlap = \"stop\"); " +
               fix);
  }
}

// The pour must have time to land, and "settled" must mean at rest.
void SceneValidator::CheckSettling(const Scene& s) {
  if (!s.bed.file.empty()) return;  // a bed from a file is not settled
  if (!Usable({"grains.radius", "grains.polydispersity", "grains.density", "bed.packing_fraction",
               "bed.depth", "container.width", "container.height", "bed.settle_time_max",
               "bed.settle_kinetic_energy", "bed.drag", "time.dt", "time.dt_fraction",
               "contact.stiffness", "contact.tangential_stiffness_ratio", "analysis.grid"})) {
    return;
  }
  const double at_rest = 1e-2 * LiftEnergy(s);
  const auto calm = [](const Scene& c) {
    return c.bed.settle_kinetic_energy <= 1e-2 * LiftEnergy(c);
  };
  if (!calm(s)) {
    ErrorAt({"bed.settle_kinetic_energy", "grains.radius", "grains.density"}, s, calm,
            "bed.settle_kinetic_energy = " + Amount(s.bed.settle_kinetic_energy, "J") +
                " a grain is more than a hundredth of the energy that lifts a mean grain "
                "(grains.radius = " +
                Amount(s.grains.mean_radius, "m") +
                ") by its radius (m g r = " + Amount(LiftEnergy(s), "J") +
                "): grains still falling would count as settled; give bed.settle_kinetic_energy "
                "<= " +
                Amount(at_rest, "J"));
  }
  double top = 0.0;
  const double landing = LandingTime(s, &top);
  const auto lands = [](const Scene& c) {
    double ignored = 0.0;
    return c.bed.settle_time_max >= LandingTime(c, &ignored);
  };
  if (!lands(s)) {
    ErrorAt({"bed.settle_time_max", "bed.depth", "bed.drag", "grains.radius", "container.width"}, s,
            lands,
            "bed.settle_time_max = " + Amount(s.bed.settle_time_max, "s") +
                " is shorter than the " + Amount(landing, "s") +
                " the poured grains need to land (the highest starts at y = " + Amount(top, "m") +
                (s.bed.drag > 0.0 ? " and falls at most " + Amount(kGravity / s.bed.drag, "m/s") +
                                        " through the pour's drag, bed.drag"
                                  : std::string(" and falls freely, bed.drag = 0")) +
                "); give at least " + Amount(2.0 * landing, "s") +
                " so that they also come to rest");
  }
}

// What the run logs must say something about the plow.
void SceneValidator::CheckOutputs(const Scene& s) {
  if (!Usable({"grains.radius", "grains.polydispersity", "grains.density", "contact.stiffness",
               "contact.tangential_stiffness_ratio", "plate.stiffness_factor", "time.dt",
               "time.dt_fraction", "plate.speed", "plate.travel", "output.log_interval",
               "plate.relax_steps", "output.snapshot_interval", "output.windows"})) {
    return;
  }
  const Model m = CompileModel(s);
  const auto within = [](const Scene& c) {
    const Model cm = CompileModel(c);
    return c.output.log_interval <= PlowTime(cm) * (1.0 + 1e-9);
  };
  if (!within(s)) {
    ErrorAt(
        {"output.log_interval", "plate.travel", "plate.speed"}, s, within,
        "output.log_interval = " + Amount(s.output.log_interval, "s") +
            " is longer than the plow (plate.travel / plate.speed = " + Amount(PlowTime(m), "s") +
            "): the force log would hold only its first and last rows; give a shorter "
            "output.log_interval");
    return;
  }
  const double rows =
      (double(m.plan.relax_steps) + double(m.plan.plow_steps)) / double(m.plan.log_every);
  if (rows > kManyLogRows) {
    Warn(Where({"output.log_interval"}).second, "output.log_interval",
         "the force log will hold about " + Number(rows) + " rows (one every " +
             Amount(double(m.plan.log_every) * m.dt, "s") +
             "); forces.csv and run.h5 grow by about 100 bytes a row");
  }
  const double plow_rows = double(m.plan.plow_steps) / double(m.plan.log_every);
  if (s.output.snapshot_interval > 0.0) {
    // One snapshot at most per force-log row (the run looks after each chunk).
    const double snapshots = std::min(s.plate.travel / s.output.snapshot_interval, plow_rows) + 1.0;
    if (snapshots > kManySnapshots) {
      Warn(Where({"output.snapshot_interval"}).second, "output.snapshot_interval",
           "about " + Number(snapshots) +
               " snapshots of the whole bed go into run.h5 (at most one per force-log row); "
               "give a longer output.snapshot_interval");
    }
  }
  if (double(s.output.windows) > plow_rows) {
    Warn(Where({"output.windows"}).second, "output.windows",
         std::to_string(s.output.windows) + " travel windows but only about " +
             Number(std::floor(plow_rows) + 1.0) +
             " force-log rows while the plate moves: some windows hold none (null in "
             "summary.json); give fewer windows or a shorter output.log_interval");
  }
}

void SceneValidator::CheckAnalysis(const Scene& s) {
  if (Usable({"analysis.kernel_width", "analysis.grid", "container.width", "container.height"}) &&
      s.analysis.kernel_width > 0.0) {
    // The field grid's cell (engine/analysis/coarse_grain.cc, DefaultGrid).
    const auto cell = [](const Scene& c) {
      return std::max(c.container.width / c.analysis.grid_nx,
                      c.container.height / c.analysis.grid_ny);
    };
    const auto resolved = [&](const Scene& c) {
      return c.analysis.kernel_width <= 0.0 || c.analysis.kernel_width >= 0.5 * cell(c);
    };
    const auto inside = [](const Scene& c) {
      return c.analysis.kernel_width <= std::min(c.container.width, c.container.height);
    };
    if (!resolved(s)) {
      ErrorAt({"analysis.kernel_width", "analysis.grid", "container.width", "container.height"}, s,
              resolved,
              Amount(s.analysis.kernel_width, "m") + " is narrower than half a field cell (" +
                  Amount(cell(s), "m") +
                  "): the grid cannot resolve the kernel; widen analysis.kernel_width, refine "
                  "analysis.grid, or give 0 for one grain diameter");
    } else if (!inside(s)) {
      ErrorAt({"analysis.kernel_width", "container.width", "container.height"}, s, inside,
              Amount(s.analysis.kernel_width, "m") +
                  " is wider than the container: every field would be one average; give 0 for "
                  "one grain diameter");
    }
  }
  // A window longer than the gap between snapshots is cut short by the next snapshot
  // (engine/model.cc); said only when the window was asked for.
  if (given_.contains("analysis.window") &&
      Usable({"analysis.window", "grains.radius", "output.snapshot_interval"})) {
    const double travel = s.analysis.window * 2.0 * s.grains.mean_radius;
    if (s.output.snapshot_interval > 0.0 && Beyond(travel, s.output.snapshot_interval)) {
      auto [key, at] = Where({"analysis.window", "output.snapshot_interval"});
      Warn(at, key,
           "analysis.window spans " + Amount(travel, "m") +
               " of plate travel, more than output.snapshot_interval (" +
               Amount(s.output.snapshot_interval, "m") +
               "): each window is cut short at the next snapshot; shorten the window or "
               "space the snapshots further apart");
    }
  }
}

void SceneValidator::CheckRender(const Scene& s) {
  if (!s.render.enabled) return;
  if (Usable({"render.layers"}) && s.render.layers.empty()) {
    Warn(Where({"render.layers", "render.enabled"}).second, "render.layers",
         "no layer: every frame would be blank; list the layers to draw");
  }
  if (s.render.video && Usable({"render.video_fps"}) &&
      s.render.video_fps != std::round(s.render.video_fps)) {
    Warn(Where({"render.video_fps"}).second, "render.video_fps",
         FormatNumber(s.render.video_fps) + " is encoded as " +
             std::to_string(std::lround(s.render.video_fps)) +
             " frames per second (a video has whole frames per second)");
  }
  if (!Usable({"render.frames_per_mm", "render.frames_per_second", "output.log_interval",
               "plate.speed"})) {
    return;
  }
  // Frames are drawn when due after a chunk of steps, a chunk being a force-log interval.
  const double per_row = s.render.frames_per_mm > 0.0
                             ? s.render.frames_per_mm * 1e3 * s.plate.speed * s.output.log_interval
                             : s.render.frames_per_second * s.output.log_interval;
  if (per_row > 1.0 + 1e-9) {
    const char* key =
        s.render.frames_per_mm > 0.0 ? "render.frames_per_mm" : "render.frames_per_second";
    Warn(Where({key}).second, key,
         "asks for " + Number(per_row) + " frames per force-log interval (output.log_interval = " +
             Amount(s.output.log_interval, "s") + "), but at most one is drawn per interval");
  }
}

}  // namespace furrow
