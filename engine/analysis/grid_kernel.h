// The coarse-graining kernel W on a field grid (engine/analysis/coarse_grain.h): its
// value and gradient on the block of cells a grain reaches, and its integral along a
// contact's branch line. Internal to coarse_grain.cc, apart from it so that the sums
// over grains and contacts read on their own; inline because it runs per grain per cell.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/analysis/analysis_options.h"
#include "engine/analysis/field_grid.h"

namespace furrow::coarse_grain_detail {

constexpr double kPi = 3.14159265358979323846;

// 3-point Gauss-Legendre on [0, 1], exact for polynomials of degree 5 in s. Over a
// branch of 1.2 w (two of the largest grains) its error is below 3e-5 of the kernel's
// peak (the 2-point rule: 1.3e-3); the test against the closed form (erf) holds it.
inline constexpr int kQuadN = 3;
inline constexpr double kQuadS[kQuadN] = {0.5 - 0.5 * 0.7745966692414834, 0.5,
                                          0.5 + 0.5 * 0.7745966692414834};
inline constexpr double kQuadW[kQuadN] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};

// A rectangular block of cells and, per cell, the kernel value and its gradient with
// respect to the field point (row-major in the block).
struct Patch {
  int i0 = 0, j0 = 0, ni = 0, nj = 0;
  std::vector<double> w, wx, wy;
  std::vector<double> gx, gpx, gy, gpy;        // scratch for the separable Gaussian
  std::vector<double> qx[kQuadN], qy[kQuadN];  // factors at the branch's quadrature points
};

class Kernel {
 public:
  Kernel(KernelShape shape, double width, double cutoff, const FieldGrid& grid)
      : shape_(shape), w_(width), reach_(cutoff * width), grid_(grid) {
    if (shape_ == KernelShape::kGaussian) {
      // 1D factor normalised over its truncated support [-c w, c w].
      norm1d_ = 1.0 / (std::sqrt(2.0 * kPi) * w_ * std::erf(cutoff / std::sqrt(2.0)));
    } else {
      lucy_c_ = reach_;
      lucy_norm_ = 5.0 / (kPi * lucy_c_ * lucy_c_);
    }
  }

  double reach() const { return reach_; }

  // The block of cells whose centres lie within the reach of the box [xa, xb] x [ya, yb];
  // false when it misses the grid.
  bool Block(double xa, double xb, double ya, double yb, Patch* p) const {
    const double h = grid_.cell;
    // Clamped as doubles first: a grain far off the grid must not overflow an int.
    auto index = [h](double v, double origin, int n, bool up) {
      const double k = (v - origin) / h - 0.5;
      return static_cast<int>(
          std::clamp(up ? std::ceil(k) : std::floor(k), -1.0, static_cast<double>(n)));
    };
    int i0 = std::max(index(xa - reach_, grid_.x0, grid_.nx, true), 0);
    int i1 = std::min(index(xb + reach_, grid_.x0, grid_.nx, false), grid_.nx - 1);
    int j0 = std::max(index(ya - reach_, grid_.y0, grid_.ny, true), 0);
    int j1 = std::min(index(yb + reach_, grid_.y0, grid_.ny, false), grid_.ny - 1);
    if (i1 < i0 || j1 < j0) return false;
    p->i0 = i0;
    p->j0 = j0;
    p->ni = i1 - i0 + 1;
    p->nj = j1 - j0 + 1;
    return true;
  }

  // Kernel and gradient of W(r - (x, y)) on the patch's cells.
  void Fill(double x, double y, bool gradient, Patch* p) const {
    const size_t n = static_cast<size_t>(p->ni) * p->nj;
    p->w.resize(n);
    if (gradient) {
      p->wx.resize(n);
      p->wy.resize(n);
    }
    if (shape_ == KernelShape::kGaussian) {
      Factors(x, p->i0, p->ni, grid_.x0, &p->gx, &p->gpx);
      Factors(y, p->j0, p->nj, grid_.y0, &p->gy, &p->gpy);
      for (int jj = 0; jj < p->nj; ++jj) {
        const double gy = p->gy[jj], gpy = p->gpy[jj];
        double* w = &p->w[static_cast<size_t>(jj) * p->ni];
        for (int ii = 0; ii < p->ni; ++ii) w[ii] = p->gx[ii] * gy;
        if (gradient) {
          double* wx = &p->wx[static_cast<size_t>(jj) * p->ni];
          double* wy = &p->wy[static_cast<size_t>(jj) * p->ni];
          for (int ii = 0; ii < p->ni; ++ii) {
            wx[ii] = p->gpx[ii] * gy;
            wy[ii] = p->gx[ii] * gpy;
          }
        }
      }
      return;
    }
    // Lucy: W = N (1 + 3q)(1 - q)^3, grad W = -60 / (pi c^4) (1 - q)^2 (r - r_i).
    const double c = lucy_c_, gnorm = 60.0 / (kPi * c * c * c * c);
    for (int jj = 0; jj < p->nj; ++jj) {
      const double dy = grid_.CellY(p->j0 + jj) - y;
      for (int ii = 0; ii < p->ni; ++ii) {
        const double dx = grid_.CellX(p->i0 + ii) - x;
        const size_t k = static_cast<size_t>(jj) * p->ni + ii;
        const double q = std::sqrt(dx * dx + dy * dy) / c;
        double w = 0.0, g = 0.0;
        if (q < 1.0) {
          const double a = 1.0 - q;
          w = lucy_norm_ * (1.0 + 3.0 * q) * a * a * a;
          g = -gnorm * a * a;
        }
        p->w[k] = w;
        if (gradient) {
          p->wx[k] = g * dx;
          p->wy[k] = g * dy;
        }
      }
    }
  }

  bool separable() const { return shape_ == KernelShape::kGaussian; }

  // Gaussian only: the 1D factors at the branch's quadrature points, weights folded
  // into the y factors, so that int_0^1 W ds = sum_q qx[q][i] qy[q][j].
  void SegmentFactors(double ax, double ay, double bx, double by, Patch* p) const {
    for (int q = 0; q < kQuadN; ++q) {
      Factors(ax + kQuadS[q] * (bx - ax), p->i0, p->ni, grid_.x0, &p->qx[q], nullptr);
      Factors(ay + kQuadS[q] * (by - ay), p->j0, p->nj, grid_.y0, &p->qy[q], nullptr);
      for (double& v : p->qy[q]) v *= kQuadW[q];
    }
  }

  // int_0^1 W(r - a - s (b - a)) ds on the patch's cells, into p->w.
  void FillSegment(double ax, double ay, double bx, double by, Patch* p) const {
    const size_t n = static_cast<size_t>(p->ni) * p->nj;
    p->w.assign(n, 0.0);
    if (separable()) {
      SegmentFactors(ax, ay, bx, by, p);
      for (int jj = 0; jj < p->nj; ++jj) {
        double* w = &p->w[static_cast<size_t>(jj) * p->ni];
        for (int q = 0; q < kQuadN; ++q) {
          const double gy = p->qy[q][jj];
          for (int ii = 0; ii < p->ni; ++ii) w[ii] += p->qx[q][ii] * gy;
        }
      }
      return;
    }
    for (int q = 0; q < kQuadN; ++q) {
      const double x = ax + kQuadS[q] * (bx - ax), y = ay + kQuadS[q] * (by - ay);
      for (int jj = 0; jj < p->nj; ++jj) {
        const double dy = grid_.CellY(p->j0 + jj) - y;
        for (int ii = 0; ii < p->ni; ++ii) {
          const double dx = grid_.CellX(p->i0 + ii) - x;
          const double qq = std::sqrt(dx * dx + dy * dy) / lucy_c_;
          if (qq < 1.0) {
            const double a = 1.0 - qq;
            p->w[static_cast<size_t>(jj) * p->ni + ii] +=
                kQuadW[q] * lucy_norm_ * (1.0 + 3.0 * qq) * a * a * a;
          }
        }
      }
    }
  }

 private:
  // The 1D Gaussian factor g(t) and g'(t) at the cell centres t_k = X_k - x. The cells
  // are evenly spaced, so e_k = exp(-t_k^2 / 2w^2) follows from two exponentials by the
  // recurrence e_{k+1} = e_k r_k, r_{k+1} = r_k exp(-h^2 / w^2) (a few ulp over 30 cells).
  void Factors(double x, int k0, int nk, double origin, std::vector<double>* g,
               std::vector<double>* gp) const {
    g->resize(nk);
    if (gp) gp->resize(nk);
    const double h = grid_.cell, inv2w2 = 0.5 / (w_ * w_), invw2 = 1.0 / (w_ * w_);
    const double t0 = origin + (k0 + 0.5) * h - x;
    double e = std::exp(-t0 * t0 * inv2w2);
    double ratio = std::exp(-(2.0 * t0 * h + h * h) * inv2w2);
    const double step = std::exp(-h * h * invw2);
    for (int k = 0; k < nk; ++k) {
      const double t = t0 + k * h;
      const double v = std::fabs(t) <= reach_ ? norm1d_ * e : 0.0;
      (*g)[k] = v;
      if (gp) (*gp)[k] = -t * invw2 * v;
      e *= ratio;
      ratio *= step;
    }
  }

  KernelShape shape_;
  double w_, reach_;
  FieldGrid grid_;
  double norm1d_ = 0.0, lucy_c_ = 0.0, lucy_norm_ = 0.0;
};

}  // namespace furrow::coarse_grain_detail
