#include "app/scene_file.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <tuple>
#include <type_traits>
#include <utility>

#include "app/did_you_mean.h"
#include "app/scene_schema.h"
#include "app/travel_spans.h"
#include "engine/analysis/wedge_model.h"
#include "engine/bed.h"
#include "engine/model.h"
#include "engine/plate.h"
#include "engine/time_step.h"
#include "engine/units.h"

namespace furrow {

namespace {

constexpr char kOverrideSource[] = "--set";

// Stable up to kMaxStableTimeStepFraction t_c, but above this a collision with the
// plate (10 K_n) is resolved in only a few steps and overlaps grow: warn.
constexpr double kWarnTimeStepFraction = 0.3;

// Fewer grains than this are not a granular flow; more make a run of many hours.
constexpr double kFewestGrains = 100;
constexpr double kMostGrains = 1e6;

// The gap the paper keeps between the plate and the end walls (from the start position to
// the left wall, from the end position to the right wall): 10 mean grain diameters, m.
double WallClearance(const Scene& scene) { return 10.0 * 2.0 * scene.grains.mean_radius; }

// Sums of decimal inputs round up (0.2 + 0.1 > 0.3 in binary), so geometric limits
// allow a nanometre, far below any grain, before a plate "leaves" the box.
constexpr double kLengthTolerance = 1e-9;  // m

bool Beyond(double position, double limit) { return position > limit + kLengthTolerance; }

struct Position {
  std::string file;
  int line = 1;
  int column = 1;
};

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) out += (i > 0 ? ", " : "") + items[i];
  return out;
}

std::string Join(const std::vector<std::string_view>& items) {
  return Join(std::vector<std::string>(items.begin(), items.end()));
}

std::string Trim(std::string_view s) {
  const size_t begin = s.find_first_not_of(" \t");
  if (begin == std::string_view::npos) return "";
  const size_t end = s.find_last_not_of(" \t");
  return std::string(s.substr(begin, end - begin + 1));
}

std::string Dotted(std::string_view table, std::string_view key) {
  return table.empty() ? std::string(key) : std::string(table) + "." + std::string(key);
}

// A length or time in messages: three significant digits and its unit.
std::string Amount(double value, std::string_view unit) {
  return FormatNumber(value, 3) + " " + std::string(unit);
}

// The value as the user wrote it, for "X is out of range".
std::string ValueText(const toml::node& node) {
  if (node.is_integer()) return std::to_string(*node.value<int64_t>());
  if (node.is_floating_point()) {
    // 2.0 stays "2.0", so "expected an integer, got 2.0" makes sense.
    std::string text = FormatNumber(*node.value<double>());
    if (text.find_first_of(".ein") == std::string::npos) text += ".0";
    return text;
  }
  if (node.is_string()) return "\"" + std::string(*node.value<std::string_view>()) + "\"";
  if (node.is_boolean()) return *node.value<bool>() ? "true" : "false";
  return "the value";
}

// What the file holds, for "expected X, got Y".
std::string DescribeNode(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string:
      return "the string " + ValueText(node);
    case toml::node_type::integer:
      return "the integer " + ValueText(node);
    case toml::node_type::floating_point:
      return "the number " + ValueText(node);
    case toml::node_type::boolean:
      return "the boolean " + ValueText(node);
    case toml::node_type::array: {
      const size_t n = node.as_array()->size();
      return "an array of " + std::to_string(n) + (n == 1 ? " element" : " elements");
    }
    case toml::node_type::table:
      return "a table";
    case toml::node_type::date:
    case toml::node_type::time:
    case toml::node_type::date_time:
      return "a date/time";
    default:
      return "nothing";
  }
}

// "; did you mean 'x'? allowed keys: a, b" or "; allowed keys: a, b".
std::string Suggestion(std::string_view word, const std::vector<std::string>& allowed,
                       std::string_view what, char quote) {
  std::string out;
  if (std::optional<std::string> hint = DidYouMean(word, allowed)) {
    out = std::string("; did you mean ") + quote + *hint + quote + "? ";
  } else {
    out = "; ";
  }
  return out + "allowed " + std::string(what) + ": " + Join(allowed);
}

// " (angle is a key of [plate]; is it under the wrong table?)" when `key` is not in
// `table` but is in another one: a key written above its table header, or under the
// wrong one.
std::string OtherTableHint(std::string_view key, std::string_view table) {
  std::vector<std::string> owners;
  for (const TableSpec& other : SceneSchema()) {
    if (other.name != table && other.Find(key)) {
      owners.push_back(other.name.empty() ? "the top level" : "[" + std::string(other.name) + "]");
    }
  }
  if (owners.empty()) return "";
  return " (" + std::string(key) + " is a key of " + Join(owners) +
         "; is it under the wrong table?)";
}

// Walks a parsed scene table against SceneSchema(), fills a Scene and collects issues.
class SceneValidator {
 public:
  SceneValidator(const std::string& source_name, SceneLoad* out)
      : source_name_(source_name), out_(out) {}

  void ValidateRoot(const toml::table& root, Scene* scene) {
    const TableSpec& top = SceneSchema().front();
    for (auto&& [key, node] : root) {
      const std::string name(key.str());
      if (const KeySpec* spec = top.Find(name)) {
        ValidateValue(*spec, name, node, scene);
      } else if (const TableSpec* table = FindSceneTable(name)) {
        if (const toml::table* t = node.as_table()) {
          tables_[name] = At(t->source());
          ValidateTable(*table, *t, scene);
        } else {
          Error(At(node.source()), name,
                "expected a table ([" + name + "] with keys " + Join(table->KeyNames()) +
                    "), got " + DescribeNode(node));
          for (const KeySpec& k : table->keys) bad_.insert(Dotted(name, k.name));
          tables_[name] = At(node.source());  // reported once, not again as missing keys
        }
      } else if (node.is_table()) {
        Error(At(key.source()), name,
              "unknown table" + Suggestion(name, SceneTableNames(), "tables", '\''));
      } else {
        Error(At(key.source()), name,
              "unknown key" + Suggestion(name, top.KeyNames(), "keys", '\'') + " and the tables " +
                  Join(SceneTableNames()) + OtherTableHint(name, ""));
      }
    }
    CheckRequired(top, Position{source_name_, 1, 1});
    for (const TableSpec& table : SceneSchema()) {
      if (!table.name.empty() && !tables_.count(std::string(table.name))) {
        CheckRequired(table, Position{source_name_, 1, 1});
      }
    }
    CheckTimeStepChoice(scene);
  }

  // Checks that need several values at once. Each runs only when none of its inputs
  // had an error, so one bad value does not cause a cascade of confusing messages.
  void CheckPhysics(const Scene& scene) {
    CheckBedInBox(scene);
    CheckPlateDepth(scene);
    CheckPlateInBox(scene);
    CheckTimeStep(scene);
    CheckGrainCount(scene);
    CheckAnalysisWindow(scene);
  }

 private:
  Position At(const toml::source_region& region) const {
    Position p;
    p.file = region.path ? *region.path : source_name_;
    p.line = region.begin.line > 0 ? static_cast<int>(region.begin.line) : 1;
    p.column = region.begin.column > 0 ? static_cast<int>(region.begin.column) : 1;
    return p;
  }

  void Report(const Position& at, const std::string& key, const std::string& message,
              bool warning) {
    SceneIssue issue{at.file, at.line, at.column, key, message, warning};
    (warning ? out_->warnings : out_->errors).push_back(std::move(issue));
  }
  void Error(const Position& at, const std::string& key, const std::string& message) {
    Report(at, key, message, false);
  }
  void Warn(const Position& at, const std::string& key, const std::string& message) {
    Report(at, key, message, true);
  }

  void ValidateTable(const TableSpec& spec, const toml::table& table, Scene* scene) {
    for (auto&& [key, node] : table) {
      const std::string name(key.str());
      const std::string dotted = Dotted(spec.name, name);
      if (const KeySpec* k = spec.Find(name)) {
        ValidateValue(*k, dotted, node, scene);
      } else {
        Error(At(key.source()), dotted,
              std::string(node.is_table() ? "unknown table" : "unknown key") +
                  Suggestion(name, spec.KeyNames(), "keys", '\'') +
                  OtherTableHint(name, spec.name));
      }
    }
    CheckRequired(spec, At(table.source()));
  }

  void CheckRequired(const TableSpec& spec, const Position& at) {
    for (const KeySpec& key : spec.keys) {
      const std::string dotted = Dotted(spec.name, key.name);
      if (!key.required || given_.count(dotted)) continue;
      std::string where = spec.name.empty() ? "" : " in [" + std::string(spec.name) + "]";
      Error(at, dotted,
            "missing required value" + where + "; give " + ExpectedType(key) + ", " +
                DescribeAllowed(key));
      bad_.insert(dotted);
    }
  }

  void TypeError(const KeySpec& spec, const std::string& dotted, const toml::node& node) {
    std::string message = "expected " + ExpectedType(spec) + ", got " + DescribeNode(node);
    if (node.is_floating_point() && std::holds_alternative<IntField>(spec.field)) {
      message += " (write integers without a decimal point)";
    }
    Error(At(node.source()), dotted, message);
  }

  void RangeError(const KeySpec& spec, const std::string& dotted, const toml::node& node) {
    Error(At(node.source()), dotted,
          ValueText(node) + " is out of range; allowed: " + DescribeAllowed(spec) +
              (spec.range_reason.empty() ? "" : " (" + std::string(spec.range_reason) + ")"));
  }

  // A string that must be one of spec.choices; reports and returns false if not.
  bool CheckChoice(const KeySpec& spec, const std::string& dotted, const toml::node& node,
                   const std::string& value) {
    if (std::find(spec.choices.begin(), spec.choices.end(), value) != spec.choices.end()) {
      return true;
    }
    const std::vector<std::string> allowed(spec.choices.begin(), spec.choices.end());
    Error(At(node.source()), dotted,
          "\"" + value + "\" is not allowed" + Suggestion(value, allowed, "values", '"'));
    return false;
  }

  // One value of a known key: type, range or choice, then into the Scene.
  void ValidateValue(const KeySpec& spec, const std::string& dotted, const toml::node& node,
                     Scene* scene) {
    given_[dotted] = At(node.source());
    const bool ok = std::visit(
        [&](auto field) -> bool {
          using F = decltype(field);
          if constexpr (std::is_same_v<F, DoubleField>) {
            if (!node.is_number()) return TypeError(spec, dotted, node), false;
            const double value = *node.value<double>();
            if (!std::isfinite(value) || !spec.range.Contains(value)) {
              return RangeError(spec, dotted, node), false;
            }
            field(*scene) = value * spec.scale;
            return true;
          } else if constexpr (std::is_same_v<F, IntField> || std::is_same_v<F, Uint64Field>) {
            if (!node.is_integer()) return TypeError(spec, dotted, node), false;
            const int64_t value = *node.value<int64_t>();
            if (!spec.range.Contains(static_cast<double>(value))) {
              return RangeError(spec, dotted, node), false;
            }
            if (std::is_same_v<F, IntField> && value > INT_MAX) {
              Error(At(node.source()), dotted,
                    ValueText(node) + " is too large; allowed: " + DescribeAllowed(spec) +
                        " and <= " + std::to_string(INT_MAX));
              return false;
            }
            field(*scene) = static_cast<std::remove_reference_t<decltype(field(*scene))>>(value);
            return true;
          } else if constexpr (std::is_same_v<F, BoolField>) {
            if (!node.is_boolean()) return TypeError(spec, dotted, node), false;
            field(*scene) = *node.value<bool>();
            return true;
          } else if constexpr (std::is_same_v<F, StringField>) {
            if (!node.is_string()) return TypeError(spec, dotted, node), false;
            const std::string value(*node.value<std::string_view>());
            if (spec.required && value.empty()) {
              Error(At(node.source()), dotted, "must not be empty");
              return false;
            }
            if (!spec.choices.empty() && !CheckChoice(spec, dotted, node, value)) return false;
            field(*scene) = value;
            return true;
          } else if constexpr (std::is_same_v<F, StringListField>) {
            return ValidateStringList(spec, dotted, node, field(*scene));
          } else if constexpr (std::is_same_v<F, IntPairField>) {
            auto [first, second] = field(*scene);
            return ValidateIntPair(spec, dotted, node, first, second);
          } else if constexpr (std::is_same_v<F, TravelSpanListField>) {
            std::vector<SpanIssue> issues;
            const auto spans = ReadTravelSpans(spec, node, &issues);
            for (const SpanIssue& i : issues) Error(At(i.where), dotted, i.message);
            if (spans) field(*scene) = *spans;
            return spans.has_value();
          }
        },
        spec.field);
    if (!ok) bad_.insert(dotted);
  }

  bool ValidateStringList(const KeySpec& spec, const std::string& dotted, const toml::node& node,
                          std::vector<std::string>& target) {
    const toml::array* array = node.as_array();
    if (!array) return TypeError(spec, dotted, node), false;
    std::vector<std::string> values;
    bool ok = true;
    for (size_t i = 0; i < array->size(); ++i) {
      const toml::node& element = *array->get(i);
      if (!element.is_string()) {
        Error(At(element.source()), dotted,
              "element " + std::to_string(i + 1) + " is " + DescribeNode(element) +
                  "; expected a string, one of: " + Join(spec.choices));
        ok = false;
        continue;
      }
      const std::string value(*element.value<std::string_view>());
      if (!CheckChoice(spec, dotted, element, value)) {
        ok = false;
      } else if (std::find(values.begin(), values.end(), value) != values.end()) {
        Error(At(element.source()), dotted, "\"" + value + "\" is listed twice");
        ok = false;
      } else {
        values.push_back(value);
      }
    }
    if (ok) target = values;
    return ok;
  }

  bool ValidateIntPair(const KeySpec& spec, const std::string& dotted, const toml::node& node,
                       int* first, int* second) {
    const toml::array* array = node.as_array();
    if (!array || array->size() != 2) return TypeError(spec, dotted, node), false;
    const std::string names(spec.pair_names);
    const std::string name[2] = {names.substr(0, names.find(", ")),
                                 names.substr(names.find(", ") + 2)};
    const ValueRange* range[2] = {&spec.range, &spec.range2};
    int* target[2] = {first, second};
    int values[2] = {0, 0};
    bool ok = true;
    for (int i = 0; i < 2; ++i) {
      const toml::node& element = *array->get(static_cast<size_t>(i));
      if (!element.is_integer()) {
        Error(At(element.source()), dotted,
              "expected an integer " + name[i] + ", got " + DescribeNode(element));
        ok = false;
        continue;
      }
      const int64_t value = *element.value<int64_t>();
      if (!range[i]->Contains(static_cast<double>(value))) {
        Error(At(element.source()), dotted,
              name[i] + " " + std::to_string(value) +
                  " is out of range; allowed: " + DescribeAllowed(spec));
        ok = false;
      } else if (spec.even && value % 2 != 0) {
        Error(At(element.source()), dotted,
              name[i] + " " + std::to_string(value) +
                  " is odd; video (H.264, yuv420p) needs even sizes; use " +
                  std::to_string(value - 1) + " or " + std::to_string(value + 1));
        ok = false;
      } else {
        values[i] = static_cast<int>(value);
      }
    }
    if (ok) {
      *target[0] = values[0];
      *target[1] = values[1];
    }
    return ok;
  }

  void CheckTimeStepChoice(Scene* scene) {
    const auto dt = given_.find("time.dt");
    const auto fraction = given_.find("time.dt_fraction");
    if (dt == given_.end() || fraction == given_.end()) return;
    auto order = [](const Position& p) {
      return std::tuple(p.file == kOverrideSource, p.line, p.column);
    };
    const bool fraction_later = order(fraction->second) > order(dt->second);
    const auto& later = fraction_later ? *fraction : *dt;
    Error(later.second, later.first,
          "both time.dt and time.dt_fraction are given; give one: dt in s, or dt_fraction "
          "of the critical time step t_c");
    bad_.insert("time.dt");
    bad_.insert("time.dt_fraction");
    scene->time.dt = 0.0;
  }

  bool Usable(std::initializer_list<const char*> keys) const {
    for (const char* key : keys) {
      if (bad_.count(key)) return false;
    }
    return true;
  }

  // Where to point for a check on `keys`: the first of them the file gives, else the
  // table the first belongs to, else the top of the file.
  std::pair<std::string, Position> Where(std::initializer_list<const char*> keys) const {
    for (const char* key : keys) {
      if (auto it = given_.find(key); it != given_.end()) return {key, it->second};
    }
    const std::string first = *keys.begin();
    const std::string table = first.substr(0, first.find('.'));
    if (auto it = tables_.find(table); it != tables_.end()) return {first, it->second};
    return {first, Position{source_name_, 1, 1}};
  }

  void ErrorAt(std::initializer_list<const char*> keys, const std::string& message) {
    auto [key, at] = Where(keys);
    Error(at, key, message);
  }

  void CheckBedInBox(const Scene& s) {
    if (!Usable({"bed.depth", "container.height"})) return;
    if (Beyond(s.bed.depth, s.container.height)) {
      ErrorAt({"bed.depth", "container.height"},
              "the bed (" + Amount(s.bed.depth, "m") +
                  ") is deeper than the container is high "
                  "(container.height = " +
                  Amount(s.container.height, "m") + "); lower bed.depth or raise container.height");
    }
  }

  void CheckPlateDepth(const Scene& s) {
    if (!Usable({"plate.depth", "bed.depth"})) return;
    if (s.plate.depth >= s.bed.depth) {
      bad_.insert("plate.depth");
      ErrorAt({"plate.depth", "bed.depth"},
              "plate deeper than the bed: Z = " + Amount(s.plate.depth, "m") + " but the bed is " +
                  Amount(s.bed.depth, "m") +
                  " deep (bed.depth); make plate.depth smaller than bed.depth or deepen the bed");
    }
  }

  // The plate validated is the plate simulated: the engine's PlacePlate, over the target
  // surface bed.depth (the settled bed's measured surface lies within a grain of it).
  void CheckPlateInBox(const Scene& s) {
    if (!Usable({"plate.depth", "plate.height_above_surface", "bed.depth", "container.height"})) {
      return;
    }
    const double top_y = s.bed.depth + s.plate.height_above_surface;
    if (Beyond(top_y, s.container.height)) {
      ErrorAt({"plate.height_above_surface", "bed.depth", "container.height"},
              "plate outside the box: its top edge would be at y = " + Amount(top_y, "m") +
                  " (bed.depth + plate.height_above_surface), above the container's top at "
                  "y = " +
                  Amount(s.container.height, "m") +
                  "; lower plate.height_above_surface or raise container.height");
    }
    if (!Usable({"plate.angle", "plate.rear_gap", "plate.travel", "plate.thickness",
                 "container.width"})) {
      return;
    }
    const PlatePose start = PlacePlate(PlateShapeOf(s.plate), s.bed.depth);
    const std::string angle = FormatNumber(Degrees(s.plate.angle), 3);
    const std::string span = Amount(s.plate.depth + s.plate.height_above_surface, "m");
    const double right = s.container.width;
    if (Beyond(start.front_x(), right)) {
      ErrorAt(
          {"plate.rear_gap", "plate.angle", "plate.height_above_surface", "container.width"},
          "plate outside the box: at the start it spans x = " + FormatNumber(start.rear_x(), 3) +
              " .. " + Amount(start.front_x(), "m") + " (angle " + angle +
              " degrees, vertical span plate.depth + "
              "plate.height_above_surface = " +
              span + "), past the right wall at x = " + Amount(right, "m") +
              "; reduce plate.rear_gap or plate.height_above_surface, bring plate.angle "
              "closer to 90 degrees, or widen container.width");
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
    const PlatePose end = start.Shifted(s.plate.travel);
    if (Beyond(end.front_x(), right)) {
      ErrorAt({"plate.travel", "plate.rear_gap", "container.width"},
              "travel into the far wall: at the end of travel the plate reaches x = " +
                  Amount(end.front_x(), "m") +
                  ", past the right wall at x = " + Amount(right, "m") +
                  "; shorten plate.travel to less than " + Amount(right - start.front_x(), "m") +
                  ", reduce plate.rear_gap or widen container.width");
    }
    if (!Usable({"contact.friction", "grains.radius"})) return;
    const double reach = PassiveWedgeReach(s.plate.depth, s.contact.friction);
    const double wedge_x = end.lower_x + reach;
    const double clearance = WallClearance(s);
    const double limit = right - clearance;
    if (Beyond(wedge_x, limit)) {
      const double max_travel = limit - start.lower_x - reach;
      const std::string fix =
          max_travel > 0.0
              ? "shorten plate.travel to at most " + Amount(max_travel, "m") +
                    ", reduce plate.rear_gap or widen container.width"
              : "no travel fits: reduce plate.rear_gap or plate.depth, or widen container.width";
      ErrorAt({"plate.travel", "plate.rear_gap", "container.width"},
              "travel into the far wall: at the end of travel the plate's lower edge is at x = " +
                  Amount(end.lower_x, "m") + " and its passive wedge reaches the surface " +
                  Amount(reach, "m") + " ahead (Z / tan(theta0), theta0 = 45 - phi/2 = " +
                  FormatNumber(Degrees(PassiveWedgeAngle(s.contact.friction)), 3) +
                  " degrees, phi = atan(contact.friction)), at x = " + Amount(wedge_x, "m") +
                  ", closer than 10 grain diameters (" + Amount(clearance, "m") +
                  ") to the far wall at x = " + Amount(right, "m") + "; " + fix);
    }
  }

  void CheckTimeStep(const Scene& s) {
    if (!Usable({"grains.radius", "grains.polydispersity", "grains.density", "contact.stiffness",
                 "contact.tangential_stiffness_ratio", "plate.stiffness_factor", "time.dt",
                 "time.dt_fraction"})) {
      return;
    }
    const double t_c = SceneCriticalTimeStep(s);
    const double dt = SceneTimeStep(s);
    const double ratio = dt / t_c;
    if (ratio <= kWarnTimeStepFraction) return;

    const double kn = s.contact.normal_stiffness;
    const double stiffest = StiffestContact(s);
    const std::string source = stiffest == kn * s.plate.stiffness_factor ? "the plate's stiffness"
                               : stiffest == kn                          ? "the grain stiffness K_n"
                                                : "the tangential stiffness";
    const std::string t_c_text =
        "(t_c = " + Amount(t_c, "s") + " from the lightest grain and " + source + ")";
    const bool given_dt = s.time.dt > 0.0;
    const std::string what = given_dt ? Amount(dt, "s") + " is " + FormatNumber(ratio, 3) + " t_c"
                                      : FormatNumber(ratio, 3) + " t_c";
    const std::string stable_dt = Amount(kMaxStableTimeStepFraction * t_c, "s");
    const std::string fix =
        given_dt ? "lower time.dt or give time.dt_fraction instead" : "lower time.dt_fraction";
    if (ratio > kMaxStableTimeStepFraction) {
      ErrorAt({given_dt ? "time.dt" : "time.dt_fraction"},
              what + " " + t_c_text + "; the stable range is dt <= " +
                  FormatNumber(kMaxStableTimeStepFraction) + " t_c = " + stable_dt + "; " + fix);
    } else {
      Warn(Where({given_dt ? "time.dt" : "time.dt_fraction"}).second,
           given_dt ? "time.dt" : "time.dt_fraction",
           what + " " + t_c_text +
               ": inside the stable range (dt <= " + FormatNumber(kMaxStableTimeStepFraction) +
               " t_c) but above " + FormatNumber(kWarnTimeStepFraction) +
               " t_c, where a collision with the plate gets only a few steps; expect large "
               "overlaps");
    }
  }

  void CheckGrainCount(const Scene& s) {
    if (!Usable({"grains.radius", "grains.polydispersity", "bed.packing_fraction", "bed.depth",
                 "container.width"})) {
      return;
    }
    const double n = EstimatedGrainCount(s);
    auto [key, at] = Where({"grains.radius", "bed.depth", "container.width"});
    if (n < kFewestGrains) {
      Warn(at, key,
           "the bed holds only about " + FormatNumber(std::round(n), 3) +
               " grains (fewer than 100): too few for a granular flow; use smaller "
               "grains.radius or a larger bed");
    } else if (n > kMostGrains) {
      Warn(at, key,
           "the bed holds about " + FormatNumber(n, 3) +
               " grains (more than 1e6): a run will take very long; use larger grains.radius "
               "or a smaller bed");
    }
  }

  // A window longer than the gap between snapshots is cut short by the next snapshot
  // (engine/model.cc); said only when the window was asked for.
  void CheckAnalysisWindow(const Scene& s) {
    if (!given_.contains("analysis.window")) return;
    if (!Usable({"analysis.window", "grains.radius", "output.snapshot_interval"})) return;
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

  std::string source_name_;
  SceneLoad* out_;
  std::map<std::string, Position> given_;   // dotted key -> position of its value
  std::map<std::string, Position> tables_;  // table name -> position of its header
  std::set<std::string> bad_;               // dotted keys that had an error
};

// Puts every value of `source` into `target`, recursing into tables both have, so that
// --set plate.angle=45 replaces only the angle of the file's [plate].
void MergeTable(toml::table* source, toml::table* target) {
  for (auto&& [key, node] : *source) {
    toml::node* existing = target->get(key.str());
    if (node.is_table() && existing && existing->is_table()) {
      MergeTable(node.as_table(), existing->as_table());
    } else {
      target->insert_or_assign(key, std::move(node));
    }
  }
}

std::string QuoteTomlString(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// Each override is parsed as a one-line TOML document named "--set", so that toml++
// positions (and so our messages) count columns in the user's own "key=value" text.
void ApplyOverrides(const std::vector<std::string>& overrides, toml::table* root,
                    std::vector<SceneIssue>* errors) {
  const std::string example = "; expected key=value, e.g. plate.angle=45";
  for (const std::string& text : overrides) {
    const size_t equals = text.find('=');
    if (equals == std::string::npos) {
      errors->push_back(
          {kOverrideSource, 1, 1, Trim(text), "no '=' in \"" + text + "\"" + example});
      continue;
    }
    const std::string key = Trim(text.substr(0, equals));
    const std::string value = Trim(text.substr(equals + 1));
    const int value_column = static_cast<int>(equals) + 2;
    if (key.empty()) {
      errors->push_back(
          {kOverrideSource, 1, 1, "", "no key before '=' in \"" + text + "\"" + example});
      continue;
    }
    if (value.empty()) {
      errors->push_back({kOverrideSource, 1, value_column, key, "no value after '='" + example});
      continue;
    }
    toml::table doc;
    try {
      doc = toml::parse(std::string_view(text), std::string_view(kOverrideSource));
    } catch (const toml::parse_error& error) {
      // A bare word is taken as a string: --set name=trial rather than --set 'name="trial"'.
      bool parsed = false;
      if (value.find_first_of("\"'[]{}#\n") == std::string::npos) {
        try {
          doc = toml::parse(std::string_view(text.substr(0, equals + 1) + QuoteTomlString(value)),
                            std::string_view(kOverrideSource));
          parsed = true;
        } catch (const toml::parse_error&) {
        }
      }
      if (!parsed) {
        const auto& begin = error.source().begin;
        errors->push_back(
            {kOverrideSource, 1, std::max(1, static_cast<int>(begin.column)), key,
             std::string(error.description()) +
                 "; the value must be TOML, e.g. 45, true, \"text\" or [\"a\", \"b\"]"});
        continue;
      }
    }
    // The time step is given one way: a --set of either replaces the other from the file.
    if (const toml::table* time = doc["time"].as_table()) {
      if (toml::table* file_time = (*root)["time"].as_table()) {
        if (time->contains("dt")) file_time->erase("dt_fraction");
        if (time->contains("dt_fraction")) file_time->erase("dt");
      }
    }
    MergeTable(&doc, root);
  }
}

bool IssueBefore(const SceneIssue& a, const SceneIssue& b) {
  // The file's issues in reading order, then those of the command line.
  const bool a_override = a.file == kOverrideSource;
  const bool b_override = b.file == kOverrideSource;
  return std::tie(a_override, a.line, a.column) < std::tie(b_override, b.line, b.column);
}

}  // namespace

std::string SceneIssue::Format() const {
  std::string out = file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": ";
  if (!key.empty()) out += key + ": ";
  return out + message;
}

SceneLoad ParseSceneText(const std::string& text, const std::string& source_name,
                         const std::vector<std::string>& overrides) {
  SceneLoad out;
  toml::table root;
  try {
    root = toml::parse(std::string_view(text), std::string_view(source_name));
  } catch (const toml::parse_error& error) {
    const auto& begin = error.source().begin;
    out.errors.push_back({source_name, std::max(1, static_cast<int>(begin.line)),
                          std::max(1, static_cast<int>(begin.column)), "",
                          "TOML syntax error: " + std::string(error.description())});
    return out;
  }
  ApplyOverrides(overrides, &root, &out.errors);

  Scene scene;
  SceneValidator validator(source_name, &out);
  validator.ValidateRoot(root, &scene);
  validator.CheckPhysics(scene);
  std::stable_sort(out.errors.begin(), out.errors.end(), IssueBefore);
  std::stable_sort(out.warnings.begin(), out.warnings.end(), IssueBefore);
  if (!out.errors.empty()) return out;

  scene.source_path = source_name;
  scene.source_text = text;
  if (!overrides.empty()) {
    if (!scene.source_text.empty() && scene.source_text.back() != '\n') scene.source_text += '\n';
    scene.source_text += "\n# Overrides applied on the command line (--set):\n";
    for (const std::string& o : overrides) scene.source_text += "#   " + o + "\n";
  }
  out.scene = std::move(scene);
  return out;
}

SceneLoad LoadSceneFile(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code ignored;
  if (std::filesystem::is_directory(path, ignored)) {
    SceneLoad out;
    out.errors.push_back({path, 1, 1, "", "is a directory, not a scene file"});
    return out;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    SceneLoad out;
    out.errors.push_back(
        {path, 1, 1, "", std::string("cannot open the scene file: ") + std::strerror(errno)});
    return out;
  }
  std::ostringstream text;
  text << in.rdbuf();
  return ParseSceneText(text.str(), path, overrides);
}

}  // namespace furrow
