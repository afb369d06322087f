// The small fits the analysis makes: a straight line by least squares with the standard
// errors of its coefficients (the pile's front slope, the shear band's line), and the
// minimum of a function of one variable on an interval (the friction angle phi_d, the
// band's angle). The linear algebra is Eigen's.
#pragma once

#include <functional>
#include <span>

namespace furrow {

struct LineFit {
  bool ok = false;                                  // at least 3 points with two distinct x
  double slope = 0.0;                               // dy/dx
  double intercept = 0.0;                           // y at x = 0
  double sigma_slope = 0.0, sigma_intercept = 0.0;  // one standard error each, from the
                                                    // scatter about the line
  double rms = 0.0;                                 // RMS residual in y
  int points = 0;
};

// y = intercept + slope x by least squares (a QR solve of the design matrix [1 x]); the
// covariance of the coefficients is s^2 (A^T A)^-1 with s^2 = RSS / (n - 2).
LineFit FitLine(std::span<const double> x, std::span<const double> y);

// The minimiser of f on [lo, hi] to within `tolerance`, by golden-section search (f is
// assumed unimodal there; the callers bracket the minimum by a coarse scan first).
double GoldenSectionMinimum(const std::function<double(double)>& f, double lo, double hi,
                            double tolerance);

}  // namespace furrow
