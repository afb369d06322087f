// Synthetic snapshots for the analysis tests: lattices with imposed velocity fields and a
// hexagonal bed whose contact forces are in exact static equilibrium under gravity.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "engine/snapshot.h"

namespace furrow::testing {

inline constexpr double kPi = 3.14159265358979323846;

// For RecordProperty: three significant digits in scientific form.
inline std::string Sci(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3e", value);
  return text;
}

// A triangular (hexagonal) lattice of touching disks of radius r: `rows` horizontal rows
// sqrt(3) r apart, `cols` disks 2r apart per row, odd rows shifted by r. Row 0's centres
// are at y = r, column 0's at x = 0 (even rows) or r (odd rows), so the lattice is
// periodic in x with period 2 r cols. Packing fraction pi / (2 sqrt 3) = 0.9069.
inline Snapshot HexLattice(int cols, int rows, double r, double density, double width = 0.6,
                           double height = 0.3) {
  Snapshot s;
  s.container_width = width;
  s.container_height = height;
  s.grain_density = density;
  const double m = density * kPi * r * r;
  for (int k = 0; k < rows; ++k) {
    for (int c = 0; c < cols; ++c) {
      s.id.push_back(static_cast<uint32_t>(s.x.size()));
      s.x.push_back(2.0 * r * c + ((k % 2) ? r : 0.0));
      s.y.push_back(r + k * std::sqrt(3.0) * r);
      s.radius.push_back(r);
      s.mass.push_back(m);
    }
  }
  const size_t n = s.x.size();
  s.vx.assign(n, 0.0);
  s.vy.assign(n, 0.0);
  s.omega.assign(n, 0.0);
  s.dx.assign(n, 0.0);
  s.dy.assign(n, 0.0);
  s.free_surface = r + (rows - 1) * std::sqrt(3.0) * r + 0.5 * std::sqrt(3.0) * r;
  return s;
}

// Sets every grain's velocity to v(x, y).
inline void ImposeVelocity(Snapshot* s,
                           const std::function<void(double, double, double*, double*)>& v) {
  for (size_t k = 0; k < s->x.size(); ++k) v(s->x[k], s->y[k], &s->vx[k], &s->vy[k]);
}

// The hexagonal lattice as a bed at rest under gravity g, with contact forces in exact
// static equilibrium, periodic in x (period 2 r cols), on a frictionless bottom wall.
//
// Row k (0 = bottom) of `rows` carries on each grain its own weight plus what the two
// grains above pass down, so in the periodic lattice every grain of row k pushes
// T_k = (rows - k) m g down. It sends T_k / 2 through each of its two lower contacts,
// which point at 60 degrees from the horizontal: normal force N_k = T_k / sqrt 3, with
// horizontal parts +-T_k / (2 sqrt 3) that cancel on every grain. Row 0 rests on the
// bottom wall with T_0. Each row also carries a horizontal compression H_k between
// neighbours (any value keeps the balance: it is statically indeterminate); we choose
// it so that sigma_xx = K sigma_yy: the diagonal contacts give sigma_xx = sigma_yy / 3
// (f (x) l with f || l at 60 degrees: cos^2 / sin^2 = 1/3), a horizontal pair per
// lattice cell (area 2 sqrt(3) r^2) adds -2 r H / (2 sqrt(3) r^2), so
// H_k = (K - 1/3) rho_b g depth_k sqrt(3) r with depth_k = surface - y_k. K = 1 is a
// hydrostatic state (P = rho_b g depth); K = 1/3 has no horizontal forces.
// Pairs across the periodic seam are stored as two boundary contacts (j = kWallLeft /
// kWallRight) at the pair's contact point, which gives the same f (x) l on the branch.
inline Snapshot EquilibriumHexBed(int cols, int rows, double r, double density, double g,
                                  double k_ratio, double width = 0.6, double height = 0.3) {
  Snapshot s = HexLattice(cols, rows, r, density, width, height);
  const double m = density * kPi * r * r;
  const double s3 = std::sqrt(3.0);
  const double period = 2.0 * r * cols;
  const double rho_b = m / (2.0 * s3 * r * r);
  auto index = [&](int k, int c) { return k * cols + ((c % cols) + cols) % cols; };

  // Force f on grain a from grain b (equal and opposite on b), with b's position
  // shifted by `shift` (the periodic image).
  auto pair = [&](int a, int b, double shift, double fx, double fy) {
    const double ax = s.x[a], ay = s.y[a], bx = s.x[b] + shift, by = s.y[b];
    const double cx = 0.5 * (ax + bx), cy = 0.5 * (ay + by);
    if (shift == 0.0) {
      s.contacts.push_back({a, b, fx, fy, cx, cy});
      return;
    }
    s.contacts.push_back({a, shift > 0.0 ? kWallRight : kWallLeft, fx, fy, cx, cy});
    s.contacts.push_back({b, shift > 0.0 ? kWallLeft : kWallRight, -fx, -fy, cx - shift, cy});
  };

  for (int k = 0; k < rows; ++k) {
    const double t = (rows - k) * m * g;
    const double depth = s.free_surface - s.y[index(k, 0)];
    const double h = (k_ratio - 1.0 / 3.0) * rho_b * g * depth * s3 * r;
    for (int c = 0; c < cols; ++c) {
      const int a = index(k, c);
      // Right-hand neighbour: it pushes a to the left with H.
      const int right = index(k, c + 1);
      pair(a, right, c + 1 == cols ? period : 0.0, -h, 0.0);
      if (k == 0) {
        s.contacts.push_back({a, kWallBottom, 0.0, t, s.x[a], 0.0});
        continue;
      }
      // The two grains below: columns c - 1, c (odd rows sit on c, c + 1).
      const int cl = (k % 2) ? c : c - 1, cr = cl + 1;
      const double vn = 0.5 * t;  // vertical share per lower contact
      // Lower-left neighbour pushes a up and to the right; lower-right up and left.
      pair(a, index(k - 1, cl), cl < 0 ? -period : 0.0, vn / s3, vn);
      pair(a, index(k - 1, cr), cr >= cols ? period : 0.0, -vn / s3, vn);
    }
  }
  return s;
}

// Small random velocities (uniform in [-a, a] per component), as a bed that has settled
// but not quite stopped.
inline void AddVelocityNoise(Snapshot* s, double amplitude, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  for (size_t k = 0; k < s->x.size(); ++k) {
    s->vx[k] += u(rng);
    s->vy[k] += u(rng);
  }
}

}  // namespace furrow::testing
