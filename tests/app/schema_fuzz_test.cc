// The scene schema walked with hostile values (issue 8): for every key, values made from
// its type and its range (0, -0, negatives, 1e308, 1e-308, inf, nan, huge integers, just
// outside and just inside each end of the range, empty and 5000-character strings, arrays,
// tables, unicode, wrong types) go through parse, validate and compile; a refusal must
// name the key; an accepted value must compile into a sane model. One accepted value per
// key (an extreme of its range where there is one) then runs the tiny scene through the
// furrow binary: exit 0, 2 or 3, nothing written on 2, no NaN or infinity in forces.csv or
// summary.json on 0. The values come from the schema, so a new key is walked with no one
// remembering to add it here.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "app/render_model.h"
#include "app/scene_file.h"
#include "app/scene_schema.h"
#include "engine/model.h"
#include "tests/app/furrow_binary.h"
#include "tests/app/test_folder.h"

namespace furrow {
namespace {

namespace fs = std::filesystem;

using testing_support::kTiny;

struct Hostile {
  std::string toml;      // the value as TOML text, for --set key=value
  bool extreme = false;  // just inside an end of the key's range: a run's first choice
};

std::string Number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char text[64];
  std::snprintf(text, sizeof text, "%.17g", value);
  std::string out = text;
  // A TOML float needs a '.' or an exponent.
  if (out.find_first_of(".e") == std::string::npos) out += ".0";
  return out;
}

std::string Integer(int64_t value) { return std::to_string(value); }

// "text" as a TOML string (appended piece by piece: GCC 12 warns falsely on "\"" + s).
std::string Quoted(std::string_view text) {
  std::string out(1, '"');
  out.append(text);
  out.push_back('"');
  return out;
}

// Values of every type but the key's own, and of its own type at its limits.
std::vector<Hostile> WrongTypes() {
  return {{"\"\""},
          {"\"" + std::string(5000, 'x') + "\""},
          {"\"ünïcødé ✓ 中文\""},
          {"\"a\\nb\""},
          {"\"\\u0000\""},
          {"true"},
          {"[1, 2]"},
          {"[]"},
          {"[[\"a\"]]"},
          {"{ a = 1 }"},
          {"1979-05-27T07:32:00Z"}};
}

// The ends of a range, in the file's units: just outside (refused) and just inside.
void RangeEnds(const ValueRange& range, bool integer, std::vector<Hostile>* out) {
  auto add = [&](double value, bool inside) {
    if (!std::isfinite(value)) return;
    if (integer) {
      if (std::fabs(value) > 9e18) return;
      out->push_back({Integer(int64_t(value)), inside});
    } else {
      out->push_back({Number(value), inside});
    }
  };
  if (std::isfinite(range.min)) {
    const double step_down = integer ? range.min - 1 : std::nextafter(range.min, -INFINITY);
    const double step_up = integer ? range.min + 1 : std::nextafter(range.min, INFINITY);
    add(range.min_open ? range.min : step_down, false);
    add(range.min_open ? step_up : range.min, true);
  }
  if (std::isfinite(range.max)) {
    const double step_down = integer ? range.max - 1 : std::nextafter(range.max, -INFINITY);
    const double step_up = integer ? range.max + 1 : std::nextafter(range.max, INFINITY);
    add(range.max_open ? range.max : step_up, false);
    add(range.max_open ? step_down : range.max, true);
  }
}

std::vector<Hostile> HostileValues(const KeySpec& key) {
  std::vector<Hostile> values = WrongTypes();
  std::visit(
      [&](auto field) {
        using F = decltype(field);
        Scene defaults;
        if constexpr (std::is_same_v<F, DoubleField>) {
          for (const char* v : {"0", "-0.0", "-1", "1e308", "-1e308", "1e-308", "inf", "-inf",
                                "nan", "9223372036854775807", "-9223372036854775808",
                                "99999999999999999999", "1e999", "0x10"}) {
            values.push_back({v});
          }
          const double d = field(defaults) / key.scale;
          // The default and values a little either side of it, for a key whose range has
          // an open end.
          if (d > 0) {
            for (double f : {10.0, 0.1}) values.push_back({Number(d * f)});
          }
          RangeEnds(key.range, false, &values);
        } else if constexpr (std::is_same_v<F, IntField> || std::is_same_v<F, Uint64Field>) {
          for (const char* v : {"0", "-0", "-1", "1.5", "2147483648", "9223372036854775807",
                                "-9223372036854775808", "99999999999999999999"}) {
            values.push_back({v});
          }
          RangeEnds(key.range, true, &values);
        } else if constexpr (std::is_same_v<F, BoolField>) {
          values.push_back({"false"});
          values.push_back({"0"});
          values.push_back({"\"true\""});
        } else if constexpr (std::is_same_v<F, StringField>) {
          for (std::string_view choice : key.choices) {
            values.push_back({Quoted(choice)});
            values.push_back({Quoted(std::string(choice) + "x")});
          }
          values.push_back({"\"../../escape\""});
          values.push_back({"1"});
        } else if constexpr (std::is_same_v<F, StringListField>) {
          std::string all = "[";
          for (std::string_view choice : key.choices) {
            values.push_back({std::string("[") + Quoted(choice) + "]"});
            if (all.size() > 1) all += ", ";
            all += Quoted(choice);
          }
          values.push_back({all + "]", true});
          values.push_back({"[\"bogus\"]"});
          if (!key.choices.empty()) {
            const std::string c = Quoted(key.choices.front());
            values.push_back({std::string("[") + c + ", " + c + "]"});
          }
          values.push_back({"[1]"});
          values.push_back({"\"x\""});
        } else if constexpr (std::is_same_v<F, IntPairField>) {
          std::vector<Hostile> first, second;
          RangeEnds(key.range, true, &first);
          RangeEnds(key.range2, true, &second);
          for (size_t k = 0; k < first.size() && k < second.size(); ++k) {
            values.push_back({"[" + first[k].toml + ", " + second[k].toml + "]",
                              first[k].extreme && second[k].extreme});
          }
          values.push_back({"[1]"});
          values.push_back({"[1, 2, 3]"});
          values.push_back({"[1.5, 2]"});
          values.push_back({"[-9223372036854775808, 9223372036854775807]"});
          values.push_back({"[641, 361]"});
        }
      },
      key.field);
  return values;
}

std::string Dotted(const TableSpec& table, const KeySpec& key) {
  return table.name.empty() ? std::string(key.name)
                            : std::string(table.name) + "." + std::string(key.name);
}

using testing_support::ReadText;

// A number a file should never hold: "nan", "inf", "NaN", "Infinity" as a token.
bool HoldsNonFinite(const std::string& text) {
  for (const char* bad : {"nan", "inf", "NaN", "Infinity"}) {
    for (size_t at = text.find(bad); at != std::string::npos; at = text.find(bad, at + 1)) {
      const bool word_before = at > 0 && std::isalpha(static_cast<unsigned char>(text[at - 1]));
      const size_t end = at + std::strlen(bad);
      const bool word_after =
          end < text.size() && std::isalpha(static_cast<unsigned char>(text[end]));
      if (!word_before && !word_after) return true;
    }
  }
  return false;
}

// The comment lines of forces.csv describe the columns in words; the numbers follow.
std::string CsvNumbers(const std::string& csv) {
  std::string out;
  std::istringstream in(csv);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] != '#') out += line + "\n";
  }
  return out;
}

// What a run of the scene costs: grains times all its steps (settle, re-seat, relax, plow).
double GrainSteps(const Scene& scene) {
  const Model m = CompileModel(scene);
  return double(m.bed.grain_count) * (double(m.plan.settle_steps_max) + 1.0 / m.dt +
                                      double(m.plan.relax_steps) + double(m.plan.plow_steps));
}

// A run of the tiny scene is ~1e7 grain-steps; the sample runs stay within this.
constexpr double kRunBudget = 2e8;

class SchemaFuzzTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("furrow_schema_fuzz_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ifstream in(kTiny);
    std::ostringstream text;
    text << in.rdbuf();
    tiny_ = text.str();
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_;
  std::string tiny_;
};

// Parse, validate and compile, in process, every hostile value of every key.
TEST_F(SchemaFuzzTest, EveryKeyTakesHostileValuesAndRefusalsNameIt) {
  int walked = 0, refused = 0;
  for (const TableSpec& table : SceneSchema()) {
    for (const KeySpec& key : table.keys) {
      const std::string name = Dotted(table, key);
      for (const Hostile& value : HostileValues(key)) {
        ++walked;
        const std::string set = name + "=" + value.toml;
        const SceneLoad load = ParseSceneText(tiny_, "tiny.toml", {set});
        if (!load.scene) {
          ++refused;
          ASSERT_FALSE(load.errors.empty()) << set;
          bool named = false;
          std::string all;
          for (const SceneIssue& e : load.errors) {
            named = named || e.key == name;
            all += e.Format().substr(0, 400) + "\n";
          }
          EXPECT_TRUE(named) << set.substr(0, 200) << " was refused, but not at " << name << ":\n"
                             << all;
          continue;
        }
        const Model model = CompileModel(*load.scene);
        const RenderModel render = CompileRender(*load.scene);
        EXPECT_TRUE(model.dt > 0.0 && std::isfinite(model.dt)) << set;
        EXPECT_GE(model.plan.plow_steps, 1) << set;
        EXPECT_LE(model.plan.plow_steps, int64_t(1e9)) << set;
        EXPECT_GE(model.plan.log_every, 1) << set;
        EXPECT_LE(model.plan.log_every, model.plan.plow_steps) << set;
        EXPECT_GE(model.plan.settle_steps_max, model.plan.settle_steps_min) << set;
        EXPECT_GE(model.bed.grain_count, 1) << set;
        EXPECT_TRUE(std::isfinite(model.critical_dt) && model.critical_dt > 0.0) << set;
        if (render.enabled) {
          EXPECT_GE(render.video_fps, 1.0) << set;
        }
      }
    }
  }
  EXPECT_GT(walked, 500);
  EXPECT_GT(refused, walked / 2);
}

// One accepted value per key (an extreme of its range where there is one) runs for real,
// two runs at a time.
TEST_F(SchemaFuzzTest, OneExtremeOfEveryKeyRunsThroughTheBinary) {
  struct Sample {
    std::string key;
    std::vector<std::string> overrides;
  };
  std::vector<Sample> samples;
  for (const TableSpec& table : SceneSchema()) {
    for (const KeySpec& key : table.keys) {
      const std::string name = Dotted(table, key);
      std::vector<std::string> base = {"plate.travel=0.002",
                                       "bed.cache_dir=\"" + (dir_ / "cache").string() + "\""};
      // A key of a table that draws or analyses runs with its table switched on.
      if (table.name == "render") {
        base.push_back("render.enabled=true");
        base.push_back("render.video=false");
      }
      if (table.name == "analysis") {
        base.push_back("analysis.fields=[\"density\", \"inertial_number\"]");
        base.push_back("analysis.shear_band=true");
        base.push_back("analysis.pile=true");
      }
      std::erase_if(base, [&](const std::string& s) { return s.rfind(name + "=", 0) == 0; });
      // The cheapest accepted extreme, or the cheapest accepted value when every extreme
      // is a run of hours (a key may be legal at one end and cost a day there).
      std::vector<std::string> chosen;
      double cost = INFINITY;
      bool extreme = false;
      for (const Hostile& value : HostileValues(key)) {
        std::vector<std::string> trial = base;
        trial.push_back(name + "=" + value.toml);
        const SceneLoad load = ParseSceneText(tiny_, "tiny.toml", trial);
        if (!load.scene) continue;
        const double c = GrainSteps(*load.scene);
        const bool affordable = c <= kRunBudget;
        const bool better = chosen.empty() ||
                            (value.extreme && affordable && (!extreme || c < cost)) ||
                            (!(extreme && cost <= kRunBudget) && c < cost);
        if (better) {
          chosen = trial;
          cost = c;
          extreme = value.extreme && affordable;
        }
      }
      if (!chosen.empty()) samples.push_back({name, chosen});
    }
  }
  EXPECT_GT(samples.size(), 40u);

  std::vector<binary_test::BinaryResult> results(samples.size());
  const auto run = [&](size_t k) {
    std::vector<std::string> args = {"run", kTiny, "-q", "-o",
                                     (dir_ / ("run_" + std::to_string(k))).string()};
    for (const std::string& o : samples[k].overrides) {
      args.push_back("--set");
      args.push_back(o);
    }
    results[k] = binary_test::RunFurrow(args, 120);
  };
  // The first run settles the shared bed alone; the others mostly find it in the cache.
  std::atomic<size_t> next{1};
  const auto worker = [&] {
    for (size_t k = next++; k < samples.size(); k = next++) run(k);
  };
  if (!samples.empty()) run(0);
  std::thread second(worker);
  worker();
  second.join();

  for (size_t k = 0; k < samples.size(); ++k) {
    const binary_test::BinaryResult& r = results[k];
    const fs::path out = dir_ / ("run_" + std::to_string(k));
    const std::string what = samples[k].overrides.back().substr(0, 200);
    EXPECT_FALSE(r.timed_out) << what;
    EXPECT_TRUE(r.code == 0 || r.code == 2 || r.code == 3)
        << what << ": exit " << r.code << " signal " << r.signal << "\n"
        << r.output;
    if (r.code == 2) {
      EXPECT_FALSE(fs::exists(out)) << what << ": exit 2 wrote " << out;
    }
    if (r.code == 0) {
      const std::string summary = ReadText(out / "summary.json");
      EXPECT_FALSE(summary.empty()) << what;
      EXPECT_FALSE(HoldsNonFinite(CsvNumbers(ReadText(out / "forces.csv")))) << what;
      EXPECT_FALSE(HoldsNonFinite(summary)) << what;
    }
  }
}

}  // namespace
}  // namespace furrow
