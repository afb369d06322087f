// The paper's continuum wedge model of the inclined plate (Eqs. 3-8): the grains the
// plate has swept up form a pile against its face; a rigid wedge bounded by the face,
// a straight shear band from the plate's lower edge to the pile's toe and the pile's
// surface slides up the band, resisted by friction at the dynamic friction angle phi_d.
//
// Everything is per unit length of plate (2D, grains are 1 m cylinders): S in m^2,
// forces in N for a plate 1 m long. SI units and radians; degrees only in the CSV.
//
// Eq. (6) as printed reads F = S rho* (mu cos t + sin t) /
// [sin A (cos t + mu sin t) - cos A (mu cos t + sin t)]. Two corrections:
//  - S rho* is a mass per length; the weight is S rho* g (the printed equation omits g).
//  - Limit equilibrium of the wedge (derived in wedge_model.cc) gives (cos t - mu sin t)
//    in the first bracket, and at A = 90 deg reduces to Eq. (1), which the printed form
//    does not. The derived form is the default; the printed one is kept selectable.
#pragma once

#include <string>
#include <vector>

#include "engine/analysis/analysis_options.h"
#include "engine/units.h"

namespace furrow {

struct WedgeModelParams {
  double angle = Radians(45.0);           // A, plate from the horizontal, (0, pi)
  double depth = 0.08;                    // m, Z, free surface to the plate's lower edge
  double repose = Radians(25.0);          // alpha_r, the pile's front slope, (0, pi/2)
  double friction_angle = Radians(12.0);  // phi_d (mu_d = tan phi_d), [0, pi/2)
  double bulk_density = 0.84 * 2550.0;    // kg/m^3, rho* (packing fraction x grain density)
  double gravity = 9.81;                  // m/s^2, g
  WedgeForm form = WedgeForm::kDerived;
};

// One point of the model curve at plate displacement x.
struct WedgePoint {
  double x = 0.0;      // m, plate displacement
  double h = 0.0;      // m, pile-up height, Eq. (3)
  double area = 0.0;   // m^2, wedge area S, Eq. (4)
  double theta = 0.0;  // rad, shear-band angle, Eq. (5)
  double force = 0.0;  // N, total force normal to the plate, Eq. (6); NaN where the wedge
                       // cannot slide (the bracket <= 0: theta + phi_d >= A in the derived
                       // form, the equilibrium needs an infinite push)
  double drag = 0.0;   // N, F sin A, Eq. (7)
  double lift = 0.0;   // N, F cos A, Eq. (8)
};

// Throws InputError naming the parameter when one is out of range.
void ValidateWedgeModel(const WedgeModelParams& p);

double PileHeight(const WedgeModelParams& p, double x);  // Eq. (3), m
double WedgeArea(const WedgeModelParams& p, double x);   // Eq. (4), m^2
double BandAngle(const WedgeModelParams& p, double x);   // Eq. (5), rad
// Eq. (6) with the weight S rho* g, N per m of plate. 0 at x = 0 (no wedge); NaN where
// the bracket in the denominator is <= 0 (see WedgePoint::force).
double TotalForce(const WedgeModelParams& p, double x);
WedgePoint EvaluateWedge(const WedgeModelParams& p, double x);  // Eqs. (3)-(8)

// Coulomb's passive wedge of a vertical wall (Eq. 1): the band rises at
// theta0 = pi/4 - phi/2 with phi = atan(mu) (paper, text after Eq. 1), rad ...
double PassiveWedgeAngle(double friction);
// ... and meets the surface Z / tan(theta0) ahead of the wall's foot, m.
double PassiveWedgeReach(double depth, double friction);

// The model on `points` evenly spaced x from 0 to `travel` (both ends included).
// Throws InputError for bad parameters, travel <= 0 or points < 2.
std::vector<WedgePoint> WedgeModelCurve(const WedgeModelParams& p, double travel, int points = 101);

// The curve as CSV: a header row, then one row per point, SI units, angles in degrees:
// x_m,h_m,S_m2,theta_deg,F_N,drag_N,lift_N (NaN written as "nan").
std::string FormatWedgeCurveCsv(const std::vector<WedgePoint>& curve);

}  // namespace furrow
