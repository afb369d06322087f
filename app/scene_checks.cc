// The scene as a whole: checks that need several values at once (scenes/README.md,
// "Physical checks"). A check that fails blames the value that made it fail (Culprit):
// of its inputs, the one whose default would let it pass.
#include "app/scene_checks.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "app/scene_validator.h"
#include "engine/analysis/wedge_model.h"
#include "engine/model.h"
#include "engine/plate.h"
#include "engine/time_step.h"
#include "engine/units.h"

namespace furrow {

namespace {

using namespace scene_checks;

// Stable up to kMaxStableTimeStepFraction t_c, but above this a collision with the
// plate (10 K_n) is resolved in only a few steps and overlaps grow: warn.
constexpr double kWarnTimeStepFraction = 0.3;

// The gap the paper keeps between the plate and the end walls (from the start position to
// the left wall, from the end position to the right wall): 10 mean grain diameters, m.
double WallClearance(const Scene& s) { return 10.0 * 2.0 * s.grains.mean_radius; }

double TimeStepRatio(const Scene& s) { return SceneTimeStep(s) / SceneCriticalTimeStep(s); }

}  // namespace

void SceneValidator::CheckPhysics(const Scene& scene) {
  CheckGrainSize(scene);
  CheckBedInBox(scene);
  CheckPlateDepth(scene);
  CheckPlateShape(scene);
  CheckPlateInBox(scene);
  CheckFarWall(scene);
  CheckTimeStep(scene);
  CheckGrainCount(scene);
  CheckSteps(scene);
  CheckBedWeight(scene);
  CheckPlateImpact(scene);
  CheckSettling(scene);
  CheckOutputs(scene);
  CheckAnalysis(scene);
  CheckRender(scene);
}

bool SceneValidator::Usable(std::initializer_list<const char*> keys) const {
  for (const char* key : keys) {
    if (bad_.count(key)) return false;
  }
  return true;
}

std::pair<std::string, Position> SceneValidator::Where(
    std::initializer_list<const char*> keys) const {
  for (const char* key : keys) {
    if (auto it = given_.find(key); it != given_.end()) return {key, it->second};
  }
  const std::string first = *keys.begin();
  const std::string table = first.substr(0, first.find('.'));
  if (auto it = tables_.find(table); it != tables_.end()) return {first, it->second};
  return {first, Position{source_name_, 1, 1}};
}

std::pair<std::string, Position> SceneValidator::Culprit(
    std::initializer_list<const char*> keys, const Scene& scene,
    const std::function<bool(const Scene&)>& passes) const {
  std::vector<std::pair<std::string, Position>> given;
  for (const bool from_command_line : {true, false}) {
    for (const char* key : keys) {
      const auto it = given_.find(key);
      if (it == given_.end() || (it->second.file == kOverrideSource) != from_command_line) continue;
      given.emplace_back(key, it->second);
    }
  }
  std::pair<std::string, Position> blamed = Where(keys);
  for (const auto& candidate : given) {
    const KeySpec* spec = FindSceneKey(candidate.first);
    if (!spec) continue;
    Scene other = scene;
    ResetToDefault(*spec, &other);
    if (passes(other)) {
      blamed = candidate;
      break;
    }
  }
  return blamed;
}

std::string SceneValidator::ErrorAt(std::initializer_list<const char*> keys, const Scene& scene,
                                    const std::function<bool(const Scene&)>& passes,
                                    const std::string& message) {
  auto [key, at] = Culprit(keys, scene, passes);
  Error(at, key, message);
  return key;
}

void SceneValidator::WarnAt(std::initializer_list<const char*> keys, const Scene& scene,
                            const std::function<bool(const Scene&)>& passes,
                            const std::string& message) {
  auto [key, at] = Culprit(keys, scene, passes);
  Warn(at, key, message);
}

// Grains must fit the box and the bed: the largest is 2 r (1 + p) across.
void SceneValidator::CheckGrainSize(const Scene& s) {
  if (!Usable({"grains.radius", "grains.polydispersity", "container.width", "container.height",
               "bed.depth"})) {
    return;
  }
  const auto fits_box = [](const Scene& c) {
    return 2.0 * MaxRadius(c) < std::min(c.container.width, c.container.height);
  };
  if (!fits_box(s)) {
    bad_.insert(
        ErrorAt({"grains.radius", "grains.polydispersity", "container.width", "container.height"},
                s, fits_box,
                "the largest grain, 2 r (1 + p) = " + Amount(2.0 * MaxRadius(s), "m") +
                    " across, does not fit in the container (" + Amount(s.container.width, "m") +
                    " x " + Amount(s.container.height, "m") +
                    "); use smaller grains.radius or a larger container"));
    return;
  }
  const auto fits_bed = [](const Scene& c) { return 2.0 * MaxRadius(c) <= c.bed.depth; };
  if (!fits_bed(s) && s.bed.file.empty()) {
    bad_.insert(ErrorAt({"bed.depth", "grains.radius", "grains.polydispersity"}, s, fits_bed,
                        "the bed (" + Amount(s.bed.depth, "m") +
                            " deep) is thinner than its largest grain (" +
                            Amount(2.0 * MaxRadius(s), "m") +
                            " across); deepen bed.depth or use smaller grains.radius"));
  }
}

void SceneValidator::CheckBedInBox(const Scene& s) {
  if (!Usable({"bed.depth", "container.height"})) return;
  const auto passes = [](const Scene& c) { return !Beyond(c.bed.depth, c.container.height); };
  if (!passes(s)) {
    ErrorAt({"bed.depth", "container.height"}, s, passes,
            "the bed (" + Amount(s.bed.depth, "m") +
                ") is deeper than the container is high "
                "(container.height = " +
                Amount(s.container.height, "m") + "); lower bed.depth or raise container.height");
  }
}

void SceneValidator::CheckPlateDepth(const Scene& s) {
  if (!Usable({"plate.depth", "bed.depth"})) return;
  const auto passes = [](const Scene& c) { return c.plate.depth < c.bed.depth; };
  if (!passes(s)) {
    ErrorAt({"plate.depth", "bed.depth"}, s, passes,
            "plate deeper than the bed: Z = " + Amount(s.plate.depth, "m") + " but the bed is " +
                Amount(s.bed.depth, "m") +
                " deep (bed.depth); make plate.depth smaller than bed.depth or deepen the bed");
    bad_.insert("plate.depth");
  }
}

// The plate is a capsule between its lowest and highest points: thinner than that span,
// or it has no length (engine/plate.cc, PlacePlate).
void SceneValidator::CheckPlateShape(const Scene& s) {
  if (!Usable({"plate.thickness", "plate.depth", "plate.height_above_surface"})) return;
  const auto passes = [](const Scene& c) {
    return c.plate.thickness < c.plate.depth + c.plate.height_above_surface;
  };
  if (!passes(s)) {
    bad_.insert(ErrorAt({"plate.thickness", "plate.depth", "plate.height_above_surface"}, s, passes,
                        "the plate is " + Amount(s.plate.thickness, "m") +
                            " thick, not less than its vertical span plate.depth + "
                            "plate.height_above_surface = " +
                            Amount(s.plate.depth + s.plate.height_above_surface, "m") +
                            ": it would have no length; make plate.thickness smaller"));
  }
}

// The plate validated is the plate simulated: the engine's PlacePlate, over the target
// surface bed.depth (the settled bed's measured surface lies within a grain of it; the
// pipeline checks the plate again over the measured one).
void SceneValidator::CheckPlateInBox(const Scene& s) {
  if (!Usable({"plate.depth", "plate.height_above_surface", "bed.depth", "container.height"})) {
    return;
  }
  const auto top_inside = [](const Scene& c) {
    return !Beyond(c.bed.depth + c.plate.height_above_surface, c.container.height);
  };
  if (!top_inside(s)) {
    ErrorAt({"plate.height_above_surface", "bed.depth", "container.height"}, s, top_inside,
            "plate outside the box: its top edge would be at y = " +
                Amount(s.bed.depth + s.plate.height_above_surface, "m") +
                " (bed.depth + plate.height_above_surface), above the container's top at y = " +
                Amount(s.container.height, "m") +
                "; lower plate.height_above_surface or raise container.height");
  }
  if (!Usable({"plate.angle", "plate.rear_gap", "plate.travel", "plate.thickness",
               "container.width"})) {
    return;
  }
  const PlatePose start = PlacePlate(PlateShapeOf(s.plate), s.bed.depth);
  const auto start_inside = [](const Scene& c) {
    return !Beyond(PlacePlate(PlateShapeOf(c.plate), c.bed.depth).front_x(), c.container.width);
  };
  if (!start_inside(s)) {
    ErrorAt({"plate.rear_gap", "plate.angle", "plate.height_above_surface", "plate.depth",
             "plate.thickness", "container.width"},
            s, start_inside,
            "plate outside the box: at the start it spans x = " + Number(start.rear_x()) + " .. " +
                Amount(start.front_x(), "m") + " (angle " + Number(Degrees(s.plate.angle)) +
                " degrees, vertical span plate.depth + plate.height_above_surface = " +
                Amount(s.plate.depth + s.plate.height_above_surface, "m") +
                "), past the right wall at x = " + Amount(s.container.width, "m") +
                "; reduce plate.rear_gap or plate.height_above_surface, bring plate.angle "
                "closer to 90 degrees, or widen container.width");
    bad_.insert("plate.rear_gap");
    return;
  }
  if (Usable({"grains.radius"}) && start.rear_x() < WallClearance(s) - kLengthTolerance) {
    auto [key, at] = Where({"plate.rear_gap", "plate.angle"});
    Warn(at, key,
         "the plate starts " + Amount(start.rear_x(), "m") +
             " from the left wall, closer than 10 grain diameters (" +
             Amount(WallClearance(s), "m") +
             "); the paper keeps more than 10 d from both walls to avoid boundary effects");
  }
  const auto end_inside = [](const Scene& c) {
    const PlatePose end = PlacePlate(PlateShapeOf(c.plate), c.bed.depth).Shifted(c.plate.travel);
    return !Beyond(end.front_x(), c.container.width);
  };
  if (!end_inside(s)) {
    ErrorAt({"plate.travel", "plate.rear_gap", "container.width"}, s, end_inside,
            "travel into the far wall: at the end of travel the plate reaches x = " +
                Amount(start.Shifted(s.plate.travel).front_x(), "m") +
                ", past the right wall at x = " + Amount(s.container.width, "m") +
                "; shorten plate.travel to less than " +
                Amount(s.container.width - start.front_x(), "m") +
                ", reduce plate.rear_gap or widen container.width");
  }
}

// The paper keeps the plate's end position more than 10 d from the right wall; we ask
// that of the passive wedge's front, which is stricter, since the wedge feels the wall.
void SceneValidator::CheckFarWall(const Scene& s) {
  if (!Usable({"plate.depth", "plate.height_above_surface", "bed.depth", "plate.angle",
               "plate.rear_gap", "plate.travel", "plate.thickness", "container.width",
               "contact.friction", "grains.radius"})) {
    return;
  }
  const auto wedge_x = [](const Scene& c) {
    const PlatePose end = PlacePlate(PlateShapeOf(c.plate), c.bed.depth).Shifted(c.plate.travel);
    return end.lower_x + PassiveWedgeReach(c.plate.depth, c.contact.friction);
  };
  const auto passes = [&](const Scene& c) {
    return !Beyond(wedge_x(c), c.container.width - WallClearance(c));
  };
  if (passes(s)) return;
  const PlatePose start = PlacePlate(PlateShapeOf(s.plate), s.bed.depth);
  const PlatePose end = start.Shifted(s.plate.travel);
  const double reach = PassiveWedgeReach(s.plate.depth, s.contact.friction);
  const double clearance = WallClearance(s);
  const double limit = s.container.width - clearance;
  const double max_travel = limit - start.lower_x - reach;
  const std::string fix =
      max_travel > 0.0
          ? "shorten plate.travel to at most " + Amount(max_travel, "m") +
                ", reduce plate.rear_gap or widen container.width"
          : "no travel fits: reduce plate.rear_gap, plate.depth or contact.friction, or widen "
            "container.width";
  ErrorAt({"plate.travel", "contact.friction", "plate.depth", "plate.rear_gap", "container.width",
           "grains.radius"},
          s, passes,
          "travel into the far wall: at the end of travel the plate's lower edge is at x = " +
              Amount(end.lower_x, "m") + " and its passive wedge reaches the surface " +
              Amount(reach, "m") + " ahead (Z / tan(theta0), theta0 = 45 - phi/2 = " +
              Number(Degrees(PassiveWedgeAngle(s.contact.friction))) +
              " degrees, phi = atan(contact.friction)), at x = " + Amount(wedge_x(s), "m") +
              ", closer than 10 grain diameters (" + Amount(clearance, "m") +
              ") to the far wall at x = " + Amount(s.container.width, "m") + "; " + fix);
}

void SceneValidator::CheckTimeStep(const Scene& s) {
  if (!Usable({"grains.radius", "grains.polydispersity", "grains.density", "contact.stiffness",
               "contact.tangential_stiffness_ratio", "plate.stiffness_factor", "time.dt",
               "time.dt_fraction"})) {
    return;
  }
  const double t_c = SceneCriticalTimeStep(s);
  const double dt = SceneTimeStep(s);
  const double ratio = dt / t_c;
  if (ratio <= kWarnTimeStepFraction) return;
  // A preset's step was measured against a far smaller one (docs/TRADEOFF.md): the warning's
  // "expect large overlaps" is what that measurement already weighed.
  if (ratio <= kMaxStableTimeStepFraction && from_preset_.count("time.dt_fraction")) return;

  const double kn = s.contact.normal_stiffness;
  const double stiffest = StiffestContact(s);
  const std::string source = stiffest == kn * s.plate.stiffness_factor ? "the plate's stiffness"
                             : stiffest == kn                          ? "the grain stiffness K_n"
                                                                       : "the tangential stiffness";
  const std::string t_c_text =
      "(t_c = " + Amount(t_c, "s") + " from the lightest grain and " + source + ")";
  const bool given_dt = s.time.dt > 0.0;
  const std::string what =
      given_dt ? Amount(dt, "s") + " is " + Number(ratio) + " t_c" : Number(ratio) + " t_c";
  const std::string stable_dt = Amount(kMaxStableTimeStepFraction * t_c, "s");
  const std::string fix =
      given_dt ? "lower time.dt or give time.dt_fraction instead" : "lower time.dt_fraction";
  const char* step_key = given_dt ? "time.dt" : "time.dt_fraction";
  const auto below = [](double bound) {
    return [bound](const Scene& c) { return TimeStepRatio(c) <= bound; };
  };
  const bool unstable = ratio > kMaxStableTimeStepFraction;
  auto [key, at] =
      Culprit({"grains.radius", "grains.polydispersity", "grains.density", "contact.stiffness",
               "contact.tangential_stiffness_ratio", "plate.stiffness_factor", step_key},
              s, below(unstable ? kMaxStableTimeStepFraction : kWarnTimeStepFraction));
  // Blamed on a grain or contact value, the message says which time step it is about.
  const std::string subject = key == step_key ? what
                              : given_dt      ? "time.dt = " + what
                                              : "dt = time.dt_fraction t_c = " + what;
  if (unstable) {
    Error(at, key,
          subject + " " + t_c_text + "; the stable range is dt <= " +
              FormatNumber(kMaxStableTimeStepFraction) + " t_c = " + stable_dt + "; " + fix);
  } else {
    Warn(at, key,
         subject + " " + t_c_text +
             ": inside the stable range (dt <= " + FormatNumber(kMaxStableTimeStepFraction) +
             " t_c) but above " + FormatNumber(kWarnTimeStepFraction) +
             " t_c, where a collision with the plate gets only a few steps; expect large "
             "overlaps");
  }
}

}  // namespace furrow
