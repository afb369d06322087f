// The scene parser's internals (app/scene_file.h is its interface): the validator that
// walks a parsed file against the schema one value at a time (app/scene_file.cc), then
// checks the scene as a whole (app/scene_checks.cc), collecting every issue with the
// position of the value at fault.
#pragma once

#include <toml++/toml.h>

#include <functional>
#include <initializer_list>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "app/scene_file.h"
#include "app/scene_schema.h"
#include "engine/scene.h"

namespace furrow {

// The source name of a command-line override (--set key=value).
inline constexpr char kOverrideSource[] = "--set";

struct Position {
  std::string file;
  int line = 1;
  int column = 1;
};

class SceneValidator {
 public:
  SceneValidator(const std::string& source_name, SceneLoad* out)
      : source_name_(source_name), out_(out) {}

  // Every value of the file, its type, range or choice, into *scene (app/scene_file.cc).
  void ValidateRoot(const toml::table& root, Scene* scene);

  // Checks that need several values at once (app/scene_checks.cc). Each runs only when
  // none of its inputs had an error, so one bad value does not cause a cascade.
  void CheckPhysics(const Scene& scene);

 private:
  // Values (app/scene_file.cc).
  Position At(const toml::source_region& region) const;
  void Report(const Position& at, const std::string& key, const std::string& message, bool warning);
  void Error(const Position& at, const std::string& key, const std::string& message) {
    Report(at, key, message, false);
  }
  void Warn(const Position& at, const std::string& key, const std::string& message) {
    Report(at, key, message, true);
  }
  void ValidateTable(const TableSpec& spec, const toml::table& table, Scene* scene);
  void CheckRequired(const TableSpec& spec, const Position& at);
  void TypeError(const KeySpec& spec, const std::string& dotted, const toml::node& node);
  void RangeError(const KeySpec& spec, const std::string& dotted, const toml::node& node);
  bool CheckChoice(const KeySpec& spec, const std::string& dotted, const toml::node& node,
                   const std::string& value);
  void ValidateValue(const KeySpec& spec, const std::string& dotted, const toml::node& node,
                     Scene* scene);
  bool ValidateNumber(const KeySpec& spec, const std::string& dotted, const toml::node& node,
                      double* target);
  bool ValidateString(const KeySpec& spec, const std::string& dotted, const toml::node& node,
                      std::string* target);
  bool ValidateStringList(const KeySpec& spec, const std::string& dotted, const toml::node& node,
                          std::vector<std::string>& target);
  bool ValidateIntPair(const KeySpec& spec, const std::string& dotted, const toml::node& node,
                       int* first, int* second);
  void CheckTimeStepChoice(Scene* scene);
  // The `quality` preset's values for the keys the file does not give (app/quality_presets.h).
  void ApplyQuality(Scene* scene);

  // Where a check points (app/scene_checks.cc).
  bool Usable(std::initializer_list<const char*> keys) const;
  // The first of `keys` the file gives, else the table the first belongs to, else the
  // top of the file.
  std::pair<std::string, Position> Where(std::initializer_list<const char*> keys) const;
  // The key to blame when a check on `keys` fails: the first of them that is given (those
  // given with --set first, as the latest change) and whose default would make the check
  // pass; else where Where() points.
  std::pair<std::string, Position> Culprit(std::initializer_list<const char*> keys,
                                           const Scene& scene,
                                           const std::function<bool(const Scene&)>& passes) const;
  // An error (or a warning) at the culprit; returns its key, for a check to mark it bad
  // when the checks after it would only repeat the problem.
  std::string ErrorAt(std::initializer_list<const char*> keys, const Scene& scene,
                      const std::function<bool(const Scene&)>& passes, const std::string& message);
  void WarnAt(std::initializer_list<const char*> keys, const Scene& scene,
              const std::function<bool(const Scene&)>& passes, const std::string& message);

  // The scene as a whole (app/scene_checks.cc).
  void CheckGrainSize(const Scene& s);
  void CheckBedInBox(const Scene& s);
  void CheckPlateDepth(const Scene& s);
  void CheckPlateShape(const Scene& s);
  void CheckPlateInBox(const Scene& s);
  void CheckFarWall(const Scene& s);
  void CheckTimeStep(const Scene& s);
  void CheckGrainCount(const Scene& s);
  void CheckSteps(const Scene& s);
  void CheckBedWeight(const Scene& s);
  void CheckPlateImpact(const Scene& s);
  void CheckSettling(const Scene& s);
  void CheckOutputs(const Scene& s);
  void CheckAnalysis(const Scene& s);
  void CheckRender(const Scene& s);

  std::string source_name_;
  SceneLoad* out_;
  std::map<std::string, Position> given_;   // dotted key -> position of its value
  std::map<std::string, Position> tables_;  // table name -> position of its header
  std::set<std::string> bad_;               // dotted keys that had an error
  std::set<std::string> from_preset_;       // dotted keys the quality preset set
  std::string quality_;                     // the preset applied, for messages
};

}  // namespace furrow
