// The scene file's schema: every table and key, its type, unit, default, allowed range,
// meaning and the Scene member it sets. The parser (app/scene_file.cc), its "did you
// mean" hints and the reference in scenes/README.md (SceneSchemaMarkdown) all read this
// one list, so they cannot drift apart.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "engine/scene.h"

namespace furrow {

// An interval of allowed numbers; open ends print as "<", closed as "<=".
struct ValueRange {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;
  bool max_open = false;

  bool Contains(double value) const;
  bool IsUnbounded() const;
  // E.g. "0 < angle < 180 degrees", "radius > 0 m", "polydispersity >= 0".
  std::string Describe(std::string_view name, std::string_view unit) const;
};

ValueRange Above(double min);    // (min, inf)
ValueRange AtLeast(double min);  // [min, inf)
ValueRange Between(double min, double max, bool min_open = false, bool max_open = false);

// Where a key's value goes. The pointer type also says what the file must hold:
// double = number (integers accepted), int / uint64_t = integer, bool, string (a choice
// when KeySpec::choices is not empty), list of strings from choices, pair of integers,
// list of travel spans ({from, to, <span_key>} tables).
using DoubleField = double& (*)(Scene&);
using IntField = int& (*)(Scene&);
using Uint64Field = uint64_t& (*)(Scene&);
using BoolField = bool& (*)(Scene&);
using StringField = std::string& (*)(Scene&);
using StringListField = std::vector<std::string>& (*)(Scene&);
using IntPairField = std::pair<int*, int*> (*)(Scene&);
using TravelSpanListField = std::vector<TravelSpan>& (*)(Scene&);
using SceneField = std::variant<DoubleField, IntField, Uint64Field, BoolField, StringField,
                                StringListField, IntPairField, TravelSpanListField>;

// Where a default comes from: the paper states it, or the paper leaves it open and the
// value is ours.
enum class DefaultFrom { kNone, kPaper, kOurs };

struct KeySpec {
  std::string_view name;
  SceneField field;
  std::string_view unit = "";  // after numbers in messages and docs: "m", "s", "degrees"
  ValueRange range = {};       // numbers and integers; first element of a pair
  ValueRange range2 = {};      // second element of a pair
  std::vector<std::string_view> choices = {};  // allowed strings (choice or list)
  double scale = 1.0;                // Scene value = file value * scale (degrees -> radians)
  bool required = false;             // must be in the file (required strings must not be empty)
  bool even = false;                 // pair: both elements must be even
  std::string_view pair_names = "";  // pair: "width, height"
  // Travel spans: the name of each span's third key, a string ("text") or a number in
  // `range` (e.g. "frames_per_mm"); from and to are m of travel, 0 <= from < to.
  std::string_view span_key = "";
  DefaultFrom origin = DefaultFrom::kNone;
  std::string_view default_text = "";  // docs: shown instead of the Scene's default
  std::string_view meaning = "";
  std::string_view range_reason = "";  // why the range, appended to out-of-range errors
  // A string that names a file or folder: control characters (a NUL would cut the path
  // short where the C library reads it) are refused.
  bool path = false;
};

struct TableSpec {
  std::string_view name;  // "" = the top level
  std::string_view meaning;
  std::vector<KeySpec> keys;

  const KeySpec* Find(std::string_view key) const;  // nullptr if unknown
  std::vector<std::string> KeyNames() const;
};

// The largest OpenMP thread count a scene or --threads may ask for (app/scene_schema.cc
// says why); a run uses at most the machine's cores (app/machine.h).
inline constexpr int kMaxThreads = 256;

// All tables, the top level first, in the order of the reference.
const std::vector<TableSpec>& SceneSchema();
const TableSpec* FindSceneTable(std::string_view name);  // nullptr if unknown
std::vector<std::string> SceneTableNames();              // without the top level
// The key of a dotted name ("plate.angle", "seed"); nullptr if unknown.
const KeySpec* FindSceneKey(std::string_view dotted);
// Sets the key's member of `scene` back to what a default-built Scene holds.
void ResetToDefault(const KeySpec& key, Scene* scene);

// A number as the user would write it: shortest round-trip form, or `significant`
// digits when > 0; exponents without padding ("8e-4", "1e6").
std::string FormatNumber(double value, int significant = 0);

// What the file must hold for this key: "a number (m)", "an integer", "a boolean", ...
std::string ExpectedType(const KeySpec& key);

// What values are allowed, e.g. "0 < angle < 180 degrees" or "one of: linear".
std::string DescribeAllowed(const KeySpec& key);

// The reference tables of scenes/README.md (between its schema markers), generated from
// SceneSchema() and the defaults of a default-built Scene.
std::string SceneSchemaMarkdown();

// Every setting of a scene as "table.key" (top-level keys bare) and its value in the scene
// file's units (degrees, not radians): numbers as double, integers and booleans as
// int64, strings as string, lists comma-joined, pairs "a,b". One list, from the schema,
// for everything that records or keys a scene (run.h5's settings, the bed cache key).
using SettingValue = std::variant<double, int64_t, std::string>;
std::vector<std::pair<std::string, SettingValue>> SceneSettings(const Scene& scene);

}  // namespace furrow
