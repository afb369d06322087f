// `furrow model`'s rows (issue 8, item 11): where the wedge locks is said, not printed as
// NaN rows.
#include "app/model_curve.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace furrow {
namespace {

using ::testing::HasSubstr;

TEST(ModelCurveTest, LockedRowsAreLeftOutAndSaid) {
  WedgeModelParams p;  // A = 45, phi_d = 12, alpha_r = 25 degrees: the README's example
  const std::vector<WedgePoint> curve = WedgeModelCurve(p, 0.1, 101);
  std::string note;
  const std::vector<WedgePoint> rows = RowsWithForce(curve, &note);
  ASSERT_LT(rows.size(), curve.size());
  for (const WedgePoint& w : rows) EXPECT_TRUE(std::isfinite(w.force)) << w.x;
  EXPECT_THAT(note, HasSubstr("the wedge locks at x = 1e-3 .. "));
  EXPECT_THAT(note, HasSubstr(std::to_string(curve.size() - rows.size()) + " of 101 rows"));
  EXPECT_EQ(rows.back().x, 0.1);
  // A plate steep enough for the wedge to slide everywhere: nothing to say.
  p.angle = Radians(90.0);
  const std::vector<WedgePoint> all = RowsWithForce(WedgeModelCurve(p, 0.1, 11), &note);
  EXPECT_EQ(all.size(), 11u);
  EXPECT_TRUE(note.empty()) << note;
}

}  // namespace
}  // namespace furrow
