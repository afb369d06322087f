#include "app/scene_schema.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <type_traits>

#include "tests/app/generated_docs.h"

namespace furrow {
namespace {

using ::testing::HasSubstr;

// The reference in scenes/README.md is the generated text (tests/app/generated_docs.h).
TEST(SceneSchemaTest, ReadmeReferenceIsGenerated) {
  testing::ExpectGeneratedSection(std::string(FURROW_SOURCE_DIR) + "/scenes/README.md", "schema",
                                  "SceneSchemaMarkdown", SceneSchemaMarkdown());
}

TEST(SceneSchemaTest, NamesAreUniqueAndDocumented) {
  std::set<std::string> tables;
  for (const TableSpec& table : SceneSchema()) {
    EXPECT_TRUE(tables.insert(std::string(table.name)).second) << table.name;
    std::set<std::string> keys;
    for (const KeySpec& key : table.keys) {
      EXPECT_TRUE(keys.insert(std::string(key.name)).second) << table.name << "." << key.name;
      EXPECT_FALSE(key.meaning.empty()) << table.name << "." << key.name;
    }
  }
}

// The defaults of a default-built Scene must pass the file's own checks.
TEST(SceneSchemaTest, DefaultsAreAllowed) {
  Scene scene;
  for (const TableSpec& table : SceneSchema()) {
    for (const KeySpec& key : table.keys) {
      const std::string name = std::string(table.name) + "." + std::string(key.name);
      if (!key.default_text.empty()) continue;  // documented as unset
      std::visit(
          [&](auto field) {
            using F = decltype(field);
            if constexpr (std::is_same_v<F, DoubleField> || std::is_same_v<F, IntField> ||
                          std::is_same_v<F, Uint64Field>) {
              EXPECT_TRUE(key.range.Contains(static_cast<double>(field(scene)) / key.scale))
                  << name;
            } else if constexpr (std::is_same_v<F, StringField>) {
              if (!key.choices.empty()) {
                EXPECT_NE(std::find(key.choices.begin(), key.choices.end(), field(scene)),
                          key.choices.end())
                    << name;
              }
            } else if constexpr (std::is_same_v<F, StringListField>) {
              for (const std::string& item : field(scene)) {
                EXPECT_NE(std::find(key.choices.begin(), key.choices.end(), item),
                          key.choices.end())
                    << name << " " << item;
              }
            } else if constexpr (std::is_same_v<F, IntPairField>) {
              auto [a, b] = field(scene);
              EXPECT_TRUE(key.range.Contains(*a)) << name;
              EXPECT_TRUE(key.range2.Contains(*b)) << name;
              if (key.even) {
                EXPECT_TRUE(*a % 2 == 0 && *b % 2 == 0) << name;
              }
            }
          },
          key.field);
    }
  }
}

// Limits are physical, not just representable (issue 8): every bound beyond the plain
// "positive" or "not negative" says why it is there.
TEST(SceneSchemaTest, EveryLimitSaysWhy) {
  for (const TableSpec& table : SceneSchema()) {
    for (const KeySpec& key : table.keys) {
      const bool bounded = std::isfinite(key.range.max) || std::isfinite(key.range2.max) ||
                           (std::isfinite(key.range.min) && key.range.min != 0.0);
      if (!bounded) continue;
      EXPECT_FALSE(key.range_reason.empty())
          << table.name << "." << key.name << ": " << DescribeAllowed(key) << " has no reason";
    }
  }
}

TEST(SceneSchemaTest, RangesDescribeThemselves) {
  EXPECT_EQ(Between(0, 180, true, true).Describe("angle", "degrees"), "0 < angle < 180 degrees");
  EXPECT_EQ(Between(0, 1, false, true).Describe("p", ""), "0 <= p < 1");
  EXPECT_EQ(Above(0).Describe("radius", "m"), "radius > 0 m");
  EXPECT_EQ(AtLeast(1).Describe("threads", ""), "threads >= 1");
  EXPECT_TRUE(Between(0, 1, true, false).Contains(1.0));
  EXPECT_FALSE(Between(0, 1, true, false).Contains(0.0));
}

TEST(SceneSchemaTest, NumbersAreFormattedAsWritten) {
  EXPECT_EQ(FormatNumber(8e-4), "8e-4");
  EXPECT_EQ(FormatNumber(6.2e-5), "6.2e-5");
  EXPECT_EQ(FormatNumber(0.125), "0.125");
  EXPECT_EQ(FormatNumber(180), "180");
  EXPECT_EQ(FormatNumber(2.2768e-4, 3), "2.28e-4");
  EXPECT_EQ(FormatNumber(3.166e6, 3), "3.17e6");
  EXPECT_EQ(FormatNumber(1e6, 3), "1e6");
  EXPECT_EQ(FormatNumber(0.345, 3), "0.345");
}

TEST(SceneSchemaTest, MarkdownHasEveryKey) {
  const std::string markdown = SceneSchemaMarkdown();
  for (const TableSpec& table : SceneSchema()) {
    if (!table.name.empty()) {
      EXPECT_THAT(markdown, HasSubstr("### `[" + std::string(table.name) + "]`"));
    }
    for (const KeySpec& key : table.keys) {
      EXPECT_THAT(markdown, HasSubstr("| `" + std::string(key.name) + "` |"));
    }
  }
  EXPECT_THAT(markdown, HasSubstr("| `angle` | number | degrees | required | 0 < angle < 180 "
                                  "degrees |"));
  EXPECT_THAT(markdown, HasSubstr("| `restitution` | number | - | `0.5` (ours) |"));
}

}  // namespace
}  // namespace furrow
