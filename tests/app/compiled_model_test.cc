// Every key of the scene schema does something: set to a value other than its default,
// it changes the compiled Model or RenderModel (what every later stage reads). A key
// that reached neither would be a setting that does nothing.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

#include "app/render_model.h"
#include "app/scene_file.h"
#include "app/scene_schema.h"
#include "engine/model.h"

namespace furrow {
namespace {

const char kScene[] = R"(name = "keys"
[plate]
angle = 60
depth = 0.08
speed = 0.1
)";

struct Compiled {
  Model model;
  RenderModel render;
  bool operator==(const Compiled&) const = default;
};

std::optional<Compiled> CompileWith(const std::vector<std::string>& overrides) {
  const SceneLoad load = ParseSceneText(kScene, "keys.toml", overrides);
  if (!load.scene) return std::nullopt;
  return Compiled{CompileModel(*load.scene), CompileRender(*load.scene)};
}

std::string Number(double v) { return FormatNumber(v); }

// `text` between `open` and `close` (appended piecewise: GCC 12 warns falsely, with
// -Wrestrict, on "literal" + std::string here).
std::string Wrapped(std::string_view open, std::string_view text, std::string_view close) {
  std::string out(open);
  out += text;
  out += close;
  return out;
}

// Values other than the default to try, in the file's units, from the key's type, range
// and choices; the first that the scene accepts is used.
std::vector<std::string> Candidates(const KeySpec& key, const Scene& defaults) {
  Scene scene = defaults;
  return std::visit(
      [&](auto field) -> std::vector<std::string> {
        using F = decltype(field);
        if constexpr (std::is_same_v<F, DoubleField>) {
          const double d = field(scene) / key.scale;
          std::vector<std::string> out;
          for (double v : {d * 0.9, d * 1.1, d * 0.5, d * 2.0, d + 1.0, 0.5, 0.01, 1e-4}) {
            if (v != d) out.push_back(Number(v));
          }
          return out;
        } else if constexpr (std::is_same_v<F, IntField> || std::is_same_v<F, Uint64Field>) {
          const int64_t d = int64_t(field(scene));
          return {std::to_string(d + 1), std::to_string(d * 2 + 2), std::to_string(d / 2)};
        } else if constexpr (std::is_same_v<F, BoolField>) {
          return {field(scene) ? "false" : "true"};
        } else if constexpr (std::is_same_v<F, StringField>) {
          std::vector<std::string> out;
          for (std::string_view c : key.choices) {
            if (c != field(scene)) out.push_back(Wrapped("\"", c, "\""));
          }
          if (key.choices.empty()) out.push_back("\"other\"");
          return out;
        } else if constexpr (std::is_same_v<F, StringListField>) {
          std::vector<std::string> out;
          for (std::string_view c : key.choices) out.push_back(Wrapped("[\"", c, "\"]"));
          return out;
        } else if constexpr (std::is_same_v<F, TravelSpanListField>) {
          const std::string value = key.span_key == "text" ? "\"a note\"" : "4";
          return {"[{from = 0, to = 0.01, " + std::string(key.span_key) + " = " + value + "}]"};
        } else {
          const auto [a, b] = field(scene);
          std::vector<std::string> out;
          for (int delta : {2, -2}) {
            out.push_back(
                Wrapped("[", std::to_string(*a + delta) + ", " + std::to_string(*b + delta), "]"));
          }
          return out;
        }
      },
      key.field);
}

TEST(CompiledModel, EveryKeyOfTheSchemaChangesIt) {
  const SceneLoad base_load = ParseSceneText(kScene, "keys.toml");
  ASSERT_TRUE(base_load.scene);
  const Compiled base = *CompileWith({});
  int keys = 0;
  for (const TableSpec& table : SceneSchema()) {
    for (const KeySpec& key : table.keys) {
      const std::string dotted = table.name.empty()
                                     ? std::string(key.name)
                                     : std::string(table.name) + "." + std::string(key.name);
      SCOPED_TRACE(dotted);
      bool changed = false, accepted = false;
      for (const std::string& value : Candidates(key, *base_load.scene)) {
        std::vector<std::string> overrides = {dotted + "=" + value};
        // The frames' layers and analysis fields matter only when something is drawn.
        if (table.name == "render" && key.name != "enabled") {
          overrides.push_back("render.enabled=true");
        }
        const std::optional<Compiled> c = CompileWith(overrides);
        if (!c) continue;
        accepted = true;
        Compiled reference = base;
        if (overrides.size() > 1) reference = *CompileWith({"render.enabled=true"});
        if (!(*c == reference)) {
          changed = true;
          break;
        }
      }
      EXPECT_TRUE(accepted) << "no candidate value was accepted";
      EXPECT_TRUE(changed) << dotted << " does not change the compiled model";
      ++keys;
    }
  }
  EXPECT_GT(keys, 0);
  // The comparison sees no change where there is none: the default written out.
  EXPECT_TRUE(*CompileWith({"plate.travel=0.1"}) == base);
}

}  // namespace
}  // namespace furrow
