// Coarse-grained continuum fields (density, velocity, strain rate, stress, pressure,
// inertial number) of a snapshot on a regular grid, after Goldhirsch (2010) and
// Weinhart et al. (2012): every grain spreads its mass and momentum with a kernel W,
// every contact spreads f (x) l along its branch line.
//
// Conventions (SI units throughout):
// - Arrays are row-major over the grid, index j * nx + i (i along x, j along y),
//   value at the cell centre. Cells whose packing fraction is below
//   min_packing_fraction hold NaN in every field except packing_fraction and density.
// - Velocity gradient L_ab = d v_a / d x_b from the analytic gradients of the kernel:
//   L = (grad p - v (x) grad rho) / rho, p the coarse momentum density. No finite
//   differences on the grid, so the grid spacing does not enter.
// - Strain rate D = (L + L^T) / 2; vorticity omega_z = dvy/dx - dvx/dy (2 Omega for a
//   rigid rotation at rate Omega); shear rate gamma_dot = sqrt(2 D':D') with the 2D
//   deviator D' = D - tr(D) I / 2, which gives gamma_dot for simple shear v_x = gamma_dot y.
// - Stress: mechanics sign, tension positive. Contact part
//   sigma_ab = -sum_c f_a l_b int_0^1 W(r - r_i + s l) ds, f the force on grain i,
//   l = r_i - r_j (grain-grain, along the branch line i -> j) or l = r_i - c (wall or
//   plate contact at point c, branch from the contact point to the centre). Kinetic part
//   -sum m v' (x) v' W with v' = v_i - v(r). Pressure P = -tr(sigma) / 2, compression
//   positive. Inertial number I = gamma_dot d / sqrt(P / rho_grain), d the mean grain
//   diameter; NaN where P <= 0. The tensors of a cell are handled as 2x2 Eigen matrices
//   (strain rate, deviator, principal axes); the kernel sums stay plain arrays.
// - 2D sums over grains that are 1 m cylinders: sum m W is kg/m^2 and sum f l W is N/m,
//   which for the 1 m deep bed are the density in kg/m^3 and the stress in Pa.
// - Near the container walls and the free surface part of each kernel falls outside
//   the material, so densities and stresses drop there over ~ one cut-off radius: read
//   the fields away from the edges.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "engine/analysis/analysis_options.h"
#include "engine/analysis/field_grid.h"
#include "engine/snapshot.h"

namespace furrow {

struct CoarseGrainOptions {
  KernelShape kernel = KernelShape::kGaussian;
  double width = 0.0;  // m, w; 0 = one mean grain diameter of the (first) snapshot
  // Kernel reach in widths. The Gaussian is cut (and renormalised) at 4 w: a cut at 3 w
  // leaves ~1 % of the kernel in a sharp edge that ripples the velocity gradient of a
  // rigid rotation by ~5 % on a lattice one w apart; at 4 w the ripple is ~0.2 %.
  double cutoff = 4.0;
  int nx = 200, ny = 100;         // grid over the container (square cells: the larger)
  std::optional<FieldGrid> grid;  // an explicit grid instead of nx x ny over the container
  FieldMask fields = kFieldAll;
  double min_packing_fraction = 0.25;  // cells below it are NaN (except phi and rho)
  bool kinetic_stress = true;          // add the velocity-fluctuation part to the stress
  // Over a window of snapshots (ComputeAverage), take each grain's velocity as its
  // displacement between the first and the last over the time between them, so that
  // elastic rattling is not read as flow (SPEC: velocity from displacements over a time
  // window); false: average the snapshots' own velocities.
  bool velocity_from_displacement = true;
};

struct CoarseFields {
  FieldGrid grid;
  FieldMask computed = 0;      // the fields filled (asked plus what they need)
  double kernel_width = 0.0;   // m, the w used
  double mean_diameter = 0.0;  // m, d in the inertial number
  double grain_density = 0.0;  // kg/m^3, rho_grain in the inertial number
  int snapshots = 0;           // averaged over this many snapshots

  std::vector<double> packing_fraction;  // 1
  std::vector<double> density;           // kg/m^3 (of the 1 m deep bed)
  std::vector<double> vx, vy;            // m/s
  // L_ab = d v_a / d x_b, 1/s
  std::vector<double> grad_xx, grad_xy, grad_yx, grad_yy;
  std::vector<double> strain_xx, strain_xy, strain_yy;  // 1/s, D (symmetric)
  std::vector<double> vorticity;                        // 1/s, dvy/dx - dvx/dy
  std::vector<double> shear_rate;                       // 1/s, sqrt(2 D':D')
  // Pa, sigma_ab: xy is the x component of the force on a face of normal y.
  std::vector<double> stress_xx, stress_xy, stress_yx, stress_yy;
  std::vector<double> pressure;         // Pa, -tr(sigma)/2, compression positive
  std::vector<double> inertial_number;  // 1
  // rad from +x, in (-pi/2, pi/2]: the axis of the most compressive principal stress
  // (horizontal ahead of a plate pushing a Coulomb passive wedge).
  std::vector<double> principal_stress_angle;

  bool Has(FieldFlag f) const { return (computed & f) != 0; }
};

// Keeps scratch buffers between calls, so one CoarseGrainer must not be used by two
// threads at once (make one per thread).
class CoarseGrainer {
 public:
  // Throws InputError on bad options (non-positive width or cut-off, grid
  // too small, minimum packing fraction outside [0, 1)).
  explicit CoarseGrainer(CoarseGrainOptions options = {});
  ~CoarseGrainer();
  CoarseGrainer(CoarseGrainer&&) noexcept;
  CoarseGrainer& operator=(CoarseGrainer&&) noexcept;

  // Fields of one snapshot. Throws InputError with the reason on a bad
  // snapshot (array sizes that disagree, no grains, non-finite values, contacts that
  // name a missing grain, stress asked without contacts, container of zero size).
  CoarseFields Compute(const Snapshot& snapshot) const;

  // Fields over a time window: the kernel sums (mass, stress) are averaged first and the
  // pressure and inertial number formed from those averages; the velocity and its
  // gradient come from the grains' displacements over the window (or from the averaged
  // momentum: CoarseGrainOptions::velocity_from_displacement). The snapshots must be in
  // time order and have the same container (and so the same grid).
  CoarseFields ComputeAverage(std::span<const Snapshot* const> window) const;

  // The same into `out`, reusing its buffers (cheaper for a run of snapshots).
  void Compute(const Snapshot& snapshot, CoarseFields* out) const;
  void ComputeAverage(std::span<const Snapshot* const> window, CoarseFields* out) const;

  const CoarseGrainOptions& options() const { return options_; }

 private:
  struct Scratch;
  CoarseGrainOptions options_;
  mutable std::unique_ptr<Scratch> scratch_;
};

// The kernel's integral along a segment, int_0^1 W(p - a - s (b - a)) ds, as the
// grainer evaluates it (3-point Gauss-Legendre over the product kernel); exposed for
// the tests that hold it against the closed form.
double BranchKernelIntegral(const CoarseGrainOptions& options, double width, double px, double py,
                            double ax, double ay, double bx, double by);

}  // namespace furrow
