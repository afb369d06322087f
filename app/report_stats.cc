#include "app/report_stats.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cstdio>
#include <set>

namespace furrow {

const char* VerdictText(Verdict verdict) {
  switch (verdict) {
    case Verdict::kHolds:
      return "holds";
    case Verdict::kDoesNotHold:
      return "does not hold";
    case Verdict::kNotResolved:
      break;
  }
  return "not resolved at this ensemble size";
}

Verdict CombineVerdicts(const std::vector<Verdict>& verdicts) {
  if (verdicts.empty()) return Verdict::kNotResolved;
  bool all_hold = true;
  for (Verdict v : verdicts) {
    if (v == Verdict::kDoesNotHold) return Verdict::kDoesNotHold;
    all_hold = all_hold && v == Verdict::kHolds;
  }
  return all_hold ? Verdict::kHolds : Verdict::kNotResolved;
}

PolyFit WeightedPolyFit(const std::vector<double>& x, const std::vector<Estimate>& y, int degree) {
  PolyFit fit;
  const int n = static_cast<int>(x.size());
  if (degree < 1 || degree > 2 || n != static_cast<int>(y.size())) return fit;
  std::set<double> distinct(x.begin(), x.end());
  if (static_cast<int>(distinct.size()) <= degree) return fit;
  for (const Estimate& e : y) {
    if (!e.ok()) return fit;
  }
  const double lo = *distinct.begin(), hi = *distinct.rbegin();
  fit.x_mid = 0.5 * (lo + hi);
  fit.x_range = hi - lo;
  // Centred and scaled x keeps the normal equations well conditioned.
  const double half = 0.5 * fit.x_range;
  const int p = degree + 1;
  Eigen::MatrixXd a(n, p);
  Eigen::VectorXd b(n);
  double wsum = 0.0, wy = 0.0;
  for (int i = 0; i < n; ++i) {
    const double w = 1.0 / y[i].se;  // sqrt of the weight
    const double u = (x[i] - fit.x_mid) / half;
    for (int k = 0; k < p; ++k) a(i, k) = w * std::pow(u, k);
    b(i) = w * y[i].value;
    wsum += w * w;
    wy += w * w * y[i].value;
  }
  fit.level = wy / wsum;
  const Eigen::MatrixXd normal = a.transpose() * a;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(normal);
  if (ldlt.info() != Eigen::Success) return fit;
  const Eigen::VectorXd c = ldlt.solve(a.transpose() * b);
  const Eigen::MatrixXd cov = ldlt.solve(Eigen::MatrixXd::Identity(p, p));
  fit.chi2 = (a * c - b).squaredNorm();
  fit.dof = n - p;
  const double scale = fit.dof > 0 ? std::max(1.0, fit.chi2 / fit.dof) : 1.0;
  for (int k = 0; k < p; ++k) {
    // Back from u = (x - x_mid) / half to x - x_mid.
    const double unit = std::pow(half, k);
    fit.coefficients.push_back(c(k) / unit);
    fit.se.push_back(std::sqrt(scale * cov(k, k)) / unit);
  }
  fit.ok = std::all_of(fit.se.begin(), fit.se.end(), [](double s) { return std::isfinite(s); });
  return fit;
}

namespace {

std::string WhyNot(const std::vector<double>& x, const std::vector<Estimate>& y, int need) {
  std::set<double> distinct(x.begin(), x.end());
  if (static_cast<int>(distinct.size()) < need) {
    return "needs " + std::to_string(need) + " levels, the study has " +
           std::to_string(distinct.size());
  }
  for (const Estimate& e : y) {
    if (!std::isfinite(e.value)) return "a case has no value";
    if (!e.ok()) return "a case has no standard error (fewer than two runs, or identical ones)";
  }
  return "the fit failed";
}

}  // namespace

Trend FitTrend(const std::vector<double>& x, const std::vector<Estimate>& y) {
  Trend t;
  t.points = static_cast<int>(x.size());
  const PolyFit fit = WeightedPolyFit(x, y, 1);
  if (!fit.ok) {
    t.why_not = WhyNot(x, y, 2);
    return t;
  }
  t.ok = true;
  t.change = {fit.coefficients[1] * fit.x_range, fit.se[1] * fit.x_range};
  t.level = fit.level;
  return t;
}

Trend FitCurvature(const std::vector<double>& x, const std::vector<Estimate>& y) {
  Trend t;
  t.points = static_cast<int>(x.size());
  const PolyFit fit = WeightedPolyFit(x, y, 2);
  if (!fit.ok) {
    t.why_not = WhyNot(x, y, 3);
    return t;
  }
  t.ok = true;
  const double quarter = 0.25 * fit.x_range * fit.x_range;
  t.change = {fit.coefficients[2] * quarter, fit.se[2] * quarter};
  t.level = fit.level;
  return t;
}

Verdict TestIncreases(const Estimate& change, double level, double margin) {
  if (!change.ok() || !std::isfinite(level)) return Verdict::kNotResolved;
  if (change.value - 2.0 * change.se > 0.0) return Verdict::kHolds;
  if (change.value + 2.0 * change.se < margin * std::fabs(level)) return Verdict::kDoesNotHold;
  return Verdict::kNotResolved;
}

Verdict TestDecreases(const Estimate& change, double level, double margin) {
  return TestIncreases({-change.value, change.se}, level, margin);
}

Verdict TestIndependent(const Estimate& change, double level, double margin) {
  if (!change.ok() || !std::isfinite(level)) return Verdict::kNotResolved;
  const double bound = margin * std::fabs(level);
  if (std::fabs(change.value) + 2.0 * change.se < bound) return Verdict::kHolds;
  if (std::fabs(change.value) - 2.0 * change.se > bound) return Verdict::kDoesNotHold;
  return Verdict::kNotResolved;
}

Verdict TestExact(const Estimate& deviation, double margin) {
  if (!deviation.ok()) return Verdict::kNotResolved;
  if (std::fabs(deviation.value) > 2.0 * deviation.se) return Verdict::kDoesNotHold;
  if (std::fabs(deviation.value) + 2.0 * deviation.se < margin) return Verdict::kHolds;
  return Verdict::kNotResolved;
}

Verdict TestAboveShare(const Estimate& share, double threshold) {
  if (!share.ok()) return Verdict::kNotResolved;
  if (share.value - 2.0 * share.se > threshold) return Verdict::kHolds;
  if (share.value + 2.0 * share.se < threshold) return Verdict::kDoesNotHold;
  return Verdict::kNotResolved;
}

std::vector<std::string> ReportRulesText(const TestMargins& m) {
  const double r = 100 * m.relative;
  char line[700];
  std::vector<std::string> out;
  out.push_back(
      "Every number of a case is the mean over its complete runs (seeds) with its standard "
      "error SE = sd / sqrt(n). A trend over a variable (V or A) is the change over that "
      "variable's range of a weighted least-squares line through the case means (weights "
      "1 / SE^2), its standard error from the fit, scaled up by sqrt(chi2 / dof) when the "
      "cases scatter more than their errors allow. Every test compares at two standard "
      "errors (about 95 %). A claim tested in several parts (e.g. at each angle) holds when "
      "every part holds, does not hold when any part does not, and is otherwise not resolved; "
      "so is a part whose cases are missing or have fewer than two runs.");
  std::snprintf(line, sizeof line,
                "'grows': holds if change - 2 SE > 0; does not hold if change + 2 SE < %.0f %% "
                "of the level (any growth is smaller than what matters); else not resolved. "
                "'falls': the same with the sign turned.",
                r);
  out.push_back(line);
  std::snprintf(line, sizeof line,
                "'does not depend', 'constant': holds if |change| + 2 SE < %.0f %% of the "
                "level; does not hold if |change| - 2 SE > %.0f %% of the level; else not "
                "resolved.",
                r, r);
  out.push_back(line);
  std::snprintf(line, sizeof line,
                "'linearly': the quadratic term of a weighted fit, as the departure from the "
                "line at mid-range, is tested as 'does not depend' against %.0f %% of the rise.",
                100 * m.linear);
  out.push_back(line);
  std::snprintf(line, sizeof line,
                "'exactly' (drag / lift = tan A): with d the relative deviation from tan A, "
                "does not hold if |d| > 2 SE; holds if |d| + 2 SE < %.0f %%; else not resolved.",
                100 * m.exact);
  out.push_back(line);
  std::snprintf(line, sizeof line,
                "'most', 'above near the plate': a share holds if share - 2 SE > %.2f and does "
                "not hold if share + 2 SE < %.2f.",
                m.share, m.share);
  out.push_back(line);
  return out;
}

}  // namespace furrow
