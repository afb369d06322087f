#include "engine/analysis/wedge_model.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include "engine/errors.h"
#include "engine/units.h"

namespace furrow {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;

void Fail(const std::string& what) { throw InputError("wedge model: " + what); }

// cot A + cot alpha_r: the pile's base per unit height (plate side plus slope side).
double Spread(const WedgeModelParams& p) {
  return 1.0 / std::tan(p.angle) + 1.0 / std::tan(p.repose);
}

}  // namespace

void ValidateWedgeModel(const WedgeModelParams& p) {
  if (!(p.angle > 0.0 && p.angle < kPi))
    Fail("angle A = " + DegreesText(p.angle) + " is outside (0, 180) deg");
  if (!(p.depth > 0.0) || !std::isfinite(p.depth))
    Fail("depth Z = " + std::to_string(p.depth) + " m must be positive");
  if (!(p.repose > 0.0 && p.repose < 0.5 * kPi))
    Fail("angle of repose = " + DegreesText(p.repose) + " is outside (0, 90) deg");
  if (!(p.friction_angle >= 0.0 && p.friction_angle < 0.5 * kPi))
    Fail("friction angle phi_d = " + DegreesText(p.friction_angle) + " is outside [0, 90) deg");
  if (!(p.bulk_density > 0.0) || !std::isfinite(p.bulk_density))
    Fail("bulk density = " + std::to_string(p.bulk_density) + " kg/m^3 must be positive");
  if (!(p.gravity > 0.0) || !std::isfinite(p.gravity))
    Fail("gravity = " + std::to_string(p.gravity) + " m/s^2 must be positive");
  // A bulldozer blade (A > 90) steeper than the repose slope on its face side would
  // leave no room for a pile: cot A + cot alpha_r must be positive.
  if (!(Spread(p) > 0.0))
    Fail("A = " + DegreesText(p.angle) + " and alpha_r = " + DegreesText(p.repose) +
         " give no pile (cot A + cot alpha_r <= 0: A must be below 180 deg - alpha_r)");
}

double PassiveWedgeAngle(double friction) { return 0.25 * kPi - 0.5 * std::atan(friction); }

double PassiveWedgeReach(double depth, double friction) {
  return depth / std::tan(PassiveWedgeAngle(friction));
}

// Eq. (3): the pile above the undisturbed surface holds the area the plate swept, x Z
// (no change of density), in a triangle of height h and base h (cot A + cot alpha_r).
double PileHeight(const WedgeModelParams& p, double x) {
  if (!(x >= 0.0)) return kNaN;
  return std::sqrt(2.0 * x * p.depth / Spread(p));
}

// Eq. (4): the pile triangle plus the triangle between the plate, the undisturbed
// surface and the band from the lower edge to the toe: S = h/2 (h + Z)(cot A + cot alpha_r).
double WedgeArea(const WedgeModelParams& p, double x) {
  const double h = PileHeight(p, x);
  return 0.5 * h * (h + p.depth) * Spread(p);
}

// Eq. (5): the band from the lower edge to the toe, Z below and
// h (cot A + cot alpha_r) + Z cot A ahead of it.
double BandAngle(const WedgeModelParams& p, double x) {
  const double h = PileHeight(p, x);
  return std::atan2(p.depth, h * Spread(p) + p.depth / std::tan(p.angle));
}

// Eq. (6), derived by limit equilibrium of the wedge (per unit length):
//
// Forces on the wedge, x forward (the plate's motion), y up:
//  - its weight (0, -W), W = S rho* g;
//  - the frictionless plate's push, normal to the face into the wedge: P (sin A, -cos A)
//    (the face runs along (cos A, sin A) from the lower edge);
//  - the reaction of the bed below the band (the line at angle theta from the lower
//    edge): a normal part N (-sin theta, cos theta) into the wedge and, the wedge
//    sliding up the band along (cos theta, sin theta), friction -mu N (cos theta, sin theta)
//    with mu = tan phi_d at limit equilibrium.
// Balance:
//   x:  P sin A - N (sin theta + mu cos theta) = 0
//   y: -P cos A + N (cos theta - mu sin theta) - W = 0
// The first gives N = P sin A / (sin theta + mu cos theta); into the second:
//   P = W (sin theta + mu cos theta) /
//       [sin A (cos theta - mu sin theta) - cos A (sin theta + mu cos theta)]
//     = W sin(theta + phi_d) / sin(A - theta - phi_d).
// At A = 90 deg (sin A = 1, cos A = 0) this is P = W (sin theta + mu cos theta) /
// (cos theta - mu sin theta), Eq. (1) with m = S rho*. The printed Eq. (6) has
// (cos theta + mu sin theta) in the first bracket, which at A = 90 deg does not give
// Eq. (1). Drag and lift are the plate's share of -P (sin A, -cos A): Eqs. (7), (8).
// The push is finite only while theta + phi_d < A; for a small x (a short pile, theta
// near A) the wedge cannot slide and the model has no answer (NaN).
double TotalForce(const WedgeModelParams& p, double x) {
  if (!(x >= 0.0)) return kNaN;
  const double s = WedgeArea(p, x);
  if (s == 0.0) return 0.0;
  const double t = BandAngle(p, x), mu = std::tan(p.friction_angle);
  const double sa = std::sin(p.angle), ca = std::cos(p.angle);
  const double st = std::sin(t), ct = std::cos(t);
  const double numerator = st + mu * ct;
  const double first = p.form == WedgeForm::kDerived ? ct - mu * st : ct + mu * st;
  const double bracket = sa * first - ca * numerator;
  if (!(bracket > 0.0)) return kNaN;
  return s * p.bulk_density * p.gravity * numerator / bracket;
}

WedgePoint EvaluateWedge(const WedgeModelParams& p, double x) {
  WedgePoint w;
  w.x = x;
  w.h = PileHeight(p, x);
  w.area = WedgeArea(p, x);
  w.theta = BandAngle(p, x);
  w.force = TotalForce(p, x);
  w.drag = w.force * std::sin(p.angle);  // Eq. (7)
  w.lift = w.force * std::cos(p.angle);  // Eq. (8)
  return w;
}

std::vector<WedgePoint> WedgeModelCurve(const WedgeModelParams& p, double travel, int points) {
  ValidateWedgeModel(p);
  if (!(travel > 0.0) || !std::isfinite(travel))
    Fail("travel = " + std::to_string(travel) + " m must be positive");
  if (points < 2 || points > 10000000)
    Fail("points = " + std::to_string(points) + " is outside 2 .. 1e7");
  std::vector<WedgePoint> curve;
  curve.reserve(static_cast<size_t>(points));
  for (int k = 0; k < points; ++k) {
    // The last x is exactly the travel, not a rounded sum.
    const double x = k + 1 == points ? travel : travel * k / (points - 1);
    curve.push_back(EvaluateWedge(p, x));
  }
  return curve;
}

std::string FormatWedgeCurveCsv(const std::vector<WedgePoint>& curve) {
  std::string out = "x_m,h_m,S_m2,theta_deg,F_N,drag_N,lift_N\n";
  char line[256];
  auto num = [](double v, char* buf, size_t n) {
    if (std::isnan(v)) {
      std::snprintf(buf, n, "nan");
    } else {
      std::snprintf(buf, n, "%.9g", v);
    }
  };
  for (const WedgePoint& w : curve) {
    char f[7][32];
    const double v[7] = {w.x, w.h, w.area, Degrees(w.theta), w.force, w.drag, w.lift};
    for (int k = 0; k < 7; ++k) num(v[k], f[k], sizeof f[k]);
    std::snprintf(line, sizeof line, "%s,%s,%s,%s,%s,%s,%s\n", f[0], f[1], f[2], f[3], f[4], f[5],
                  f[6]);
    out += line;
  }
  return out;
}

}  // namespace furrow
