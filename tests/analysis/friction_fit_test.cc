#include "engine/analysis/friction_fit.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace furrow {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

WedgeModelParams Case(double a_deg, WedgeForm form) {
  WedgeModelParams p;
  p.angle = a_deg * kDeg;
  p.depth = 0.08;
  p.repose = 25 * kDeg;
  p.form = form;
  return p;
}

struct Curve {
  std::vector<double> x, total, drag, lift;
};

// The model's curve at phi_d over x in [0.02, 0.12] m (200 points, like a force log
// every 0.5 mm), with Gaussian noise of standard deviation `noise` N on each force.
Curve Synthetic(WedgeModelParams p, double phi_deg, double noise, uint64_t seed) {
  p.friction_angle = phi_deg * kDeg;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, noise);
  Curve c;
  for (int k = 0; k < 200; ++k) {
    const double x = 0.02 + 0.1 * k / 199.0;
    const WedgePoint w = EvaluateWedge(p, x);
    c.x.push_back(x);
    c.total.push_back(w.force + n(rng));
    c.drag.push_back(w.drag + n(rng));
    c.lift.push_back(w.lift + n(rng));
  }
  return c;
}

// Noise of 5 N on forces of 200-600 N (1-2.5 %: one DEM run is noisier, but Table 1 comes
// from averages of 50 runs, which divide the noise by ~7). F changes by a few % per
// degree of phi_d, so 200 such points pin phi_d to a few hundredths of a degree: we
// check the reported standard error is below 0.05 deg (the least sensitive case, A = 60
// deg in the printed form, gives ~0.043 deg), so the 0.2 deg is > 4 of them. Cases whose
// noiseless curve is not finite over the whole window (the model's wedge locks at x = 2 cm: theta +
// phi_d too close to A) are left out: no data to fit.
TEST(FrictionFitTest, RecoversPhiFromANoisyCurve) {
  int fitted = 0;
  for (WedgeForm form : {WedgeForm::kDerived, WedgeForm::kPrinted}) {
    for (double a : {30.0, 45.0, 60.0}) {
      for (double phi : {6.0, 12.0, 20.0}) {
        const WedgeModelParams p = Case(a, form);
        const Curve clean = Synthetic(p, phi, 0.0, 11);
        bool finite = true;
        for (double v : clean.total) finite = finite && std::isfinite(v);
        if (!finite) continue;
        const Curve c = Synthetic(p, phi, 5.0, 11);
        const FrictionFit f = FitDynamicFrictionAngle(p, c.x, c.total, {});
        ASSERT_TRUE(f.ok) << f.message << " A " << a << " phi " << phi;
        EXPECT_NEAR(f.phi_d / kDeg, phi, 0.2) << "A " << a << " form " << int(form);
        EXPECT_GT(f.sigma_phi_d, 0.0);
        EXPECT_LT(f.sigma_phi_d / kDeg, 0.05)
            << "A " << a << " form " << int(form) << " phi " << phi;
        // The residual is the noise: RMS within 15 % of 5 N for 200 points (the RMS of 200
        // normal draws scatters by 1/sqrt(400) = 5 %).
        EXPECT_NEAR(f.rms_residual, 5.0, 0.75);
        EXPECT_EQ(f.points, 200);
        ++fitted;
      }
    }
  }
  // Only A = 30 deg with phi_d = 20 deg locks (both forms) in this window.
  EXPECT_EQ(fitted, 16);
}

TEST(FrictionFitTest, RecoversPhiFromDragAndLift) {
  const WedgeModelParams p = Case(45, WedgeForm::kDerived);
  const Curve c = Synthetic(p, 12.0, 30.0, 5);
  FrictionFitOptions o;
  o.target = FitTarget::kDragAndLift;
  const FrictionFit f = FitDynamicFrictionAngle(p, c.x, c.drag, c.lift, o);
  ASSERT_TRUE(f.ok) << f.message;
  EXPECT_NEAR(f.phi_d / kDeg, 12.0, 0.2);
  EXPECT_EQ(f.points, 400);
}

// The reported standard error should describe the scatter of the fit over noise
// realisations: over 40 seeds the RMS error of phi_d lies within a factor 1.5 of the
// mean reported sigma (the RMS of 40 draws is within ~25 % of sigma at 2 standard errors).
TEST(FrictionFitTest, UncertaintyMatchesTheScatter) {
  const WedgeModelParams p = Case(45, WedgeForm::kPrinted);
  double sum_sq = 0.0, sum_sigma = 0.0;
  const int seeds = 40;
  for (int s = 0; s < seeds; ++s) {
    const Curve c = Synthetic(p, 12.0, 30.0, 100 + s);
    const FrictionFit f = FitDynamicFrictionAngle(p, c.x, c.total, {});
    ASSERT_TRUE(f.ok) << f.message;
    sum_sq += (f.phi_d - 12.0 * kDeg) * (f.phi_d - 12.0 * kDeg);
    sum_sigma += f.sigma_phi_d;
  }
  const double rms = std::sqrt(sum_sq / seeds), sigma = sum_sigma / seeds;
  EXPECT_GT(rms, sigma / 1.5);
  EXPECT_LT(rms, sigma * 1.5);
}

TEST(FrictionFitTest, WindowSelectsThePoints) {
  const WedgeModelParams p = Case(45, WedgeForm::kDerived);
  Curve c = Synthetic(p, 12.0, 0.0, 1);
  // Spoil everything outside [0.05, 0.1]: the fit must not see it.
  for (size_t k = 0; k < c.x.size(); ++k)
    if (c.x[k] < 0.05 || c.x[k] > 0.1) c.total[k] = 1e4;
  FrictionFitOptions o;
  o.x_min = 0.05;
  o.x_max = 0.1;
  const FrictionFit f = FitDynamicFrictionAngle(p, c.x, c.total, {}, o);
  ASSERT_TRUE(f.ok) << f.message;
  EXPECT_NEAR(f.phi_d / kDeg, 12.0, 1e-3);
  EXPECT_LT(f.rms_residual, 1e-3);
}

// A whole run's curve from x = 0.5 mm: the default window starts at 2 cm, past the
// derived model's locked start (x < 3.7 mm here), where a DEM curve is finite.
TEST(FrictionFitTest, DefaultWindowSkipsTheLockedStart) {
  WedgeModelParams p = Case(45, WedgeForm::kDerived);
  p.friction_angle = 12 * kDeg;
  std::vector<double> x, f;
  for (int k = 1; k <= 200; ++k) {
    x.push_back(0.0005 * k);
    const double m = TotalForce(p, x.back());
    f.push_back(x.back() < 0.02 ? 50.0 : m);  // a start-up transient, not the model
  }
  const FrictionFit fit = FitDynamicFrictionAngle(p, x, f, {});
  ASSERT_TRUE(fit.ok) << fit.message;
  EXPECT_NEAR(fit.phi_d / kDeg, 12.0, 1e-3);
  // With the start in the window only a phi_d small enough for the model to stay finite
  // at x = 0.5 mm is admissible (< ~4.5 deg): the fit is dragged far off.
  FrictionFitOptions all;
  all.x_min = 0.0;
  const FrictionFit bad = FitDynamicFrictionAngle(p, x, f, {}, all);
  EXPECT_GT(std::fabs(bad.phi_d / kDeg - 12.0), 5.0) << bad.message;
}

TEST(FrictionFitTest, SaysWhenACurveCannotBeFitted) {
  const WedgeModelParams p = Case(45, WedgeForm::kDerived);
  const Curve c = Synthetic(p, 12.0, 10.0, 3);
  auto fit = [&](std::vector<double> x, std::vector<double> f) {
    return FitDynamicFrictionAngle(p, x, f, {});
  };
  // Too short.
  FrictionFit f = fit({0.05, 0.06, 0.07}, {400, 420, 440});
  EXPECT_FALSE(f.ok);
  EXPECT_THAT(f.message, StartsWith("cannot be fitted: only 3 finite points"));
  // All NaN.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  f = fit(c.x, std::vector<double>(c.x.size(), nan));
  EXPECT_FALSE(f.ok);
  EXPECT_THAT(f.message, HasSubstr("only 0 finite points"));
  // Negative forces.
  std::vector<double> neg = c.total;
  for (double& v : neg) v = -v;
  f = fit(c.x, neg);
  EXPECT_FALSE(f.ok);
  EXPECT_THAT(f.message, HasSubstr("not positive"));
  // Far below the frictionless model: best at phi_d = 0.
  std::vector<double> low = c.total;
  for (double& v : low) v *= 0.1;
  f = fit(c.x, low);
  EXPECT_FALSE(f.ok);
  EXPECT_THAT(f.message, HasSubstr("lower bound"));
  // Far above anything the model reaches before the wedge locks.
  std::vector<double> high = c.total;
  for (double& v : high) v *= 100.0;
  f = fit(c.x, high);
  EXPECT_FALSE(f.ok);
  EXPECT_THAT(f.message, HasSubstr("locks"));
  // The upper bound of the search interval (30 deg here; the printed form locks only
  // above ~44 deg in this window).
  FrictionFitOptions narrow;
  narrow.phi_max = 30 * kDeg;
  f = FitDynamicFrictionAngle(Case(45, WedgeForm::kPrinted), c.x, high, {}, narrow);
  EXPECT_FALSE(f.ok);
  EXPECT_THAT(f.message, HasSubstr("upper bound"));
  // Columns of different lengths.
  f = fit({0.1, 0.2}, {1.0});
  EXPECT_FALSE(f.ok);
  EXPECT_THAT(f.message, HasSubstr("differ in length"));
}

}  // namespace
}  // namespace furrow
