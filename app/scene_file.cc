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
#include "app/quality_presets.h"
#include "app/scene_schema.h"
#include "app/scene_validator.h"
#include "app/text_file.h"
#include "app/toml_guard.h"
#include "app/travel_spans.h"

namespace furrow {

namespace {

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

// A value in a message: control characters escaped, and cut after 60 characters, so that
// a hostile string neither breaks the line nor floods the terminal.
std::string Printable(std::string_view text) {
  constexpr size_t kLongest = 60;
  std::string out;
  for (size_t i = 0; i < text.size() && i < kLongest; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 || c == 0x7f) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", c);
      out += escaped;
    } else {
      out += static_cast<char>(c);
    }
  }
  if (text.size() > kLongest) out += "... (" + std::to_string(text.size()) + " characters)";
  return out;
}

// A number a file gives as an integer or a float; integers too large for a double's
// 53 bits are rounded, never lost (toml++'s value<double>() refuses them).
double NumberOf(const toml::node& node) {
  if (const auto* integer = node.as_integer()) return static_cast<double>(integer->get());
  return node.as_floating_point()->get();
}

}  // namespace

void SceneValidator::ValidateRoot(const toml::table& root, Scene* scene) {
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
              "expected a table ([" + name + "] with keys " + Join(table->KeyNames()) + "), got " +
                  DescribeNode(node));
        for (const KeySpec& k : table->keys) bad_.insert(Dotted(name, k.name));
        tables_[name] = At(node.source());  // reported once, not again as missing keys
      }
    } else if (node.is_table()) {
      Error(At(key.source()), Printable(name),
            "unknown table" + Suggestion(name, SceneTableNames(), "tables", '\''));
    } else {
      Error(At(key.source()), Printable(name),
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
  ApplyQuality(scene);
}

void SceneValidator::ApplyQuality(Scene* scene) {
  const auto quality = given_.find("quality");
  if (quality == given_.end() || bad_.count("quality")) return;
  const QualityPreset* preset = FindQualityPreset(scene->quality);
  if (!preset) return;  // the schema's choices and the presets are the same list (a test)
  // Whatever the file gives wins; a time step given either way replaces the preset's.
  const bool step_given = given_.count("time.dt") || given_.count("time.dt_fraction");
  for (const PresetValue& value : preset->values) {
    const std::string key(value.key);
    if (given_.count(key) || (key.starts_with("time.dt") && step_given)) continue;
    value.set(*scene);
    given_[key] = quality->second;  // a check that blames the key points at `quality`
    from_preset_.insert(key);
    quality_ = preset->name;
  }
}

Position SceneValidator::At(const toml::source_region& region) const {
  Position p;
  p.file = region.path ? *region.path : source_name_;
  p.line = region.begin.line > 0 ? static_cast<int>(region.begin.line) : 1;
  p.column = region.begin.column > 0 ? static_cast<int>(region.begin.column) : 1;
  return p;
}

void SceneValidator::Report(const Position& at, const std::string& key, const std::string& message,
                            bool warning) {
  SceneIssue issue{at.file, at.line, at.column, key, message, warning};
  // A value the preset set is the preset's problem: said at `quality`, with the way out.
  if (from_preset_.count(key)) {
    std::string_view text;
    for (const PresetValue& v : FindQualityPreset(quality_)->values) {
      if (v.key == key) text = v.text;
    }
    issue.key = "quality";
    issue.message = "\"" + quality_ + "\" sets " + key + " = " + std::string(text) + ": " +
                    message + " (give " + key + " in the scene to override the preset)";
  }
  (warning ? out_->warnings : out_->errors).push_back(std::move(issue));
}

void SceneValidator::ValidateTable(const TableSpec& spec, const toml::table& table, Scene* scene) {
  for (auto&& [key, node] : table) {
    const std::string name(key.str());
    const std::string dotted = Dotted(spec.name, name);
    if (const KeySpec* k = spec.Find(name)) {
      ValidateValue(*k, dotted, node, scene);
    } else {
      Error(At(key.source()), Printable(dotted),
            std::string(node.is_table() ? "unknown table" : "unknown key") +
                Suggestion(name, spec.KeyNames(), "keys", '\'') + OtherTableHint(name, spec.name));
    }
  }
  CheckRequired(spec, At(table.source()));
}

void SceneValidator::CheckRequired(const TableSpec& spec, const Position& at) {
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

void SceneValidator::TypeError(const KeySpec& spec, const std::string& dotted,
                               const toml::node& node) {
  std::string message = "expected " + ExpectedType(spec) + ", got " + DescribeNode(node);
  if (node.is_floating_point() && !std::holds_alternative<DoubleField>(spec.field)) {
    message += " (write integers without a decimal point)";
  }
  Error(At(node.source()), dotted, message);
}

void SceneValidator::RangeError(const KeySpec& spec, const std::string& dotted,
                                const toml::node& node) {
  Error(At(node.source()), dotted,
        ValueText(node) + " is out of range; allowed: " + DescribeAllowed(spec) +
            (spec.range_reason.empty() ? "" : " (" + std::string(spec.range_reason) + ")"));
}

bool SceneValidator::CheckChoice(const KeySpec& spec, const std::string& dotted,
                                 const toml::node& node, const std::string& value) {
  if (std::find(spec.choices.begin(), spec.choices.end(), value) != spec.choices.end()) {
    return true;
  }
  const std::vector<std::string> allowed(spec.choices.begin(), spec.choices.end());
  Error(At(node.source()), dotted,
        "\"" + Printable(value) + "\" is not allowed" + Suggestion(value, allowed, "values", '"'));
  return false;
}

// One value of a known key: type, range or choice, then into the Scene.
void SceneValidator::ValidateValue(const KeySpec& spec, const std::string& dotted,
                                   const toml::node& node, Scene* scene) {
  given_[dotted] = At(node.source());
  const bool ok = std::visit(
      [&](auto field) -> bool {
        using F = decltype(field);
        if constexpr (std::is_same_v<F, DoubleField>) {
          return ValidateNumber(spec, dotted, node, &field(*scene));
        } else if constexpr (std::is_same_v<F, IntField> || std::is_same_v<F, Uint64Field>) {
          if (!node.is_integer()) return TypeError(spec, dotted, node), false;
          const int64_t value = node.as_integer()->get();
          if (!spec.range.Contains(static_cast<double>(value))) {
            return RangeError(spec, dotted, node), false;
          }
          if (std::is_same_v<F, IntField> && (value > INT_MAX || value < INT_MIN)) {
            Error(At(node.source()), dotted,
                  ValueText(node) + " is too large; allowed: " + DescribeAllowed(spec) +
                      " and <= " + std::to_string(INT_MAX));
            return false;
          }
          field(*scene) = static_cast<std::remove_reference_t<decltype(field(*scene))>>(value);
          return true;
        } else if constexpr (std::is_same_v<F, BoolField>) {
          if (!node.is_boolean()) return TypeError(spec, dotted, node), false;
          field(*scene) = node.as_boolean()->get();
          return true;
        } else if constexpr (std::is_same_v<F, StringField>) {
          return ValidateString(spec, dotted, node, &field(*scene));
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

bool SceneValidator::ValidateNumber(const KeySpec& spec, const std::string& dotted,
                                    const toml::node& node, double* target) {
  if (!node.is_number()) return TypeError(spec, dotted, node), false;
  const double value = NumberOf(node);
  if (!std::isfinite(value) || !spec.range.Contains(value)) {
    return RangeError(spec, dotted, node), false;
  }
  *target = value * spec.scale;
  return true;
}

bool SceneValidator::ValidateString(const KeySpec& spec, const std::string& dotted,
                                    const toml::node& node, std::string* target) {
  if (!node.is_string()) return TypeError(spec, dotted, node), false;
  const std::string value(node.as_string()->get());
  if (spec.required && value.empty()) {
    Error(At(node.source()), dotted, "must not be empty");
    return false;
  }
  if (spec.path) {
    const auto control = std::find_if(value.begin(), value.end(), [](char c) {
      return static_cast<unsigned char>(c) < 0x20 || c == 0x7f;
    });
    if (control != value.end()) {
      Error(At(node.source()), dotted,
            "\"" + Printable(value) +
                "\" holds a control character; a file or folder name must not (a NUL would "
                "cut the path short)");
      return false;
    }
  }
  if (!spec.choices.empty() && !CheckChoice(spec, dotted, node, value)) return false;
  *target = value;
  return true;
}

bool SceneValidator::ValidateStringList(const KeySpec& spec, const std::string& dotted,
                                        const toml::node& node, std::vector<std::string>& target) {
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
    const std::string value(element.as_string()->get());
    if (!CheckChoice(spec, dotted, element, value)) {
      ok = false;
    } else if (std::find(values.begin(), values.end(), value) != values.end()) {
      Error(At(element.source()), dotted, "\"" + Printable(value) + "\" is listed twice");
      ok = false;
    } else {
      values.push_back(value);
    }
  }
  if (ok) target = values;
  return ok;
}

bool SceneValidator::ValidateIntPair(const KeySpec& spec, const std::string& dotted,
                                     const toml::node& node, int* first, int* second) {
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
    const int64_t value = element.as_integer()->get();
    if (!range[i]->Contains(static_cast<double>(value))) {
      Error(At(element.source()), dotted,
            name[i] + " " + std::to_string(value) +
                " is out of range; allowed: " + DescribeAllowed(spec) +
                (spec.range_reason.empty() ? "" : " (" + std::string(spec.range_reason) + ")"));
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

void SceneValidator::CheckTimeStepChoice(Scene* scene) {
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

namespace {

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
    // A bare word is taken as a string: --set name=trial rather than --set 'name="trial"'.
    // Not a number TOML refuses (99999999999999999999, 1e999): its own error says why.
    const bool number_like = value.find_first_not_of("0123456789+-.eE_") == std::string::npos;
    const bool bare_word = !number_like && value.find_first_of("\"'[]{}#\n") == std::string::npos;
    const std::string quoted = text.substr(0, equals + 1) + QuoteTomlString(value);
    std::string error;
    int error_column = 1;
    toml::table doc;
    if (const std::optional<TextPosition> at = NonAsciiOutsideStrings(text)) {
      error = "a non-ASCII character outside a string";  // never given to toml++ (toml_guard.h)
      error_column = at->column;
    } else {
      try {
        doc = toml::parse(std::string_view(text), std::string_view(kOverrideSource));
      } catch (const toml::parse_error& e) {
        error = std::string(e.description());
        error_column = std::max(1, static_cast<int>(e.source().begin.column));
      }
    }
    if (!error.empty() && bare_word && !NonAsciiOutsideStrings(quoted)) {
      try {
        doc = toml::parse(std::string_view(quoted), std::string_view(kOverrideSource));
        error.clear();
      } catch (const toml::parse_error&) {
      }
    }
    if (!error.empty()) {
      errors->push_back({kOverrideSource, 1, error_column, key,
                         error + "; the value must be TOML, e.g. 45, true, \"text\" or "
                                 "[\"a\", \"b\"]"});
      continue;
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
  if (const std::optional<TextPosition> at = NonAsciiOutsideStrings(text)) {
    out.errors.push_back({source_name, at->line, at->column, "",
                          "TOML syntax error: a non-ASCII character outside a string or a "
                          "comment (keys are ASCII; quote the key or the value)"});
    return out;
  }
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
  // Scene files are read whole and with a bound: a device (/dev/zero), a pipe or a huge
  // file is refused before a byte of it is read.
  std::string text;
  if (const std::string why = ReadBoundedFile(path, kMaxSceneFileBytes, "scene file", &text);
      !why.empty()) {
    SceneLoad out;
    out.errors.push_back({path, 1, 1, "", why});
    return out;
  }
  return ParseSceneText(text, path, overrides);
}

}  // namespace furrow
