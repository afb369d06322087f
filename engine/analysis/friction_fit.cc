#include "engine/analysis/friction_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "engine/analysis/least_squares.h"
#include "engine/units.h"

namespace furrow {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

FrictionFit Failed(const std::string& why) {
  FrictionFit f;
  f.ok = false;
  f.message = "cannot be fitted: " + why;
  return f;
}

struct Sample {
  double x, a, b;  // b is the lift for kDragAndLift
};

// The model's values at the samples: F(x) for kTotalForce, F sin A then F cos A (drag,
// lift) for kDragAndLift.
Eigen::VectorXd ModelValues(WedgeModelParams p, const std::vector<Sample>& data, FitTarget target,
                            double phi) {
  p.friction_angle = phi;
  const bool both = target == FitTarget::kDragAndLift;
  Eigen::VectorXd v(Eigen::Index(data.size() * (both ? 2 : 1)));
  for (size_t k = 0; k < data.size(); ++k) {
    const double f = TotalForce(p, data[k].x);
    if (both) {
      v(Eigen::Index(2 * k)) = f * std::sin(p.angle);
      v(Eigen::Index(2 * k + 1)) = f * std::cos(p.angle);
    } else {
      v(Eigen::Index(k)) = f;
    }
  }
  return v;
}

// Residual sum of squares at phi; +inf where the model is not finite at some point
// (the wedge locked: the model has no force there).
double Residuals(WedgeModelParams p, const std::vector<Sample>& data, FitTarget target,
                 double phi) {
  p.friction_angle = phi;
  const double sa = std::sin(p.angle), ca = std::cos(p.angle);
  double sum = 0.0;
  for (const Sample& s : data) {
    const double f = TotalForce(p, s.x);
    if (!std::isfinite(f)) return kInf;
    if (target == FitTarget::kTotalForce) {
      sum += (s.a - f) * (s.a - f);
    } else {
      sum += (s.a - f * sa) * (s.a - f * sa) + (s.b - f * ca) * (s.b - f * ca);
    }
  }
  return sum;
}

}  // namespace

FrictionFit FitDynamicFrictionAngle(const WedgeModelParams& model, const std::vector<double>& x,
                                    const std::vector<double>& force,
                                    const std::vector<double>& lift, const FrictionFitOptions& o) {
  WedgeModelParams p = model;
  p.friction_angle = 0.0;
  ValidateWedgeModel(p);
  const bool both = o.target == FitTarget::kDragAndLift;
  if (x.size() != force.size() || (both && lift.size() != x.size()))
    return Failed("the curve's columns differ in length (x " + std::to_string(x.size()) +
                  ", force " + std::to_string(force.size()) +
                  (both ? ", lift " + std::to_string(lift.size()) : std::string()) + ")");
  if (!(o.phi_min >= 0.0 && o.phi_max > o.phi_min && o.phi_max < 0.5 * kPi))
    return Failed("the search interval [" + DegreesText(o.phi_min) + ", " + DegreesText(o.phi_max) +
                  "] is not inside [0, 90) deg");
  if (!(o.x_max > o.x_min)) return Failed("the travel window is empty");

  std::vector<Sample> data;
  double mean = 0.0;
  for (size_t k = 0; k < x.size(); ++k) {
    const double b = both ? lift[k] : 0.0;
    if (!std::isfinite(x[k]) || !std::isfinite(force[k]) || !std::isfinite(b)) continue;
    if (x[k] < o.x_min || x[k] > o.x_max || x[k] <= 0.0) continue;
    data.push_back({x[k], force[k], b});
    mean += both ? std::hypot(force[k], b) * (force[k] > 0.0 ? 1.0 : -1.0) : force[k];
  }
  const int min_points = std::max(o.min_points, 3);
  if (static_cast<int>(data.size()) < min_points)
    return Failed("only " + std::to_string(data.size()) +
                  " finite points with x > 0 in the travel window (at least " +
                  std::to_string(min_points) + " needed)");
  mean /= static_cast<double>(data.size());
  if (!(mean > 0.0))
    return Failed("the force is not positive on average over the window (mean " +
                  std::to_string(mean) + " N): the model's force is a push");

  // The model's force grows with phi_d until the wedge locks at the window's first
  // point; above that phi_d the residual is infinite. Find that limit by bisection.
  double hi = o.phi_max;
  if (!std::isfinite(Residuals(p, data, o.target, hi))) {
    double lo = o.phi_min;
    if (!std::isfinite(Residuals(p, data, o.target, lo)))
      return Failed("the model has no finite force at x = " + std::to_string(data.front().x) +
                    " m even without friction (the wedge is locked): start the window later");
    for (int k = 0; k < 100 && hi - lo > 1e-12; ++k) {
      const double mid = 0.5 * (lo + hi);
      (std::isfinite(Residuals(p, data, o.target, mid)) ? lo : hi) = mid;
    }
    hi = lo;
  }

  // Coarse scan (the residual need not be unimodal over the whole interval), then
  // golden-section search in the bracket around the best sample.
  const int scan = 240;
  double best = o.phi_min, best_r = kInf;
  const double step = (hi - o.phi_min) / scan;
  for (int k = 0; k <= scan; ++k) {
    const double phi = o.phi_min + step * k;
    const double r = Residuals(p, data, o.target, phi);
    if (r < best_r) {
      best_r = r;
      best = phi;
    }
  }
  const double phi = GoldenSectionMinimum([&](double t) { return Residuals(p, data, o.target, t); },
                                          std::max(o.phi_min, best - step),
                                          std::min(hi, best + step), o.tolerance);
  const double r = Residuals(p, data, o.target, phi);

  FrictionFit fit;
  fit.phi_limit = hi;
  fit.points = static_cast<int>(data.size()) * (both ? 2 : 1);
  fit.phi_d = phi;
  fit.rms_residual = std::sqrt(r / fit.points);
  auto at_bound = [&](const std::string& why) {
    FrictionFit f = Failed(why);
    f.phi_d = fit.phi_d;
    f.rms_residual = fit.rms_residual;
    f.points = fit.points;
    f.phi_limit = hi;
    return f;
  };
  if (phi - o.phi_min < o.bound_margin)
    return at_bound("the best fit lies at the lower bound phi_d = " + DegreesText(o.phi_min) +
                    " (the force is below the model's frictionless value)");
  if (hi - phi < o.bound_margin)
    return at_bound(hi < o.phi_max
                        ? "the best fit lies at phi_d = " + DegreesText(hi) +
                              ", where the model's wedge locks at x = " +
                              std::to_string(data.front().x) + " m: start the window later"
                        : "the best fit lies at the upper bound phi_d = " + DegreesText(o.phi_max));

  // One standard error from the model's Jacobian at the fit (Gauss-Newton): var(phi_d)
  // = s^2 / (J^T J), J = d model / d phi_d by central differences, s^2 = R / (n - 1).
  const double h = std::min({1e-4, 0.5 * (phi - o.phi_min), 0.5 * (hi - phi)});
  const Eigen::VectorXd jacobian =
      (ModelValues(p, data, o.target, phi + h) - ModelValues(p, data, o.target, phi - h)) /
      (2.0 * h);
  const double jtj = jacobian.squaredNorm();
  const double s2 = fit.points > 1 ? r / (fit.points - 1) : 0.0;
  if (!(jtj > 0.0) || !std::isfinite(jtj))
    return Failed("the model does not change with phi_d at phi_d = " + DegreesText(phi) +
                  ": the curve does not constrain it");
  fit.sigma_phi_d = std::sqrt(s2 / jtj);
  fit.ok = true;
  fit.message = "phi_d = " + DegreesText(phi) + " +- " + DegreesText(fit.sigma_phi_d);
  return fit;
}

}  // namespace furrow
