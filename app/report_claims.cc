#include "app/report_claims.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "app/printf.h"
#include "engine/units.h"

namespace furrow {
namespace {

Estimate EstimateOf(const BinStats& s) { return {s.mean, s.se}; }

// The distinct angles (deg) and speeds (m/s) of the cases with complete runs, ascending.
std::vector<double> Levels(const ReportData& data, double ReportCase::*axis) {
  std::set<double> levels;
  for (const ReportCase& c : data.cases) {
    if (c.complete > 0) levels.insert(c.*axis);
  }
  return {levels.begin(), levels.end()};
}

// One measure of the cases at a fixed level of one axis, against the other axis.
struct Series {
  std::vector<double> x;
  std::vector<Estimate> y;
};

Series Along(const ReportData& data, double ReportCase::*fixed, double level,
             double ReportCase::*varied, int measure) {
  Series s;
  for (const ReportCase& c : data.cases) {
    if (c.complete == 0 || std::fabs(c.*fixed - level) > 1e-9) continue;
    s.x.push_back(c.*varied);
    s.y.push_back(EstimateOf(c.measures[measure]));
  }
  return s;
}

std::string AxisName(double ReportCase::*axis) {
  return axis == &ReportCase::angle_deg ? "A" : "V";
}

std::string LevelText(double ReportCase::*axis, double level) {
  return axis == &ReportCase::angle_deg ? Printf("A = %g°", level) : Printf("V = %g m/s", level);
}

std::string ChangeText(const Trend& t, const char* units) {
  if (!t.ok) return "not tested (" + t.why_not + ")";
  std::string text = FormatEstimate(t.change.value, t.change.se);
  if (units[0]) text += std::string(" ") + units;
  if (std::isfinite(t.level) && t.level != 0.0) {
    text += Printf(" (%+.0f ± %.0f %%)", 100.0 * t.change.value / std::fabs(t.level),
                   100.0 * t.change.se / std::fabs(t.level));
  }
  return text;
}

enum class TrendTest { kIncreases, kDecreases, kIndependent };

Verdict Judge(TrendTest kind, const Trend& t, double margin) {
  if (!t.ok) return Verdict::kNotResolved;
  switch (kind) {
    case TrendTest::kIncreases:
      return TestIncreases(t.change, t.level, margin);
    case TrendTest::kDecreases:
      return TestDecreases(t.change, t.level, margin);
    case TrendTest::kIndependent:
      break;
  }
  return TestIndependent(t.change, t.level, margin);
}

// A trend test of `measure` against `varied` at each level of `fixed`: the sub-verdicts,
// and "A = 30°: drag +12 ± 3 N/m (+20 ± 5 %) over V" for each.
void TrendAtEachLevel(const ReportData& data, int measure, double ReportCase::*fixed,
                      double ReportCase::*varied, TrendTest kind, double margin,
                      std::vector<Verdict>* verdicts, std::vector<std::string>* numbers,
                      const std::string& prefix = "") {
  const std::vector<double> levels = Levels(data, fixed);
  int tested = 0;
  for (double level : levels) {
    const Series s = Along(data, fixed, level, varied, measure);
    if (s.x.size() < 2) continue;
    ++tested;
    const Trend t = FitTrend(s.x, s.y);
    const Verdict v = Judge(kind, t, margin);
    verdicts->push_back(v);
    numbers->push_back(LevelText(fixed, level) + ": " + prefix +
                       ChangeText(t, MeasureInfo(measure).units) + " over " + AxisName(varied) +
                       " → " + VerdictText(v));
  }
  if (tested == 0) {
    verdicts->push_back(Verdict::kNotResolved);
    numbers->push_back("no " + AxisName(fixed) + " with two values of " + AxisName(varied) +
                       " in the study");
  }
}

std::string Join(const std::vector<std::string>& parts) {
  std::string out;
  for (const std::string& p : parts) out += (out.empty() ? "" : "; ") + p;
  return out;
}

ClaimResult Make(ClaimId id, std::string claim, std::string test,
                 const std::vector<Verdict>& verdicts, const std::vector<std::string>& numbers) {
  return {id, std::move(claim), Join(numbers), std::move(test), CombineVerdicts(verdicts)};
}

ClaimResult ForcesGrowWithSpeed(const ReportData& d, const TestMargins& m) {
  std::vector<Verdict> v;
  std::vector<std::string> n;
  TrendAtEachLevel(d, kMeasureDrag, &ReportCase::angle_deg, &ReportCase::speed,
                   TrendTest::kIncreases, m.relative, &v, &n, "drag ");
  TrendAtEachLevel(d, kMeasureLift, &ReportCase::angle_deg, &ReportCase::speed,
                   TrendTest::kIncreases, m.relative, &v, &n, "lift ");
  return Make(ClaimId::kForcesGrowWithSpeed, "The drag and lift forces grow with the velocity V.",
              "weighted line of the whole-travel mean force against V at each A; grows", v, n);
}

ClaimResult DragIndependentOfAngle(const ReportData& d, const TestMargins& m) {
  std::vector<Verdict> v;
  std::vector<std::string> n;
  TrendAtEachLevel(d, kMeasureDrag, &ReportCase::speed, &ReportCase::angle_deg,
                   TrendTest::kIndependent, m.relative, &v, &n, "drag ");
  return Make(ClaimId::kDragIndependentOfAngle,
              "The inclination angle A has no effect on the drag force.",
              "weighted line of the mean drag against A at each V; does not depend", v, n);
}

ClaimResult LiftLinearInAngle(const ReportData& d, const TestMargins& m) {
  std::vector<Verdict> v;
  std::vector<std::string> n;
  TrendAtEachLevel(d, kMeasureLift, &ReportCase::speed, &ReportCase::angle_deg,
                   TrendTest::kIncreases, m.relative, &v, &n, "lift ");
  // Linearity: the quadratic term against the rise, at each speed with three angles.
  int bends = 0;
  for (double speed : Levels(d, &ReportCase::speed)) {
    const Series s = Along(d, &ReportCase::speed, speed, &ReportCase::angle_deg, kMeasureLift);
    if (s.x.size() < 3) continue;
    ++bends;
    const Trend rise = FitTrend(s.x, s.y);
    const Trend bend = FitCurvature(s.x, s.y);
    Verdict linear = Verdict::kNotResolved;
    if (rise.ok && bend.ok) linear = TestIndependent(bend.change, rise.change.value, m.linear);
    v.push_back(linear);
    n.push_back(LevelText(&ReportCase::speed, speed) + ": departure from a line " +
                (bend.ok ? FormatEstimate(bend.change.value, bend.change.se) + " N/m"
                         : "not tested (" + bend.why_not + ")") +
                " → " + VerdictText(linear));
  }
  // A rise through two angles says nothing of its shape.
  if (bends == 0) {
    v.push_back(Verdict::kNotResolved);
    n.push_back("linearity not tested (needs three angles at one V)");
  }
  return Make(ClaimId::kLiftLinearInAngle,
              "The lift force increases linearly with the inclination angle A.",
              "weighted line of the mean lift against A at each V rises, and a quadratic "
              "term smaller than the linear margin of the rise",
              v, n);
}

ClaimResult RatioIsTanA(const ReportData& d, const TestMargins& m) {
  std::vector<Verdict> v;
  std::vector<std::string> n;
  for (const ReportCase& c : d.cases) {
    if (c.complete == 0) continue;
    const double tan_a = std::tan(Radians(c.angle_deg));
    const BinStats& r = c.measures[kMeasureDragOverLift];
    const Estimate dev = {r.mean / tan_a - 1.0, r.se / tan_a};
    const Verdict verdict = TestExact(dev, m.exact);
    v.push_back(verdict);
    n.push_back(Printf("A = %g°, V = %g: %s vs tan A = %.3f (%s %%) → %s", c.angle_deg, c.speed,
                       FormatEstimate(r.mean, r.se).c_str(), tan_a,
                       FormatEstimate(100.0 * dev.value, 100.0 * dev.se).c_str(),
                       VerdictText(verdict)));
  }
  const Estimate pooled = PooledRatioOverTanA(d);
  if (pooled.ok()) {
    n.insert(n.begin(),
             "pooled (drag / lift) / tan A = " + FormatEstimate(pooled.value, pooled.se));
  }
  return Make(ClaimId::kRatioIsTanA, "The ratio of drag and lift forces is exactly equal to tan A.",
              "each case's mean of the runs' whole-travel drag / lift against tan A; exactly", v,
              n);
}

ClaimResult ReposeConstant(const ReportData& d, const TestMargins& m) {
  std::vector<Verdict> v;
  std::vector<std::string> n;
  TrendAtEachLevel(d, kMeasureRepose, &ReportCase::speed, &ReportCase::angle_deg,
                   TrendTest::kIndependent, m.relative, &v, &n, "α_r ");
  TrendAtEachLevel(d, kMeasureRepose, &ReportCase::angle_deg, &ReportCase::speed,
                   TrendTest::kIndependent, m.relative, &v, &n, "α_r ");
  return Make(ClaimId::kReposeConstant, "The angle of repose remains constant.",
              "weighted line of the mean α_r (second half of the travel) against A at each V "
              "and against V at each A; does not depend",
              v, n);
}

ClaimResult WedgeMassIndependentOfSpeed(const ReportData& d, const TestMargins& m) {
  std::vector<Verdict> v;
  std::vector<std::string> n;
  TrendAtEachLevel(d, kMeasureWedgeMass, &ReportCase::angle_deg, &ReportCase::speed,
                   TrendTest::kIndependent, m.relative, &v, &n, "wedge mass ");
  return Make(ClaimId::kWedgeMassIndependentOfSpeed,
              "For a given displacement and angle, the wedge's area (mass) is the same at "
              "every speed.",
              "weighted line of the wedge mass at the end of the travel against V at each A; "
              "does not depend",
              v, n);
}

// The share tests on the paper's Fig. 8 cases that the study holds; with `reach`, each
// case's note also says where its bed turns mostly quasi-static (kMeasureQuasiFrom).
ClaimResult ShareClaim(const ReportData& d, ClaimId id, int measure, double threshold,
                       std::string claim, std::string test, bool reach = false) {
  std::vector<Verdict> v;
  std::vector<std::string> n;
  for (const auto& fc : kFigure8Cases) {
    const ReportCase* c = FindCase(d, fc[0], fc[1]);
    if (!c || c->complete == 0) continue;
    const BinStats& s = c->measures[measure];
    const Verdict verdict = TestAboveShare({s.mean, s.se}, threshold);
    v.push_back(verdict);
    n.push_back(Printf("A = %g°, V = %g: %s → %s", fc[0], fc[1],
                       FormatEstimate(s.mean, s.se).c_str(), VerdictText(verdict)));
    const BinStats& from = c->measures[kMeasureQuasiFrom];
    if (reach && std::isfinite(from.mean)) {
      n.back() += Printf(" (mostly quasi-static from %s d of the plate on, %lld of %lld runs)",
                         FormatEstimate(from.mean, from.se).c_str(), static_cast<long long>(from.n),
                         static_cast<long long>(c->complete));
    }
  }
  if (n.empty()) n.push_back("the study holds none of the paper's Fig. 8 cases");
  return Make(id, std::move(claim), std::move(test), v, n);
}

ClaimResult InertialGrowsWithSpeed(const ReportData& d, const TestMargins& m) {
  std::vector<Verdict> v;
  std::vector<std::string> n;
  TrendAtEachLevel(d, kMeasureNearI, &ReportCase::angle_deg, &ReportCase::speed,
                   TrendTest::kIncreases, m.relative, &v, &n, "median I ");
  return Make(ClaimId::kInertialGrowsWithSpeed,
              "The inertial number near the wedge increases with the drag velocity.",
              "weighted line of the median I within 2 d of the plate's face (x = 6 d) against "
              "V at each A; grows",
              v, n);
}

ClaimResult PhiDGrows(const ReportData& d, const TestMargins& m) {
  std::vector<Verdict> v;
  std::vector<std::string> n;
  TrendAtEachLevel(d, kMeasurePhiD, &ReportCase::speed, &ReportCase::angle_deg,
                   TrendTest::kIncreases, m.relative, &v, &n, "φ_d ");
  TrendAtEachLevel(d, kMeasurePhiD, &ReportCase::angle_deg, &ReportCase::speed,
                   TrendTest::kIncreases, m.relative, &v, &n, "φ_d ");
  return Make(ClaimId::kPhiDGrowsWithAngleAndSpeed,
              "The dynamic friction angle φ_d grows with both A and V (Table 1).",
              "weighted line of the mean fitted φ_d against A at each V and against V at each "
              "A; grows",
              v, n);
}

ClaimResult ConsistencyLiftFalls(const ReportData& d, const TestMargins& m) {
  std::vector<Verdict> v;
  std::vector<std::string> n;
  TrendAtEachLevel(d, kMeasureLift, &ReportCase::speed, &ReportCase::angle_deg,
                   TrendTest::kDecreases, m.relative, &v, &n, "lift ");
  // What the implication predicts, next to what was measured.
  for (double speed : Levels(d, &ReportCase::speed)) {
    const Series drag = Along(d, &ReportCase::speed, speed, &ReportCase::angle_deg, kMeasureDrag);
    const Series lift = Along(d, &ReportCase::speed, speed, &ReportCase::angle_deg, kMeasureLift);
    if (drag.x.size() < 2) continue;
    const auto lo = std::min_element(drag.x.begin(), drag.x.end()) - drag.x.begin();
    const auto hi = std::max_element(drag.x.begin(), drag.x.end()) - drag.x.begin();
    const double implied = std::tan(Radians(drag.x[lo])) / std::tan(Radians(drag.x[hi]));
    n.push_back(
        Printf("V = %g m/s: lift(A = %g°) / lift(A = %g°) = %.2f measured, %.2f if the "
               "drag were the same and drag / lift = tan A",
               speed, drag.x[hi], drag.x[lo], lift.y[hi].value / lift.y[lo].value, implied));
  }
  return Make(ClaimId::kConsistencyLiftFalls,
              "The paper's own consistency: a drag that does not depend on A and drag / lift "
              "= tan A together imply lift = drag / tan A, which falls with A (to a third from "
              "30° to 60°), against its 'lift increases with A'. Tested: the lift falls with A.",
              "weighted line of the mean lift against A at each V; falls", v, n);
}

}  // namespace

std::string FormatEstimate(double value, double se) {
  if (!std::isfinite(value)) return "n/a";
  if (!std::isfinite(se) || se <= 0.0) return Printf("%.3g (no SE)", value);
  const int decimals = std::clamp(1 - static_cast<int>(std::floor(std::log10(se))), 0, 6);
  return Printf("%.*f ± %.*f", decimals, value, decimals, se);
}

Estimate PooledRatioOverTanA(const ReportData& data) {
  double sw = 0.0, swy = 0.0;
  for (const ReportCase& c : data.cases) {
    if (c.complete == 0) continue;
    const double tan_a = std::tan(Radians(c.angle_deg));
    const BinStats& r = c.measures[kMeasureDragOverLift];
    const Estimate e = {r.mean / tan_a, r.se / tan_a};
    if (!e.ok()) continue;
    sw += 1.0 / (e.se * e.se);
    swy += e.value / (e.se * e.se);
  }
  if (!(sw > 0.0)) return {};
  return {swy / sw, 1.0 / std::sqrt(sw)};
}

std::vector<ClaimResult> EvaluateClaims(const ReportData& d, const TestMargins& m) {
  std::vector<ClaimResult> out;
  out.push_back(ForcesGrowWithSpeed(d, m));
  out.push_back(DragIndependentOfAngle(d, m));
  out.push_back(LiftLinearInAngle(d, m));
  out.push_back(RatioIsTanA(d, m));
  out.push_back(ReposeConstant(d, m));
  out.push_back(WedgeMassIndependentOfSpeed(d, m));
  out.push_back(ShareClaim(d, ClaimId::kInertialAboveNearPlate, kMeasureNearAbove, m.share,
                           "The inertial number is above 1e-3 (dense flow) near the plate "
                           "(Fig. 8 cases, x = 6 d).",
                           "share of the cells within 2 d of the plate's face with I > 1e-3, "
                           "mean over seeds; above one half"));
  out.push_back(ShareClaim(d, ClaimId::kInertialBelowInMostOfBed, kMeasureBedBelow, m.share,
                           "The inertial number is below 1e-3 (quasi-static) in most of the bed "
                           "(Fig. 8 cases, x = 6 d).",
                           "share of the bed's cells with I < 1e-3, mean over seeds; above one "
                           "half",
                           true));
  out.push_back(InertialGrowsWithSpeed(d, m));
  out.push_back(PhiDGrows(d, m));
  out.push_back(ConsistencyLiftFalls(d, m));
  return out;
}

}  // namespace furrow
