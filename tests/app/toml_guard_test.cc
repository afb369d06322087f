// What toml++ is not given (app/toml_guard.h): a non-ASCII character outside a string or
// a comment, where toml++ 3.3 reaches undefined behaviour (found by make fuzz).
#include "app/toml_guard.h"

#include <gtest/gtest.h>

#include "app/scene_file.h"

namespace furrow {
namespace {

TEST(TomlGuardTest, NonAsciiIsFineInStringsAndComments) {
  EXPECT_FALSE(NonAsciiOutsideStrings("name = \"ünïcødé ✓\"  # ¡comentario!\n"));
  EXPECT_FALSE(
      NonAsciiOutsideStrings("a = 'ü'\nb = \"\"\"\n¡\n\"\"\"\nc = '''\n\xef\xbb\xaf'''\n"));
  EXPECT_FALSE(NonAsciiOutsideStrings("a = \"\\\"ü\"\n"));  // an escaped quote stays inside
  EXPECT_FALSE(NonAsciiOutsideStrings("\xEF\xBB\xBFname = \"x\"\n"));  // a byte-order mark
  EXPECT_FALSE(NonAsciiOutsideStrings("\"ü key\" = 1\n"));             // a quoted key
}

TEST(TomlGuardTest, NonAsciiOutsideIsFoundWhereItIs) {
  const auto at = NonAsciiOutsideStrings("name = \"é\"\nx = 1\xC2\xA1\n");
  ASSERT_TRUE(at);
  EXPECT_EQ(at->line, 2);
  EXPECT_EQ(at->column, 6);
  EXPECT_TRUE(NonAsciiOutsideStrings("\xef\xbb\xaf[a]\n"));  // U+FEEF, the fuzzer's input
  EXPECT_TRUE(NonAsciiOutsideStrings("a = \"x\n\xc2\xa1"));  // a string ends at its line
}

// The scene parser refuses such text as a syntax error at its position.
TEST(TomlGuardTest, TheSceneParserRefusesItAsASyntaxError) {
  const SceneLoad load = ParseSceneText("\xef\xbb\xaf[a]\n", "g.toml");
  ASSERT_EQ(load.errors.size(), 1u);
  EXPECT_EQ(load.errors[0].Format().substr(0, 28), "g.toml:1:1: TOML syntax erro");
  // A bare word is a string even when it is not ASCII; a number with a stray character is
  // refused at its key.
  const SceneLoad set = ParseSceneText("name = \"x\"\n", "g.toml", {"name=ünï", "seed=1¡"});
  int seed = 0, name = 0;
  for (const SceneIssue& e : set.errors) {
    seed += e.key == "seed";
    name += e.key == "name";
  }
  EXPECT_EQ(seed, 1);
  EXPECT_EQ(name, 0);
}

}  // namespace
}  // namespace furrow
