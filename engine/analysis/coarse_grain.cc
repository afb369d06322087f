#include "engine/analysis/coarse_grain.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "engine/analysis/grid_kernel.h"
#include "engine/errors.h"

namespace furrow {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using namespace coarse_grain_detail;

// The kernel sums of one or more snapshots, per cell.
struct Sums {
  std::vector<double> phi, rho;
  std::vector<double> px, py;                  // momentum density
  std::vector<double> drx, dry;                // grad rho
  std::vector<double> dpxx, dpxy, dpyx, dpyy;  // d p_a / d x_b
  std::vector<double> kxx, kxy, kyy;           // sum m v v W
  std::vector<double> sxx, sxy, syx, syy;      // contact stress

  void Resize(size_t n, FieldMask m, bool kinetic) {
    phi.assign(n, 0.0);
    rho.assign(n, 0.0);
    if (m & kFieldVelocity) {
      px.assign(n, 0.0);
      py.assign(n, 0.0);
    }
    if (m & kFieldVelocityGradient) {
      for (auto* v : {&drx, &dry, &dpxx, &dpxy, &dpyx, &dpyy}) v->assign(n, 0.0);
    }
    if (m & kFieldStress) {
      for (auto* v : {&sxx, &sxy, &syx, &syy}) v->assign(n, 0.0);
      if (kinetic) {
        for (auto* v : {&kxx, &kxy, &kyy}) v->assign(n, 0.0);
      }
    }
  }
};

void Fail(const std::string& what) { throw InputError("coarse-graining: " + what); }

bool Finite(const std::vector<double>& v) {
  for (double a : v) {
    if (!std::isfinite(a)) return false;
  }
  return true;
}

void Validate(const Snapshot& s, FieldMask m) {
  const size_t n = s.x.size();
  if (n == 0) Fail("the snapshot has no grains");
  if (s.y.size() != n || s.radius.size() != n || s.mass.size() != n)
    Fail("grain arrays disagree in size (x " + std::to_string(n) + ", y " +
         std::to_string(s.y.size()) + ", radius " + std::to_string(s.radius.size()) + ", mass " +
         std::to_string(s.mass.size()) + ")");
  if (!Finite(s.x) || !Finite(s.y)) Fail("a grain position is not finite");
  for (size_t k = 0; k < n; ++k) {
    if (!(s.radius[k] > 0.0) || !(s.mass[k] > 0.0) || !std::isfinite(s.radius[k]) ||
        !std::isfinite(s.mass[k]))
      Fail("grain " + std::to_string(k) + " has radius " + std::to_string(s.radius[k]) +
           " and mass " + std::to_string(s.mass[k]) + " (both must be positive)");
  }
  if (m & kFieldVelocity) {
    if (s.vx.size() != n || s.vy.size() != n) Fail("velocity arrays are missing or short");
    if (!Finite(s.vx) || !Finite(s.vy)) Fail("a grain velocity is not finite");
  }
  if (m & kFieldStress) {
    if (s.contacts.empty() && n > 1)
      Fail("stress was asked for but the snapshot holds no contacts (take it with contacts)");
    for (const ContactForce& c : s.contacts) {
      if (c.i < 0 || static_cast<size_t>(c.i) >= n || (c.j >= 0 && static_cast<size_t>(c.j) >= n))
        Fail("a contact names grain " + std::to_string(c.i) + " / " + std::to_string(c.j) + " of " +
             std::to_string(n));
      if (!std::isfinite(c.fx) || !std::isfinite(c.fy) || !std::isfinite(c.cx) ||
          !std::isfinite(c.cy))
        Fail("the contact of grain " + std::to_string(c.i) + " has a non-finite force or point");
    }
  }
}

// Rows of the kernel sums: d_k[i] += a_k w[i]. Functions of their own because GCC
// vectorises a loop over several arrays only when its parameters say that they do not
// overlap (__restrict on local pointers it ignores here); each element's arithmetic is the
// same either way.
void AddRow(int n, const double* __restrict w, double a, double* __restrict da, double b,
            double* __restrict db) {
  for (int i = 0; i < n; ++i) {
    da[i] += a * w[i];
    db[i] += b * w[i];
  }
}

void AddRow(int n, const double* __restrict w, double a, double* __restrict da, double b,
            double* __restrict db, double c, double* __restrict dc) {
  for (int i = 0; i < n; ++i) {
    da[i] += a * w[i];
    db[i] += b * w[i];
    dc[i] += c * w[i];
  }
}

// A contact's stress row: its branch integral w = sum_q qx_q g_q (engine/analysis/
// grid_kernel.h, SegmentFactors) formed and spent at once.
void AddBranchRow(int n, const double* __restrict qx0, const double* __restrict qx1,
                  const double* __restrict qx2, double g0, double g1, double g2, double txx,
                  double txy, double tyx, double tyy, double* __restrict sxx,
                  double* __restrict sxy, double* __restrict syx, double* __restrict syy) {
  for (int i = 0; i < n; ++i) {
    const double w = qx0[i] * g0 + qx1[i] * g1 + qx2[i] * g2;
    sxx[i] += txx * w;
    sxy[i] += txy * w;
    syx[i] += tyx * w;
    syy[i] += tyy * w;
  }
}

// Adds one snapshot's grain and contact sums to `sums`.
void Accumulate(const Snapshot& s, FieldMask m, const Kernel& kernel, const FieldGrid& grid,
                bool kinetic, Sums* sums, Patch* patch) {
  const bool vel = m & kFieldVelocity, grad = m & kFieldVelocityGradient;
  const bool kin = (m & kFieldStress) && kinetic;
  const size_t nx = static_cast<size_t>(grid.nx);
  for (size_t g = 0; g < s.x.size(); ++g) {
    const double x = s.x[g], y = s.y[g];
    if (!kernel.Block(x, x, y, y, patch)) continue;
    kernel.Fill(x, y, grad, patch);
    const double mass = s.mass[g], area = kPi * s.radius[g] * s.radius[g];
    const double vx = vel || kin ? s.vx[g] : 0.0, vy = vel || kin ? s.vy[g] : 0.0;
    const double mvx = mass * vx, mvy = mass * vy;
    const double mxx = mvx * vx, mxy = mvx * vy, myy = mvy * vy;
    const int ni = patch->ni;
    for (int jj = 0; jj < patch->nj; ++jj) {
      const size_t off = static_cast<size_t>(patch->j0 + jj) * nx + patch->i0;
      const size_t pk = static_cast<size_t>(jj) * ni;
      const double* w = &patch->w[pk];
      AddRow(ni, w, area, &sums->phi[off], mass, &sums->rho[off]);
      if (vel) AddRow(ni, w, mvx, &sums->px[off], mvy, &sums->py[off]);
      if (grad) {
        AddRow(ni, &patch->wx[pk], mass, &sums->drx[off], mvx, &sums->dpxx[off], mvy,
               &sums->dpyx[off]);
        AddRow(ni, &patch->wy[pk], mass, &sums->dry[off], mvx, &sums->dpxy[off], mvy,
               &sums->dpyy[off]);
      }
      if (kin) AddRow(ni, w, mxx, &sums->kxx[off], mxy, &sums->kxy[off], myy, &sums->kyy[off]);
    }
  }
  if (!(m & kFieldStress)) return;

  // A pair may be listed once (a half list) or once from each side: keep one record per
  // unordered pair. f_ji (x) (r_j - r_i) = f_ij (x) (r_i - r_j), so either record will do.
  std::unordered_set<uint64_t> seen;
  seen.reserve(s.contacts.size() * 2);
  for (const ContactForce& c : s.contacts) {
    const size_t i = static_cast<size_t>(c.i);
    double ax = s.x[i], ay = s.y[i], bx, by;
    if (c.j >= 0) {
      const uint32_t lo = static_cast<uint32_t>(std::min(c.i, c.j));
      const uint32_t hi = static_cast<uint32_t>(std::max(c.i, c.j));
      if (!seen.insert(static_cast<uint64_t>(lo) << 32 | hi).second) continue;
      bx = s.x[static_cast<size_t>(c.j)];
      by = s.y[static_cast<size_t>(c.j)];
    } else {
      bx = c.cx;
      by = c.cy;
    }
    // sigma_ab -= f_a l_b int W, l = a - b (from the far end to grain i's centre).
    const double lx = ax - bx, ly = ay - by;
    const double txx = -c.fx * lx, txy = -c.fx * ly, tyx = -c.fy * lx, tyy = -c.fy * ly;
    if (!kernel.Block(std::min(ax, bx), std::max(ax, bx), std::min(ay, by), std::max(ay, by),
                      patch))
      continue;
    const int ni = patch->ni;
    if (kernel.separable()) {
      // Fused: the branch integral of each cell is formed and spent at once.
      kernel.SegmentFactors(ax, ay, bx, by, patch);
      for (int jj = 0; jj < patch->nj; ++jj) {
        const double g0 = patch->qy[0][jj], g1 = patch->qy[1][jj], g2 = patch->qy[2][jj];
        if (g0 == 0.0 && g1 == 0.0 && g2 == 0.0) continue;
        const size_t off = static_cast<size_t>(patch->j0 + jj) * nx + patch->i0;
        AddBranchRow(ni, patch->qx[0].data(), patch->qx[1].data(), patch->qx[2].data(), g0, g1, g2,
                     txx, txy, tyx, tyy, &sums->sxx[off], &sums->sxy[off], &sums->syx[off],
                     &sums->syy[off]);
      }
      continue;
    }
    kernel.FillSegment(ax, ay, bx, by, patch);
    for (int jj = 0; jj < patch->nj; ++jj) {
      const size_t off = static_cast<size_t>(patch->j0 + jj) * nx + patch->i0;
      const double* w = &patch->w[static_cast<size_t>(jj) * ni];
      AddRow(ni, w, txx, &sums->sxx[off], txy, &sums->sxy[off]);
      AddRow(ni, w, tyx, &sums->syx[off], tyy, &sums->syy[off]);
    }
  }
}

// `first` with each grain's velocity replaced by its displacement from `first` to `last`
// over the time between them (grains matched by id; one missing from `last` is left out).
void DisplacementVelocities(const Snapshot& first, const Snapshot& last, Snapshot* out) {
  const double span = last.time - first.time;
  if (!(span > 0.0) || !std::isfinite(span))
    Fail("a window's last snapshot (t = " + std::to_string(last.time) +
         " s) is not after its first (t = " + std::to_string(first.time) + " s)");
  std::unordered_map<uint32_t, size_t> at_end;
  at_end.reserve(last.id.size());
  for (size_t k = 0; k < last.id.size(); ++k) at_end[last.id[k]] = k;
  Snapshot& d = *out;
  d = Snapshot{};
  d.time = first.time;
  d.container_width = first.container_width;
  d.container_height = first.container_height;
  d.grain_density = first.grain_density;
  for (size_t k = 0; k < first.x.size(); ++k) {
    const auto it = at_end.find(first.id.size() == first.x.size() ? first.id[k] : uint32_t(k));
    if (it == at_end.end()) continue;
    d.id.push_back(first.id.empty() ? uint32_t(k) : first.id[k]);
    d.x.push_back(first.x[k]);
    d.y.push_back(first.y[k]);
    d.radius.push_back(first.radius[k]);
    d.mass.push_back(first.mass[k]);
    d.vx.push_back((last.x[it->second] - first.x[k]) / span);
    d.vy.push_back((last.y[it->second] - first.y[k]) / span);
  }
}

double MeanDiameter(const Snapshot& s) {
  double sum = 0.0;
  for (double r : s.radius) sum += 2.0 * r;
  return sum / static_cast<double>(s.radius.size());
}

FieldGrid DefaultGrid(const Snapshot& s, const CoarseGrainOptions& o) {
  if (!(s.container_width > 0.0) || !(s.container_height > 0.0))
    Fail("the snapshot's container is " + std::to_string(s.container_width) + " x " +
         std::to_string(s.container_height) + " m; give its size or an explicit grid");
  FieldGrid g;
  g.cell = std::max(s.container_width / o.nx, s.container_height / o.ny);
  g.nx = o.nx;
  g.ny = o.ny;
  return g;
}

}  // namespace

CoarseGrainer::CoarseGrainer(CoarseGrainOptions o) : options_(std::move(o)) {
  const auto& o2 = options_;
  if (!(o2.width >= 0.0) || !std::isfinite(o2.width))
    Fail("kernel width " + std::to_string(o2.width) + " m must be positive (0 = one diameter)");
  if (!(o2.cutoff >= 1.0) || o2.cutoff > 10.0)
    Fail("kernel cut-off " + std::to_string(o2.cutoff) + " widths is outside [1, 10]");
  if (!(o2.min_packing_fraction >= 0.0 && o2.min_packing_fraction < 1.0))
    Fail("minimum packing fraction " + std::to_string(o2.min_packing_fraction) +
         " is outside [0, 1)");
  if (o2.grid) {
    if (!(o2.grid->cell > 0.0) || o2.grid->nx < 2 || o2.grid->ny < 2 ||
        !std::isfinite(o2.grid->x0) || !std::isfinite(o2.grid->y0))
      Fail("the explicit grid needs a positive cell size and at least 2 x 2 cells");
  } else if (o2.nx < 2 || o2.ny < 2 || o2.nx > 10000 || o2.ny > 10000) {
    Fail("grid " + std::to_string(o2.nx) + " x " + std::to_string(o2.ny) +
         " is outside 2 .. 10000 cells a side");
  }
  if ((o2.fields & ~static_cast<FieldMask>(kFieldAll)) != 0) Fail("unknown field flags");
}

// Scratch kept between calls: fresh multi-megabyte buffers per snapshot cost more in
// page faults than the coarse-graining itself.
struct CoarseGrainer::Scratch {
  Sums sums;
  Sums motion;         // the momentum of the window's displacements
  Snapshot displaced;  // the window's first snapshot with those velocities
  Patch patch;
};

CoarseGrainer::~CoarseGrainer() = default;
CoarseGrainer::CoarseGrainer(CoarseGrainer&&) noexcept = default;
CoarseGrainer& CoarseGrainer::operator=(CoarseGrainer&&) noexcept = default;

CoarseFields CoarseGrainer::Compute(const Snapshot& snapshot) const {
  CoarseFields out;
  Compute(snapshot, &out);
  return out;
}

void CoarseGrainer::Compute(const Snapshot& snapshot, CoarseFields* out) const {
  const Snapshot* one[1] = {&snapshot};
  ComputeAverage(one, out);
}

CoarseFields CoarseGrainer::ComputeAverage(std::span<const Snapshot* const> window) const {
  CoarseFields out;
  ComputeAverage(window, &out);
  return out;
}

void CoarseGrainer::ComputeAverage(std::span<const Snapshot* const> window,
                                   CoarseFields* result) const {
  if (!result) Fail("no output fields given");
  if (window.empty()) Fail("no snapshots to average");
  const FieldMask m = WithDependencies(options_.fields);
  for (const Snapshot* s : window) {
    if (!s) Fail("a null snapshot in the window");
    Validate(*s, m);
  }
  const Snapshot& first = *window.front();
  CoarseFields& out = *result;
  out.grid = options_.grid ? *options_.grid : DefaultGrid(first, options_);
  if (!options_.grid) {
    for (const Snapshot* s : window) {
      if (s->container_width != first.container_width ||
          s->container_height != first.container_height)
        Fail("the snapshots of one window have different containers");
    }
  }
  out.computed = m;
  out.mean_diameter = MeanDiameter(first);
  out.kernel_width = options_.width > 0.0 ? options_.width : out.mean_diameter;
  out.grain_density = first.grain_density;
  out.snapshots = static_cast<int>(window.size());
  if ((m & kFieldInertialNumber) && !(out.grain_density > 0.0))
    Fail("the inertial number needs the grain density; the snapshot gives " +
         std::to_string(out.grain_density));

  const FieldGrid& grid = out.grid;
  const size_t n = grid.size();
  const Kernel kernel(options_.kernel, out.kernel_width, options_.cutoff, grid);
  if (!scratch_) scratch_ = std::make_unique<Scratch>();
  Sums& sums = scratch_->sums;
  Patch& patch = scratch_->patch;
  sums.Resize(n, m, options_.kinetic_stress);
  // Where the velocity comes from the window's displacements (below), the frames' own
  // momentum sums would be thrown away: they are not made (two thirds of the work).
  const bool from_displacement =
      options_.velocity_from_displacement && window.size() >= 2 && (m & kFieldVelocity);
  const FieldMask frame_mask =
      from_displacement ? m & ~FieldMask(kFieldVelocity | kFieldVelocityGradient) : m;
  for (const Snapshot* s : window)
    Accumulate(*s, frame_mask, kernel, grid, options_.kinetic_stress, &sums, &patch);
  if (window.size() > 1) {
    const double inv = 1.0 / static_cast<double>(window.size());
    for (auto* v : {&sums.phi, &sums.rho, &sums.px, &sums.py, &sums.drx, &sums.dry, &sums.dpxx,
                    &sums.dpxy, &sums.dpyx, &sums.dpyy, &sums.kxx, &sums.kxy, &sums.kyy, &sums.sxx,
                    &sums.sxy, &sums.syx, &sums.syy})
      for (double& a : *v) a *= inv;
  }

  // The velocity from each grain's displacement over the window, not its velocity at the
  // snapshots: a grain rattling in its cage (mm/s at kHz in a settled bed) moves a
  // micron, so it adds to V only its amplitude / T, while flow adds all of itself. The
  // momentum is spread from the window's first positions and normalised by the density
  // there, so that V and its gradient come from one consistent set of sums.
  const std::vector<double>* velocity_density = &sums.rho;
  if (from_displacement) {
    Snapshot& d = scratch_->displaced;
    DisplacementVelocities(*window.front(), *window.back(), &d);
    Sums& motion = scratch_->motion;
    const FieldMask motion_mask = m & (kFieldDensity | kFieldVelocity | kFieldVelocityGradient);
    motion.Resize(n, motion_mask, false);
    Accumulate(d, motion_mask, kernel, grid, false, &motion, &patch);
    for (auto [a, b] : {std::pair{&sums.px, &motion.px}, {&sums.py, &motion.py}}) std::swap(*a, *b);
    if (m & kFieldVelocityGradient) {
      for (auto [a, b] : {std::pair{&sums.drx, &motion.drx},
                          {&sums.dry, &motion.dry},
                          {&sums.dpxx, &motion.dpxx},
                          {&sums.dpxy, &motion.dpxy},
                          {&sums.dpyx, &motion.dpyx},
                          {&sums.dpyy, &motion.dpyy}}) {
        std::swap(*a, *b);
      }
    }
    velocity_density = &motion.rho;
  }
  const std::vector<double> rho_v = *velocity_density;

  // Swap rather than copy: the caller's old buffers become the next call's scratch.
  std::swap(out.packing_fraction, sums.phi);
  std::swap(out.density, sums.rho);
  std::vector<char> empty(n);
  for (size_t k = 0; k < n; ++k)
    empty[k] =
        !(out.packing_fraction[k] >= options_.min_packing_fraction) || !(out.density[k] > 0.0);

  auto field = [&](std::vector<double>* v) { v->assign(n, kNaN); };
  if (m & kFieldVelocity) {
    field(&out.vx);
    field(&out.vy);
    for (size_t k = 0; k < n; ++k) {
      if (empty[k]) continue;
      out.vx[k] = sums.px[k] / rho_v[k];
      out.vy[k] = sums.py[k] / rho_v[k];
    }
  }
  if (m & kFieldVelocityGradient) {
    for (auto* v : {&out.grad_xx, &out.grad_xy, &out.grad_yx, &out.grad_yy}) field(v);
    for (size_t k = 0; k < n; ++k) {
      if (empty[k]) continue;
      const double inv = 1.0 / rho_v[k];
      out.grad_xx[k] = (sums.dpxx[k] - out.vx[k] * sums.drx[k]) * inv;
      out.grad_xy[k] = (sums.dpxy[k] - out.vx[k] * sums.dry[k]) * inv;
      out.grad_yx[k] = (sums.dpyx[k] - out.vy[k] * sums.drx[k]) * inv;
      out.grad_yy[k] = (sums.dpyy[k] - out.vy[k] * sums.dry[k]) * inv;
    }
  }
  if (m & kFieldStrainRate) {
    for (auto* v : {&out.strain_xx, &out.strain_xy, &out.strain_yy}) field(v);
  }
  if (m & kFieldVorticity) field(&out.vorticity);
  if (m & kFieldShearRate) field(&out.shear_rate);
  if (m & kFieldStress) {
    for (auto* v : {&out.stress_xx, &out.stress_xy, &out.stress_yx, &out.stress_yy}) field(v);
  }
  if (m & kFieldPressure) field(&out.pressure);
  if (m & kFieldPrincipalStress) field(&out.principal_stress_angle);
  const bool kinetic = options_.kinetic_stress;
  // Each cell's tensors as 2x2 matrices (Eigen): the velocity gradient L gives the strain
  // rate D = (L + L^T) / 2, the vorticity and the shear rate sqrt(2 D':D') (D' the
  // deviator, 2D: D' = D - tr(D) I / 2); the stress sigma gives P = -tr(sigma) / 2 and its
  // principal axes. Empty cells keep NaN.
  for (size_t k = 0; k < n; ++k) {
    if (m & kFieldVelocityGradient) {
      Eigen::Matrix2d l;
      l << out.grad_xx[k], out.grad_xy[k], out.grad_yx[k], out.grad_yy[k];
      const Eigen::Matrix2d d = 0.5 * (l + l.transpose());
      if (m & kFieldStrainRate) {
        out.strain_xx[k] = d(0, 0);
        out.strain_xy[k] = d(0, 1);
        out.strain_yy[k] = d(1, 1);
      }
      if (m & kFieldVorticity) out.vorticity[k] = l(1, 0) - l(0, 1);
      if (m & kFieldShearRate) {
        const Eigen::Matrix2d deviator = d - 0.5 * d.trace() * Eigen::Matrix2d::Identity();
        out.shear_rate[k] = std::sqrt(2.0 * deviator.squaredNorm());
      }
    }
    if (!(m & kFieldStress) || empty[k]) continue;
    Eigen::Matrix2d sigma;
    sigma << sums.sxx[k], sums.sxy[k], sums.syx[k], sums.syy[k];
    if (kinetic) {
      // sum m v' v' W = sum m v v W - rho V V (v' = v - V, sum m v W = rho V).
      const Eigen::Vector2d v(out.vx[k], out.vy[k]);
      Eigen::Matrix2d moment;
      moment << sums.kxx[k], sums.kxy[k], sums.kxy[k], sums.kyy[k];
      sigma -= moment - out.density[k] * v * v.transpose();
    }
    out.stress_xx[k] = sigma(0, 0);
    out.stress_xy[k] = sigma(0, 1);
    out.stress_yx[k] = sigma(1, 0);
    out.stress_yy[k] = sigma(1, 1);
    if (m & kFieldPressure) out.pressure[k] = -0.5 * sigma.trace();
    if (m & kFieldPrincipalStress) {
      // The most compressive axis: the eigenvector of the smallest eigenvalue (tension is
      // positive) of the symmetric part, as an angle from +x in (-pi/2, pi/2].
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(0.5 * (sigma + sigma.transpose()));
      const Eigen::Vector2d axis = eigen.eigenvectors().col(0);
      double angle = std::atan2(axis.y(), axis.x());
      if (angle <= -0.5 * kPi) angle += kPi;
      if (angle > 0.5 * kPi) angle -= kPi;
      out.principal_stress_angle[k] = angle;
    }
  }
  if (m & kFieldInertialNumber) {
    field(&out.inertial_number);
    const double d = out.mean_diameter, rho_g = out.grain_density;
    for (size_t k = 0; k < n; ++k) {
      const double p = out.pressure[k];
      if (p > 0.0 && std::isfinite(out.shear_rate[k]))
        out.inertial_number[k] = out.shear_rate[k] * d / std::sqrt(p / rho_g);
    }
  }
  // Fields not computed this time are left empty, not stale.
  auto drop = [&](FieldMask flag, std::initializer_list<std::vector<double>*> v) {
    if (!(m & flag))
      for (auto* a : v) a->clear();
  };
  drop(kFieldVelocity, {&out.vx, &out.vy});
  drop(kFieldVelocityGradient, {&out.grad_xx, &out.grad_xy, &out.grad_yx, &out.grad_yy});
  drop(kFieldStrainRate, {&out.strain_xx, &out.strain_xy, &out.strain_yy});
  drop(kFieldVorticity, {&out.vorticity});
  drop(kFieldShearRate, {&out.shear_rate});
  drop(kFieldStress, {&out.stress_xx, &out.stress_xy, &out.stress_yx, &out.stress_yy});
  drop(kFieldPressure, {&out.pressure});
  drop(kFieldInertialNumber, {&out.inertial_number});
  drop(kFieldPrincipalStress, {&out.principal_stress_angle});
}

double BranchKernelIntegral(const CoarseGrainOptions& options, double width, double px, double py,
                            double ax, double ay, double bx, double by) {
  FieldGrid g;
  g.cell = 1.0;
  g.x0 = px - 0.5;
  g.y0 = py - 0.5;
  g.nx = 1;
  g.ny = 1;
  const Kernel kernel(options.kernel, width, options.cutoff, g);
  Patch p;
  if (!kernel.Block(std::min(ax, bx), std::max(ax, bx), std::min(ay, by), std::max(ay, by), &p))
    return 0.0;
  kernel.FillSegment(ax, ay, bx, by, &p);
  return p.w[0];
}

}  // namespace furrow
