#include "engine/analysis/least_squares.h"

#include <Eigen/Dense>
#include <cmath>

namespace furrow {

LineFit FitLine(std::span<const double> x, std::span<const double> y) {
  LineFit fit;
  const Eigen::Index n = Eigen::Index(std::min(x.size(), y.size()));
  fit.points = int(n);
  if (n < 3) return fit;
  Eigen::MatrixX2d a(n, 2);
  Eigen::VectorXd b(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    a(k, 0) = 1.0;
    a(k, 1) = x[size_t(k)];
    b(k) = y[size_t(k)];
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixX2d> qr(a);
  if (qr.rank() < 2) return fit;  // all x alike: no slope
  const Eigen::Vector2d c = qr.solve(b);
  const double rss = (a * c - b).squaredNorm();
  const Eigen::Matrix2d covariance = rss / double(n - 2) * (a.transpose() * a).inverse();
  fit.ok = true;
  fit.intercept = c(0);
  fit.slope = c(1);
  fit.sigma_intercept = std::sqrt(covariance(0, 0));
  fit.sigma_slope = std::sqrt(covariance(1, 1));
  fit.rms = std::sqrt(rss / double(n));
  return fit;
}

double GoldenSectionMinimum(const std::function<double(double)>& f, double lo, double hi,
                            double tolerance) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = hi - g * (hi - lo), d = lo + g * (hi - lo);
  double fc = f(c), fd = f(d);
  while (hi - lo > tolerance) {
    if (fc < fd) {
      hi = d;
      d = c;
      fd = fc;
      c = hi - g * (hi - lo);
      fc = f(c);
    } else {
      lo = c;
      c = d;
      fc = fd;
      d = lo + g * (hi - lo);
      fd = f(d);
    }
  }
  return 0.5 * (lo + hi);
}

}  // namespace furrow
