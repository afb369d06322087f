#include "app/study_plan.h"

#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <map>
#include <sstream>
#include <tuple>

#include "app/bed_cache.h"
#include "app/scene_schema.h"
#include "engine/fnv1a.h"
#include "engine/model.h"

namespace furrow {
namespace {

// The "--set" that ParseSceneText names in the issues of its overrides.
constexpr char kOverrideSource[] = "--set";

std::string Hex(uint64_t value) {
  char text[24];
  std::snprintf(text, sizeof(text), "%016llx", static_cast<unsigned long long>(value));
  return text;
}

std::string Padded(uint64_t value, size_t width) {
  std::string digits = std::to_string(value);
  if (digits.size() < width) digits.insert(0, width - digits.size(), '0');
  return digits;
}

std::string QuoteToml(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// Puts every value of `source` into `target`, into the tables both have (as --set does).
void MergeTable(toml::table& source, toml::table& target) {
  for (auto&& [key, node] : source) {
    toml::node* existing = target.get(key.str());
    if (node.is_table() && existing && existing->is_table()) {
      MergeTable(*node.as_table(), *existing->as_table());
    } else {
      target.insert_or_assign(key, std::move(node));
    }
  }
}

// Where a study value came from, to point an issue of a generated scene back at it.
struct ValueSource {
  std::string study_key;  // "set.plate.travel", "axes.plate.angle"
  const StudyValue* value = nullptr;
};

// One problem found in the generated scenes, and the cases that have it.
struct CollectedIssue {
  SceneIssue issue;
  std::vector<int> cases;
};

class IssueCollector {
 public:
  explicit IssueCollector(const StudySpec& spec) : spec_(spec) {}

  void Add(const SceneIssue& raw, int case_index,
           const std::map<std::string, ValueSource>& sources) {
    SceneIssue issue = raw;
    if (raw.file == kOverrideSource) {
      auto it = sources.find(raw.key);
      if (it != sources.end()) {
        const StudyValue& value = *it->second.value;
        issue.file = spec_.path;
        issue.key = it->second.study_key;
        issue.line = value.line;
        issue.column = value.column;
        // Columns of "--set key=value" count from the key; the value starts after '='.
        const int offset = raw.column - static_cast<int>(raw.key.size()) - 2;
        if (value.as_written && offset > 0 && offset < static_cast<int>(value.text.size())) {
          issue.column += offset;
        }
      }
    }
    const std::string text = issue.Format();
    auto [it, fresh] = index_.try_emplace(text, issues_.size());
    if (fresh) issues_.push_back({issue, {}});
    std::vector<int>& cases = issues_[it->second].cases;
    const auto at = std::lower_bound(cases.begin(), cases.end(), case_index);
    if (at == cases.end() || *at != case_index) cases.insert(at, case_index);
  }

  // The issues, each naming the cases it affects, the study file's first.
  std::vector<SceneIssue> Issues(const std::vector<StudyCase>& cases) const {
    std::vector<SceneIssue> out;
    for (const CollectedIssue& collected : issues_) {
      SceneIssue issue = collected.issue;
      if (cases.size() > 1) issue.message += " (" + CaseNote(collected.cases, cases) + ")";
      out.push_back(std::move(issue));
    }
    std::stable_sort(out.begin(), out.end(), [&](const SceneIssue& a, const SceneIssue& b) {
      return std::tuple(a.file != spec_.path, a.line, a.column) <
             std::tuple(b.file != spec_.path, b.line, b.column);
    });
    return out;
  }

 private:
  static std::string CaseNote(const std::vector<int>& which, const std::vector<StudyCase>& cases) {
    if (which.size() == cases.size()) return "every case";
    constexpr size_t kNamed = 3;
    std::string note = which.size() == 1 ? "" : std::to_string(which.size()) + " cases: ";
    for (size_t k = 0; k < which.size() && k < kNamed; ++k) {
      note += (k > 0 ? "; " : "") + cases[which[k]].dir + ": " + cases[which[k]].label;
    }
    if (which.size() > kNamed) note += "; and " + std::to_string(which.size() - kNamed) + " more";
    return note;
  }

  const StudySpec& spec_;
  std::map<std::string, size_t> index_;  // formatted issue -> position in issues_
  std::vector<CollectedIssue> issues_;
};

// The cases: every combination of the axes' values, the last axis varying fastest.
std::vector<StudyCase> ExpandCases(const StudySpec& spec) {
  size_t count = 1;
  for (const StudyAxis& axis : spec.axes) count *= axis.values.size();
  const size_t width = std::max<size_t>(3, std::to_string(count > 0 ? count - 1 : 0).size());
  std::vector<StudyCase> cases(count);
  for (size_t c = 0; c < count; ++c) {
    StudyCase& out = cases[c];
    out.index = static_cast<int>(c);
    out.dir = "case-" + Padded(c, width);
    size_t rest = c;
    std::vector<size_t> pick(spec.axes.size());
    for (size_t a = spec.axes.size(); a-- > 0;) {
      pick[a] = rest % spec.axes[a].values.size();
      rest /= spec.axes[a].values.size();
    }
    for (size_t a = 0; a < spec.axes.size(); ++a) {
      const std::string& text = spec.axes[a].values[pick[a]].text;
      out.values.push_back(text);
      out.label += (a > 0 ? " " : "") + spec.axes[a].key + "=" + text;
    }
    if (spec.axes.empty()) out.label = "base";
  }
  return cases;
}

}  // namespace

std::string StudyHash(const StudySpec& spec) {
  std::string text = "furrow study\nversion " + std::string(FURROW_VERSION) + "\n";
  text += spec.text;
  text += "\n\x1e base scene\n";
  text += spec.scene_text;
  return Hex(Fnv1a64(text));
}

std::string GenerateSceneText(const std::string& base_text,
                              const std::vector<std::pair<std::string, std::string>>& values,
                              const std::vector<std::string>& header) {
  toml::table root = toml::parse(base_text);
  for (const auto& [key, text] : values) {
    toml::table doc = toml::parse(key + " = " + text);
    // The time step is given one way: setting either replaces the other (as --set does).
    if (const toml::table* time = doc["time"].as_table()) {
      if (toml::table* base_time = root["time"].as_table()) {
        if (time->contains("dt")) base_time->erase("dt_fraction");
        if (time->contains("dt_fraction")) base_time->erase("dt");
      }
    }
    MergeTable(doc, root);
  }
  std::ostringstream out;
  for (const std::string& line : header) out << "#" << (line.empty() ? "" : " ") << line << "\n";
  out << toml::toml_formatter(root) << "\n";
  return out.str();
}

StudyPlanResult PlanStudy(const StudySpec& spec) {
  StudyPlanResult result;
  StudyPlan plan;
  plan.name = spec.name;
  plan.study_hash = StudyHash(spec);
  plan.seeds = spec.seeds;
  plan.bin_width = spec.bin_width;
  for (const StudyAxis& axis : spec.axes) plan.axes.push_back(axis.key);
  plan.cases = ExpandCases(spec);

  uint64_t largest_seed = 0;
  for (uint64_t seed : spec.seeds) largest_seed = std::max(largest_seed, seed);
  const size_t seed_width = std::max<size_t>(4, std::to_string(largest_seed).size());

  IssueCollector errors(spec), warnings(spec);
  std::vector<bool> case_known(plan.cases.size(), false);
  for (uint64_t seed : spec.seeds) {
    for (StudyCase& c : plan.cases) {
      StudyRun run;
      run.case_index = c.index;
      run.seed = seed;
      run.path = "runs/" + c.dir + "/seed-" + Padded(seed, seed_width);
      const std::string run_name = spec.name + "/" + c.dir + "/seed-" + Padded(seed, seed_width);

      // The run's values: [set], then the case's axis values, then the seed and the name.
      std::vector<std::pair<std::string, std::string>> values;
      std::map<std::string, ValueSource> sources;
      for (const StudySetting& s : spec.set) {
        values.emplace_back(s.key, s.value.text);
        sources[s.key] = {"set." + s.key, &s.value};
      }
      size_t rest = static_cast<size_t>(c.index);
      std::vector<size_t> pick(spec.axes.size());
      for (size_t a = spec.axes.size(); a-- > 0;) {
        pick[a] = rest % spec.axes[a].values.size();
        rest /= spec.axes[a].values.size();
      }
      for (size_t a = 0; a < spec.axes.size(); ++a) {
        const StudyValue& value = spec.axes[a].values[pick[a]];
        values.emplace_back(spec.axes[a].key, value.text);
        sources[spec.axes[a].key] = {"axes." + spec.axes[a].key, &value};
      }
      values.emplace_back("seed", std::to_string(seed));
      values.emplace_back("name", QuoteToml(run_name));

      // The base scene with these values, as `furrow run BASE --set ...` would check it.
      std::vector<std::string> overrides;
      for (const auto& [key, text] : values) overrides.push_back(key + "=" + text);
      const SceneLoad checked = ParseSceneText(spec.scene_text, spec.scene_path, overrides);
      for (const SceneIssue& e : checked.errors) errors.Add(e, c.index, sources);
      for (const SceneIssue& w : checked.warnings) warnings.Add(w, c.index, sources);
      if (!checked.scene) continue;

      // The file the run runs: the same scene, written whole.
      std::vector<std::string> header = {"Generated by `furrow study` (study " + spec.name + ", " +
                                             c.dir + ", seed " + std::to_string(seed) +
                                             "): the base scene",
                                         spec.scene + " with these values set:"};
      for (const auto& [key, text] : values) header.push_back("  " + key + " = " + text);
      header.push_back("toml++ prints numbers with 17 significant digits: they read back exact.");
      run.scene_text = GenerateSceneText(spec.scene_text, values, header);
      const SceneLoad generated = ParseSceneText(run.scene_text, run.path + "/scene.toml");
      if (!generated.scene || SceneSettings(*generated.scene) != SceneSettings(*checked.scene)) {
        SceneIssue issue{spec.path, 1, 1, "",
                         "furrow cannot write the scene of " + run.path +
                             " so that it reads back the same (a bug: please report it)"};
        if (!generated.errors.empty()) issue.message += ": " + generated.errors.front().Format();
        errors.Add(issue, c.index, {});
        continue;
      }
      run.scene_hash = Hex(Fnv1a64(run.scene_text));
      run.threads = generated.scene->threads;
      const std::string cache =
          generated.scene->bed.cache ? BedCacheDir(CompileModel(*generated.scene)) : "";
      if (!cache.empty()) {
        run.bed_key = BedCacheKey(*generated.scene);
        run.bed_path = BedCachePath(cache, run.bed_key);
      }
      if (!case_known[c.index]) {
        case_known[c.index] = true;
        c.travel = generated.scene->plate.travel;
        c.windows = generated.scene->output.windows;
        c.angle = generated.scene->plate.angle;
      }
      plan.runs.push_back(std::move(run));
    }
  }
  result.errors = errors.Issues(plan.cases);
  result.warnings = warnings.Issues(plan.cases);
  if (result.errors.empty()) result.plan = std::move(plan);
  return result;
}

std::optional<Shard> ParseShard(const std::string& text, std::string* error) {
  const size_t slash = text.find('/');
  Shard shard;
  const char* end = text.data() + text.size();
  const bool parsed =
      slash != std::string::npos &&
      std::from_chars(text.data(), text.data() + slash, shard.index).ptr == text.data() + slash &&
      std::from_chars(text.data() + slash + 1, end, shard.count).ptr == end && slash > 0 &&
      slash + 1 < text.size();
  if (!parsed || shard.count < 1 || shard.index < 0 || shard.index >= shard.count) {
    *error = "--shard " + text + ": expected K/N with 0 <= K < N (K counts from 0), e.g. 0/4";
    return std::nullopt;
  }
  return shard;
}

std::pair<size_t, size_t> ShardRange(size_t runs, Shard shard) {
  // floor(k R / N); k R stays far below 2^64 for any study (R <= 1e5 seeds x the cases).
  const auto cut = [&](int k) {
    return runs * static_cast<size_t>(k) / static_cast<size_t>(shard.count);
  };
  return {cut(shard.index), cut(shard.index + 1)};
}

}  // namespace furrow
