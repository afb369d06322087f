#include "app/study_file.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <tuple>

#include "app/did_you_mean.h"
#include "app/scene_file.h"
#include "app/scene_schema.h"
#include "app/text_file.h"

namespace furrow {
namespace {

// A study of more runs than this is a typo (seeds = { from = 1, to = 1e9 }).
constexpr int64_t kMostSeeds = 100000;

const std::vector<std::string> kTopKeys = {"name", "scene", "seeds", "bin_width"};
const std::vector<std::string> kTables = {"set", "axes"};

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) out += (i > 0 ? ", " : "") + items[i];
  return out;
}

// "; did you mean 'x'? " or "; ", then what is allowed.
std::string Hint(std::string_view word, const std::vector<std::string>& candidates) {
  if (std::optional<std::string> hint = DidYouMean(word, candidates)) {
    return "; did you mean '" + *hint + "'? ";
  }
  return "; ";
}

std::string Describe(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "the integer " + std::to_string(*node.value<int64_t>());
    case toml::node_type::floating_point:
      return "the number " + FormatNumber(*node.value<double>());
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::table:
      return "a table";
    default:
      return "a date/time";
  }
}

std::string Formatted(const toml::node& node) {
  std::ostringstream out;
  node.visit([&](const auto& n) { out << toml::toml_formatter(n); });
  return out.str();
}

// A scene key under [set] or [axes], before its value is looked at.
struct Leaf {
  std::string key;  // dotted scene key
  const toml::node* node = nullptr;
  toml::source_region key_at;
};

class StudyParser {
 public:
  StudyParser(const std::string& text, const std::string& path, StudyLoad* out)
      : text_(text), path_(path), out_(out) {
    std::string_view rest = text_;
    while (true) {
      const size_t end = rest.find('\n');
      lines_.push_back(rest.substr(0, end));
      if (end == std::string_view::npos) break;
      rest.remove_prefix(end + 1);
    }
  }

  void Parse(const toml::table& root, StudySpec* spec) {
    for (auto&& [key, node] : root) {
      const std::string name(key.str());
      if (name == "name") {
        ParseName(node, spec);
      } else if (name == "scene") {
        ParseScene(node, spec);
      } else if (name == "seeds") {
        ParseSeeds(node, spec);
      } else if (name == "bin_width") {
        ParseBinWidth(node, spec);
      } else if (name == "set" || name == "axes") {
        if (!node.is_table()) {
          Error(node.source(), name, "expected a table [" + name + "], got " + Describe(node));
        } else if (name == "set") {
          ParseSet(*node.as_table(), spec);
        } else {
          ParseAxes(*node.as_table(), spec);
        }
      } else {
        std::vector<std::string> all = kTopKeys;
        all.insert(all.end(), kTables.begin(), kTables.end());
        Error(key.source(), name,
              std::string(node.is_table() ? "unknown table" : "unknown key") + Hint(name, all) +
                  "allowed keys: " + Join(kTopKeys) + " and the tables [set], [axes]");
      }
    }
    for (const char* required : {"name", "scene", "seeds"}) {
      if (!root.contains(required)) {
        Error({}, required,
              std::string("missing required value; give ") +
                  (required == std::string("seeds")
                       ? "seeds = [1, 2, 3] or seeds = { from = 1, to = 50 }"
                       : std::string(required) + " = \"...\""));
      }
    }
    CheckSetAndAxesApart(*spec);
  }

 private:
  void Error(const toml::source_region& at, const std::string& key, const std::string& message) {
    SceneIssue issue;
    issue.file = path_;
    issue.line = at.begin.line > 0 ? static_cast<int>(at.begin.line) : 1;
    issue.column = at.begin.column > 0 ? static_cast<int>(at.begin.column) : 1;
    issue.key = key;
    issue.message = message;
    out_->errors.push_back(std::move(issue));
  }

  // The study file's text of a value: what the user wrote, when that is one line without a
  // comment and reads back as the same value; else toml++'s rendering of it.
  StudyValue ValueOf(const toml::node& node) const {
    const toml::source_region& at = node.source();
    StudyValue value;
    value.line = at.begin.line > 0 ? static_cast<int>(at.begin.line) : 1;
    value.column = at.begin.column > 0 ? static_cast<int>(at.begin.column) : 1;
    value.text = Formatted(node);
    if (at.begin.line != at.end.line || at.begin.line == 0 || at.begin.line > lines_.size()) {
      return value;
    }
    const std::string_view line = lines_[at.begin.line - 1];
    const size_t begin = at.begin.column - 1;
    if (at.end.column <= at.begin.column || at.end.column - 1 > line.size()) return value;
    const std::string written(line.substr(begin, at.end.column - at.begin.column));
    if (written.find('#') != std::string::npos) return value;
    try {
      const toml::table parsed = toml::parse("v = " + written);
      if (const toml::node* v = parsed.get("v"); v && Formatted(*v) == value.text) {
        value.text = written;
        value.as_written = true;
      }
    } catch (const toml::parse_error&) {
    }
    return value;
  }

  void ParseName(const toml::node& node, StudySpec* spec) {
    const std::optional<std::string_view> name = node.value<std::string_view>();
    if (!name) return Error(node.source(), "name", "expected a string, got " + Describe(node));
    const bool clean = !name->empty() && *name != "." && *name != ".." &&
                       name->find_first_not_of(
                           "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                           "0123456789._-") == std::string_view::npos;
    if (!clean) {
      return Error(node.source(), "name",
                   "\"" + std::string(*name) +
                       "\" is not allowed; a study's name names its folders: use letters, digits, "
                       "'.', '_' and '-'");
    }
    spec->name = *name;
  }

  void ParseScene(const toml::node& node, StudySpec* spec) {
    const std::optional<std::string_view> scene = node.value<std::string_view>();
    if (!scene || scene->empty()) {
      return Error(node.source(), "scene",
                   "expected the base scene's path (a non-empty string, relative to the study "
                   "file), got " +
                       Describe(node));
    }
    spec->scene = *scene;
    const std::filesystem::path base =
        (std::filesystem::path(path_).parent_path() / std::string(*scene)).lexically_normal();
    spec->scene_path = base.string();
    std::error_code ignored;
    if (std::filesystem::is_directory(base, ignored)) {
      return Error(node.source(), "scene", spec->scene_path + " is a directory, not a scene file");
    }
    std::string text;
    if (const std::string why = ReadBoundedFile(base.string(), kMaxSceneFileBytes,
                                                 "base scene " + spec->scene_path, &text);
        !why.empty()) {
      return Error(node.source(), "scene",
                   why + " (the path is relative to the study file's folder)");
    }
    spec->scene_text = text;
  }

  void ParseSeeds(const toml::node& node, StudySpec* spec) {
    const std::string usage = "seeds = [1, 2, 3] or seeds = { from = 1, to = 50 }";
    if (const toml::array* list = node.as_array()) {
      if (list->empty()) return Error(node.source(), "seeds", "no seeds; give " + usage);
      std::set<int64_t> seen;
      for (const toml::node& element : *list) {
        const std::optional<int64_t> seed = element.value_exact<int64_t>();
        if (!seed || *seed < 0) {
          Error(element.source(), "seeds", "expected an integer >= 0, got " + Describe(element));
        } else if (!seen.insert(*seed).second) {
          Error(element.source(), "seeds",
                "seed " + std::to_string(*seed) + " is listed twice; seeds must be distinct");
        } else {
          spec->seeds.push_back(static_cast<uint64_t>(*seed));
        }
      }
      if (list->size() > kMostSeeds) {
        Error(node.source(), "seeds", "more than " + std::to_string(kMostSeeds) + " seeds");
      }
      return;
    }
    const toml::table* range = node.as_table();
    if (!range)
      return Error(node.source(), "seeds", "expected " + usage + ", got " + Describe(node));
    std::optional<int64_t> bounds[2];
    const char* names[2] = {"from", "to"};
    for (auto&& [key, value] : *range) {
      const std::string name(key.str());
      const int which = name == "from" ? 0 : name == "to" ? 1 : -1;
      if (which < 0) {
        Error(key.source(), "seeds." + name,
              "unknown key" + Hint(name, {"from", "to"}) + "allowed keys: from, to (inclusive)");
        continue;
      }
      const std::optional<int64_t> seed = value.value_exact<int64_t>();
      if (!seed || *seed < 0) {
        Error(value.source(), "seeds." + name, "expected an integer >= 0, got " + Describe(value));
        continue;
      }
      bounds[which] = seed;
    }
    for (int which = 0; which < 2; ++which) {
      if (!range->contains(names[which])) {
        Error(node.source(), std::string("seeds.") + names[which],
              "missing; give seeds = { from = 1, to = 50 } (both ends included)");
      }
    }
    if (!bounds[0] || !bounds[1]) return;
    if (*bounds[0] > *bounds[1]) {
      return Error(node.source(), "seeds",
                   "from = " + std::to_string(*bounds[0]) +
                       " is above to = " + std::to_string(*bounds[1]) + "; allowed: from <= to");
    }
    if (*bounds[1] - *bounds[0] >= kMostSeeds) {
      return Error(node.source(), "seeds",
                   std::to_string(*bounds[1] - *bounds[0] + 1) + " seeds; allowed: at most " +
                       std::to_string(kMostSeeds));
    }
    for (int64_t seed = *bounds[0]; seed <= *bounds[1]; ++seed) {
      spec->seeds.push_back(static_cast<uint64_t>(seed));
    }
  }

  void ParseBinWidth(const toml::node& node, StudySpec* spec) {
    const std::optional<double> width = node.is_number() ? node.value<double>() : std::nullopt;
    if (!width) {
      return Error(node.source(), "bin_width", "expected a number (m), got " + Describe(node));
    }
    if (!std::isfinite(*width) || *width <= 0.0) {
      return Error(node.source(), "bin_width",
                   FormatNumber(*width) + " is out of range; allowed: bin_width > 0 m");
    }
    spec->bin_width = *width;
  }

  // The scene keys of [set] or [axes] (`where`), in the file's order. A key is a top-level
  // scene key or table.key, written dotted (plate.angle = ...) or under [where.table].
  std::vector<Leaf> Leaves(const toml::table& table, const std::string& where) {
    const TableSpec& top = SceneSchema().front();
    std::vector<Leaf> leaves;
    for (auto&& [key, node] : table) {
      const std::string name(key.str());
      const TableSpec* scene_table = name.empty() ? nullptr : FindSceneTable(name);
      if (scene_table && scene_table != &top) {
        if (!node.is_table()) {
          Error(node.source(), where + "." + name,
                "is a table of the scene; give its keys, e.g. " + name + "." +
                    std::string(scene_table->keys.front().name) + " = ...");
          continue;
        }
        for (auto&& [sub_key, sub_node] : *node.as_table()) {
          const std::string sub(sub_key.str());
          const std::string dotted = name + "." + sub;
          if (!scene_table->Find(sub)) {
            Error(sub_key.source(), where + "." + dotted,
                  "unknown scene key" + Hint(sub, scene_table->KeyNames()) + "allowed keys of [" +
                      name + "]: " + Join(scene_table->KeyNames()));
          } else if (sub_node.is_table()) {
            Error(sub_node.source(), where + "." + dotted, "expected a value, got a table");
          } else {
            leaves.push_back({dotted, &sub_node, sub_key.source()});
          }
        }
      } else if (top.Find(name) && !node.is_table()) {
        leaves.push_back({name, &node, key.source()});
      } else {
        std::vector<std::string> candidates = top.KeyNames();
        const std::vector<std::string> tables = SceneTableNames();
        candidates.insert(candidates.end(), tables.begin(), tables.end());
        Error(key.source(), where + "." + name,
              "not a scene key" + Hint(name, candidates) + "allowed: the scene's top-level keys " +
                  Join(top.KeyNames()) + " and its tables " + Join(tables) + " (scenes/README.md)");
      }
    }
    std::sort(leaves.begin(), leaves.end(), [](const Leaf& a, const Leaf& b) {
      return std::tie(a.key_at.begin.line, a.key_at.begin.column) <
             std::tie(b.key_at.begin.line, b.key_at.begin.column);
    });
    // The study sets these itself on every run.
    std::erase_if(leaves, [&](const Leaf& leaf) {
      if (leaf.key == "seed") {
        Error(leaf.key_at, where + ".seed",
              "the seeds come from the study's seeds = ...; remove seed from [" + where + "]");
        return true;
      }
      if (leaf.key == "name") {
        Error(leaf.key_at, where + ".name",
              "each run is named by the study (<study>/case-NNN/seed-SSSS); remove name from [" +
                  where + "]");
        return true;
      }
      return false;
    });
    return leaves;
  }

  void ParseSet(const toml::table& table, StudySpec* spec) {
    for (const Leaf& leaf : Leaves(table, "set")) {
      spec->set.push_back({leaf.key, ValueOf(*leaf.node)});
    }
  }

  void ParseAxes(const toml::table& table, StudySpec* spec) {
    for (const Leaf& leaf : Leaves(table, "axes")) {
      const std::string key = "axes." + leaf.key;
      const toml::array* values = leaf.node->as_array();
      if (!values || values->empty()) {
        Error(leaf.node->source(), key,
              "expected a non-empty array of the values to take, e.g. " + leaf.key +
                  " = [a, b, c], got " + (values ? "an empty array" : Describe(*leaf.node)));
        continue;
      }
      StudyAxis axis;
      axis.key = leaf.key;
      axis.line = leaf.key_at.begin.line > 0 ? static_cast<int>(leaf.key_at.begin.line) : 1;
      axis.column = leaf.key_at.begin.column > 0 ? static_cast<int>(leaf.key_at.begin.column) : 1;
      bool ok = true;
      for (const toml::node& element : *values) {
        StudyValue value = ValueOf(element);
        for (size_t k = 0; k < axis.values.size(); ++k) {
          // 30 and 30.0 are one angle: numbers compare as numbers, the rest as TOML text.
          const toml::node& other = *values->get(k);
          const bool same = element.is_number() && other.is_number()
                                ? *element.value<double>() == *other.value<double>()
                                : Formatted(element) == Formatted(other);
          if (same) {
            Error(element.source(), key,
                  value.text + " is listed twice (also at " + std::to_string(axis.values[k].line) +
                      ":" + std::to_string(axis.values[k].column) + "); the values must differ");
            ok = false;
          }
        }
        axis.values.push_back(std::move(value));
      }
      if (ok) spec->axes.push_back(std::move(axis));
    }
  }

  void CheckSetAndAxesApart(const StudySpec& spec) {
    for (const StudyAxis& axis : spec.axes) {
      for (const StudySetting& setting : spec.set) {
        if (setting.key != axis.key) continue;
        toml::source_region at;
        at.begin.line = static_cast<toml::source_index>(axis.line);
        at.begin.column = static_cast<toml::source_index>(axis.column);
        Error(at, "axes." + axis.key,
              "also given in [set] (line " + std::to_string(setting.value.line) +
                  "); a key is either set for every run or an axis, not both");
      }
    }
  }

  const std::string& text_;
  const std::string& path_;
  StudyLoad* out_;
  std::vector<std::string_view> lines_;
};

}  // namespace

StudyLoad ParseStudyText(const std::string& text, const std::string& path) {
  StudyLoad out;
  toml::table root;
  try {
    root = toml::parse(std::string_view(text), std::string_view(path));
  } catch (const toml::parse_error& error) {
    const auto& begin = error.source().begin;
    out.errors.push_back({path, std::max(1, static_cast<int>(begin.line)),
                          std::max(1, static_cast<int>(begin.column)), "",
                          "TOML syntax error: " + std::string(error.description())});
    return out;
  }
  StudySpec spec;
  spec.path = path;
  spec.text = text;
  StudyParser(text, path, &out).Parse(root, &spec);
  std::stable_sort(out.errors.begin(), out.errors.end(), [](const auto& a, const auto& b) {
    return std::tie(a.line, a.column) < std::tie(b.line, b.column);
  });
  if (out.errors.empty()) out.spec = std::move(spec);
  return out;
}

StudyLoad LoadStudyFile(const std::string& path) {
  std::error_code ignored;
  if (std::filesystem::is_directory(path, ignored)) {
    StudyLoad out;
    out.errors.push_back({path, 1, 1, "", "is a directory, not a study file"});
    return out;
  }
  // A study file is read with the bound of a scene file: never a device or a pipe.
  std::string text;
  if (const std::string why = ReadBoundedFile(path, kMaxSceneFileBytes, "study file", &text);
      !why.empty()) {
    StudyLoad out;
    out.errors.push_back({path, 1, 1, "", why});
    return out;
  }
  return ParseStudyText(text, path);
}

}  // namespace furrow
