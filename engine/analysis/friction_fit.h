// Fit of the dynamic friction angle phi_d of the wedge model (wedge_model.h) to a run's
// force curve, by least squares over a travel window (paper Table 1).
#pragma once

#include <string>
#include <vector>

#include "engine/analysis/wedge_model.h"
#include "engine/units.h"

namespace furrow {

// What the model is held against.
enum class FitTarget {
  kTotalForce,   // F(x) = |(drag, lift)|, against Eq. (6)
  kDragAndLift,  // drag(x) and lift(x) together, against Eqs. (7) and (8)
};

struct FrictionFitOptions {
  FitTarget target = FitTarget::kTotalForce;
  // m, travel window [x_min, x_max]. From 2 cm by default: in the derived form the wedge
  // locks (no finite force) below x ~ 1 cm for the paper's cases (theta(x) + phi_d >= A
  // up to x = 10.6 mm at A = 30 deg, phi_d = 10 deg) and diverges just above; the DEM
  // curve's start-up transient is no wedge either.
  double x_min = 0.02;
  double x_max = 1e300;  // m
  double phi_min = 0.0;  // rad, search interval (0, 60 deg) by default
  double phi_max = Radians(60.0);
  double tolerance = 1e-6;  // rad, on phi_d
  int min_points = 10;      // finite points needed in the window
  // A best fit within this of either end of the search interval (or of the largest
  // phi_d for which the model is finite over the window) is reported as not fitted.
  double bound_margin = Radians(0.1);
};

struct FrictionFit {
  bool ok = false;
  std::string message;        // "cannot be fitted: ..." when !ok
  double phi_d = 0.0;         // rad
  double sigma_phi_d = 0.0;   // rad, one standard error: sqrt(s^2 / J^T J), s^2 = R / (n - 1)
  double rms_residual = 0.0;  // N, sqrt(R / n)
  int points = 0;             // residuals used (two per x for kDragAndLift)
  double phi_limit = 0.0;     // rad, the largest phi_d searched (the model's finite range)
};

// x: plate displacement (m); force: F_total for kTotalForce, or drag and lift (N) for
// kDragAndLift (pass lift empty for kTotalForce). `model` gives A, Z, alpha_r, rho*, g
// and the form; its friction angle is ignored. Points with a non-finite x or force, or
// outside the window, are skipped. Never throws for a bad curve: the reason is in
// FrictionFit::message. Throws InputError for bad model parameters.
FrictionFit FitDynamicFrictionAngle(const WedgeModelParams& model, const std::vector<double>& x,
                                    const std::vector<double>& force,
                                    const std::vector<double>& lift,
                                    const FrictionFitOptions& options = {});

}  // namespace furrow
