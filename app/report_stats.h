// The statistics behind the report's verdicts: weighted fits of case means against a
// variable, and the three-way tests that turn an effect and its standard error into
// "holds", "does not hold" or "not resolved". Every test compares at two standard errors
// (about 95 %); the rules are written out in the report (ReportRulesText).
#pragma once

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace furrow {

enum class Verdict { kHolds, kDoesNotHold, kNotResolved };

// "holds", "does not hold", "not resolved at this ensemble size".
const char* VerdictText(Verdict verdict);

// Of several sub-tests of one claim: holds when every one holds, does not hold when any
// does not, else (or with none) not resolved.
Verdict CombineVerdicts(const std::vector<Verdict>& verdicts);

// A number with its standard error; NaN when unknown.
struct Estimate {
  double value = std::numeric_limits<double>::quiet_NaN();
  double se = std::numeric_limits<double>::quiet_NaN();
  // A value with a usable (finite, positive) standard error.
  bool ok() const { return std::isfinite(value) && std::isfinite(se) && se > 0.0; }
};

// The margins that say what a change "that matters" is (the report states them).
struct TestMargins {
  double relative = 0.10;  // of the quantity's level: smaller changes count as none
  double exact = 0.02;     // "exactly": the deviation a test must be able to exclude
  double linear = 0.10;    // of the rise: the largest departure from a line that is linear
  double share = 0.5;      // "most": a share above one half
};

// Weighted least squares of y against x with weights 1 / se^2 (every point must have ok()
// estimates). The parameters' errors come from the weights, scaled up by sqrt(chi2 / dof)
// when that exceeds 1 (the scatter between cases is larger than their errors say).
struct PolyFit {
  bool ok = false;
  std::vector<double> coefficients;   // c0 + c1 (x - x_mid) [+ c2 (x - x_mid)^2]
  std::vector<double> se;             // their standard errors
  double x_mid = 0.0, x_range = 0.0;  // middle and span of the x values
  double chi2 = 0.0;
  int dof = 0;
  double level = std::numeric_limits<double>::quiet_NaN();  // weighted mean of y
};
// degree 1 (a line) or 2; needs more distinct x values than the degree.
PolyFit WeightedPolyFit(const std::vector<double>& x, const std::vector<Estimate>& y, int degree);

// A trend of a quantity over the range of a variable, from a weighted line fit: the change
// over the range (slope times span) with its standard error, and the quantity's level.
struct Trend {
  bool ok = false;
  Estimate change;  // over the whole range of x
  double level = std::numeric_limits<double>::quiet_NaN();
  int points = 0;
  std::string why_not;  // when !ok: what was missing
};
Trend FitTrend(const std::vector<double>& x, const std::vector<Estimate>& y);

// The departure from a straight line at the middle of the range (the quadratic term of a
// weighted fit times (span / 2)^2), with its error; needs three distinct x values.
Trend FitCurvature(const std::vector<double>& x, const std::vector<Estimate>& y);

// The three-way tests. `level` is the size a relative margin is taken of.
//  Increases: holds if change - 2 se > 0; does not hold if change + 2 se < margin |level|
//    (any rise is smaller than what matters); else not resolved.
//  Decreases: the same for -change.
//  Independent: holds if |change| + 2 se < margin |level|; does not hold if
//    |change| - 2 se > margin |level|; else not resolved.
//  Exact (a relative deviation d from a value): does not hold if |d| > 2 se; holds if
//    |d| + 2 se < margin; else not resolved.
//  AboveShare: holds if share - 2 se > threshold; does not hold if share + 2 se < threshold.
Verdict TestIncreases(const Estimate& change, double level, double margin);
Verdict TestDecreases(const Estimate& change, double level, double margin);
Verdict TestIndependent(const Estimate& change, double level, double margin);
Verdict TestExact(const Estimate& deviation, double margin);
Verdict TestAboveShare(const Estimate& share, double threshold);

// The rules above in words, for the report: a paragraph, then one line per test.
std::vector<std::string> ReportRulesText(const TestMargins& margins);

}  // namespace furrow
