#include "app/did_you_mean.h"

#include <gtest/gtest.h>

namespace furrow {
namespace {

TEST(EditDistanceTest, ClassicExamples) {
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3);
  EXPECT_EQ(EditDistance("", "abc"), 3);
  EXPECT_EQ(EditDistance("abc", ""), 3);
  EXPECT_EQ(EditDistance("depth", "depth"), 0);
}

TEST(EditDistanceTest, TranspositionCostsOne) {
  EXPECT_EQ(EditDistance("angel", "angle"), 1);
  EXPECT_EQ(EditDistance("depht", "depth"), 1);
}

TEST(EditDistanceTest, IgnoresCase) { EXPECT_EQ(EditDistance("Angle", "angle"), 0); }

TEST(DidYouMeanTest, FindsTheClosestCandidate) {
  const std::vector<std::string> keys = {"angle", "depth", "speed", "travel", "rear_gap"};
  EXPECT_EQ(DidYouMean("angel", keys), "angle");
  EXPECT_EQ(DidYouMean("sped", keys), "speed");
  EXPECT_EQ(DidYouMean("reargap", keys), "rear_gap");
}

TEST(DidYouMeanTest, NothingForAFarWord) {
  const std::vector<std::string> keys = {"angle", "depth", "speed"};
  EXPECT_FALSE(DidYouMean("colour", keys).has_value());
  EXPECT_FALSE(DidYouMean("x", std::vector<std::string>{}).has_value());
}

TEST(DidYouMeanTest, TiesGoToTheFirstCandidate) {
  // "cat" is one edit from both.
  const std::vector<std::string> words = {"bat", "car"};
  EXPECT_EQ(DidYouMean("cat", words), "bat");
}

}  // namespace
}  // namespace furrow
