#include "engine/model.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/bed.h"
#include "engine/contact_law.h"
#include "engine/time_step.h"

namespace furrow {

namespace {

// At least this long a pour settles: the grains must have landed first.
constexpr double kSettleTimeMin = 0.2;  // s

// A count of steps (or grains) as an integer; a count too large for one (or not a number)
// becomes INT64_MAX, never undefined behaviour, for the scene checks to refuse.
int64_t Count(double value) {
  return value < 0x1p63 ? int64_t(value) : std::numeric_limits<int64_t>::max();
}

bool Lists(const std::vector<std::string>& list, const char* item) {
  return std::find(list.begin(), list.end(), item) != list.end();
}

// The fields analysis.fields names, each with what is shown under its name.
FieldMask FieldsNamed(const std::vector<std::string>& f) {
  FieldMask mask = 0;
  if (Lists(f, "density")) mask |= kFieldDensity | kFieldPackingFraction;
  if (Lists(f, "velocity")) mask |= kFieldVelocity;
  if (Lists(f, "strain_rate")) mask |= kFieldStrainRate | kFieldShearRate | kFieldVorticity;
  if (Lists(f, "stress")) mask |= kFieldStress | kFieldPressure | kFieldPrincipalStress;
  if (Lists(f, "inertial_number")) mask |= kFieldInertialNumber;
  return mask;
}

// The fields a scene needs: those it lists, the shear rate for a shear band, the inertial
// number for the inertial-number layer of its frames.
FieldMask FieldsNeeded(const Scene& scene) {
  FieldMask mask = FieldsNamed(scene.analysis.fields);
  if (scene.analysis.shear_band) mask |= kFieldShearRate;
  if (scene.render.enabled && Lists(scene.render.layers, "inertial_number")) {
    mask |= kFieldInertialNumber;
  }
  return mask ? WithDependencies(mask) : 0;
}

// The fields run.h5 keeps: every one computed, or only those the scene lists by name (the
// inertial number without the stress and shear rate it is made of: a study of 450 runs
// then writes one field a snapshot, not fourteen).
FieldMask FieldsSaved(const Scene& scene) {
  return scene.output.fields == "computed" ? kFieldAll : FieldsNamed(scene.analysis.fields);
}

}  // namespace

PlateShape PlateShapeOf(const PlateSpec& p) {
  return {p.angle, p.depth, p.height_above_surface, p.rear_gap, p.thickness};
}

Model CompileModel(const Scene& scene) {
  Model m;
  m.name = scene.name;
  m.seed = scene.seed;
  m.threads = scene.threads;
  m.dt = SceneTimeStep(scene);
  m.critical_dt = SceneCriticalTimeStep(scene);
  m.width = scene.container.width;
  m.height = scene.container.height;
  m.skin = scene.neighbors.skin * scene.grains.mean_radius;

  const GrainSpec& g = scene.grains;
  m.grains = {g.mean_radius, g.polydispersity, g.mean_radius * (1.0 - g.polydispersity),
              g.mean_radius * (1.0 + g.polydispersity), g.density};

  const ContactSpec& c = scene.contact;
  m.contact.kn = c.normal_stiffness;
  m.contact.ks = c.normal_stiffness * c.tangential_stiffness_ratio;
  m.contact.beta = DampingRatio(c.restitution);
  m.contact.friction = c.friction;
  m.contact.tangential_damping = c.tangential_damping;
  m.contact.average_mass = c.damping_mass == "average";

  const PlateSpec& p = scene.plate;
  m.plate.shape = PlateShapeOf(p);
  m.plate.speed = p.speed;
  m.plate.travel = p.travel;
  m.plate.kn = m.contact.kn * p.stiffness_factor;
  m.plate.ks = m.contact.ks * p.stiffness_factor;
  m.plate.friction = p.friction;

  const BedSpec& b = scene.bed;
  Scene pour = scene;
  pour.plate.stiffness_factor = PlateSpec{}.stiffness_factor;
  m.bed = {SceneTimeStep(pour),
           SceneCriticalTimeStep(pour),
           b.depth,
           b.packing_fraction,
           Count(std::round(EstimatedGrainCount(scene))),
           b.settle_friction,
           b.settle_time_max,
           b.settle_kinetic_energy,
           b.drag,
           b.cache,
           b.cache_dir,
           b.file};

  m.plan.settle_steps_max = Count(b.settle_time_max / m.bed.dt);
  m.plan.settle_steps_min = Count(kSettleTimeMin / m.bed.dt);
  m.plan.relax_steps = p.relax_steps;
  m.plan.plow_steps = Count(std::ceil(p.travel / (p.speed * m.dt)));
  m.plan.log_every = std::max<int64_t>(1, Count(std::round(scene.output.log_interval / m.dt)));

  const OutputSpec& o = scene.output;
  m.output = {o.log_interval, o.snapshot_interval, o.windows, o.csv, o.hdf5, FieldsSaved(scene)};
  m.watchdog = {scene.watchdog.max_overlap, scene.watchdog.energy_tolerance,
                scene.watchdog.on_overlap == "stop"};

  const AnalysisSpec& a = scene.analysis;
  m.analysis.fields = FieldsNeeded(scene);
  m.analysis.kernel = a.kernel == "lucy" ? KernelShape::kLucy : KernelShape::kGaussian;
  m.analysis.kernel_width = a.kernel_width;
  m.analysis.kernel_cutoff = a.kernel_cutoff;
  m.analysis.grid_nx = a.grid_nx;
  m.analysis.grid_ny = a.grid_ny;
  // One grain diameter of travel: the near-plate grains move about one diameter, and the
  // vibrations of the far bed average out (their displacement over T falls as 1 / T).
  // A window ends at the next snapshot at the latest.
  double window_travel = a.window * 2.0 * scene.grains.mean_radius;
  if (o.snapshot_interval > 0.0) window_travel = std::min(window_travel, o.snapshot_interval);
  m.analysis.time_window = window_travel / p.speed;
  m.analysis.shear_band = a.shear_band;
  m.analysis.pile = a.pile;
  m.analysis.wedge_model = a.wedge_model;
  m.analysis.fit = a.fit;
  m.analysis.form = a.printed_form ? WedgeForm::kPrinted : WedgeForm::kDerived;
  return m;
}

}  // namespace furrow
