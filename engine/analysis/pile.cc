#include "engine/analysis/pile.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <stdexcept>
#include <utility>

#include "engine/analysis/least_squares.h"
#include "engine/errors.h"

namespace furrow {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void Fail(const std::string& what) { throw InputError("pile: " + what); }

void Validate(const Snapshot& s) {
  const size_t n = s.x.size();
  if (n == 0) Fail("the snapshot has no grains");
  if (s.y.size() != n || s.radius.size() != n || s.mass.size() != n)
    Fail("grain arrays disagree in size");
  if (!(s.container_width > 0.0)) Fail("the container has no width");
}

double MeanDiameter(const Snapshot& s) {
  double sum = 0.0;
  for (double r : s.radius) sum += 2.0 * r;
  return sum / static_cast<double>(s.radius.size());
}

void CheckPlate(const PlatePose& p) {
  if (!(p.length > 0.0)) Fail("the plate has zero length");
}

}  // namespace

SurfaceProfile FreeSurfaceProfile(const Snapshot& s, double column_width, const PlatePose* plate,
                                  double origin) {
  Validate(s);
  SurfaceProfile p;
  p.x0 = origin;
  p.dx = column_width > 0.0 ? column_width : MeanDiameter(s);
  const int n = static_cast<int>(std::ceil(s.container_width / p.dx));
  if (n < 1 || n > 1000000) Fail("column width " + std::to_string(p.dx) + " m is unusable");
  p.height.assign(n, kNaN);
  p.top_x.assign(n, kNaN);
  if (plate) CheckPlate(*plate);
  for (size_t g = 0; g < s.x.size(); ++g) {
    // Only grains on the face's side (the side the plate moves towards) count.
    if (plate && plate->FaceSide(s.x[g], s.y[g]) <= 0.0) continue;
    const double k = std::floor((s.x[g] - p.x0) / p.dx);
    if (!(k >= 0.0 && k < n)) continue;
    const int c = static_cast<int>(k);
    const double top = s.y[g] + s.radius[g];
    if (std::isnan(p.height[c]) || top > p.height[c]) {
      p.height[c] = top;
      p.top_x[c] = s.x[g];
    }
  }
  return p;
}

SurfaceProfile AveragedFrontProfile(std::span<const Snapshot* const> window, double column_width) {
  if (window.empty()) Fail("no snapshots to average");
  const Snapshot& first = *window.front();
  Validate(first);
  const double dx = column_width > 0.0 ? column_width : MeanDiameter(first);
  SurfaceProfile sum;
  std::vector<int> count;
  for (const Snapshot* s : window) {
    const double shift = s->plate.lower_x - first.plate.lower_x;
    const SurfaceProfile p = FreeSurfaceProfile(*s, dx, &s->plate, shift);
    if (sum.height.empty()) {
      sum.x0 = 0.0;
      sum.dx = dx;
      sum.height.assign(p.height.size(), 0.0);
      sum.top_x.assign(p.height.size(), 0.0);
      count.assign(p.height.size(), 0);
    }
    for (size_t c = 0; c < p.height.size() && c < sum.height.size(); ++c) {
      if (std::isnan(p.height[c])) continue;
      sum.height[c] += p.height[c];
      sum.top_x[c] += p.top_x[c] - shift;
      ++count[c];
    }
  }
  for (size_t c = 0; c < sum.height.size(); ++c) {
    sum.height[c] = count[c] ? sum.height[c] / count[c] : kNaN;
    sum.top_x[c] = count[c] ? sum.top_x[c] / count[c] : kNaN;
  }
  return sum;
}

namespace {

PileAnalysis AnalyseWithProfile(const Snapshot& s, SurfaceProfile profile, double band_angle,
                                double gravity, const PileOptions& o) {
  PileAnalysis a;
  a.surface_y = o.surface_y > 0.0 ? o.surface_y : s.free_surface;
  if (!(a.surface_y > 0.0))
    Fail("no undisturbed surface height (the snapshot's free_surface is " +
         std::to_string(s.free_surface) + " m)");
  const double d = MeanDiameter(s);
  a.profile = std::move(profile);
  const SurfaceProfile& p = a.profile;

  // Pile height: the highest front column ahead of the plate's lower edge.
  int peak = -1;
  const int n = static_cast<int>(p.height.size());
  for (int k = 0; k < n; ++k) {
    if (std::isnan(p.height[k]) || p.ColumnX(k) + 0.5 * p.dx < s.plate.lower_x) continue;
    if (peak < 0 || p.height[k] > p.height[peak]) peak = k;
  }
  a.height = peak >= 0 ? p.height[peak] - a.surface_y : kNaN;
  a.peak_x = peak >= 0 ? p.top_x[peak] : kNaN;

  // Front slope: from the peak forward while the profile stays above fit_low h; keep
  // the columns between fit_low h and fit_high h and fit y = c0 + c1 x.
  const double min_h = o.min_height > 0.0 ? o.min_height : d;
  if (!(a.height >= min_h)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "the pile is %.4f m high, below the %.4f m needed for a slope",
                  a.height, min_h);
    a.message = buf;
  } else {
    std::vector<double> xs, ys;
    for (int k = peak; k < n; ++k) {
      if (std::isnan(p.height[k])) continue;
      const double rel = p.height[k] - a.surface_y;
      if (rel < o.fit_low * a.height) break;
      if (rel > o.fit_high * a.height) continue;
      xs.push_back(p.top_x[k]);
      ys.push_back(p.height[k]);
    }
    const LineFit line = FitLine(xs, ys);
    a.fit_points = line.points;
    if (a.fit_points < std::max(o.min_fit_points, 3) || !line.ok) {
      a.message = "only " + std::to_string(a.fit_points) + " columns on the front slope between " +
                  std::to_string(o.fit_low) + " and " + std::to_string(o.fit_high) +
                  " of the pile height";
    } else {
      a.fit_rms = line.rms;
      if (!(line.slope < 0.0)) {
        a.message =
            "the front slope does not descend (fitted slope " + std::to_string(line.slope) + ")";
      } else {
        a.has_repose = true;
        a.repose = std::atan(-line.slope);
        // d(atan s)/ds = 1 / (1 + s^2).
        a.repose_sigma = line.sigma_slope / (1.0 + line.slope * line.slope);
        a.toe_x = (a.surface_y - line.intercept) / line.slope;
      }
    }
  }

  // Wedge: in front of the face and either above the undisturbed surface or above the
  // band line from the lower edge, (x - x0) sin t - (y - y0) cos t < 0.
  a.band_angle = band_angle;
  const bool band = std::isfinite(band_angle);
  const double st = band ? std::sin(band_angle) : 0.0, ct = band ? std::cos(band_angle) : 0.0;
  for (size_t g = 0; g < s.x.size(); ++g) {
    const double x = s.x[g], y = s.y[g];
    if (s.plate.FaceSide(x, y) <= 0.0) continue;
    const bool above_surface = y > a.surface_y;
    const bool above_band = band && (x - s.plate.lower_x) * st - (y - s.plate.lower_y) * ct < 0.0;
    if (above_surface) a.pile_mass += s.mass[g];
    if (above_surface || above_band) {
      a.wedge_mass += s.mass[g];
      ++a.wedge_grains;
    }
  }
  const double weight = a.wedge_mass * gravity;
  auto log_ratio = [&](double f) { return f > 0.0 && weight > 0.0 ? std::log(f / weight) : kNaN; };
  a.log_drag_ratio = log_ratio(s.drag);
  a.log_lift_ratio = log_ratio(s.lift);
  a.log_force_ratio = log_ratio(std::hypot(s.drag, s.lift));
  return a;
}

}  // namespace

PileAnalysis AnalysePile(const Snapshot& s, double band_angle, double gravity,
                         const PileOptions& o) {
  Validate(s);
  CheckPlate(s.plate);
  return AnalyseWithProfile(s, FreeSurfaceProfile(s, o.column_width, &s.plate), band_angle, gravity,
                            o);
}

PileAnalysis AnalysePile(std::span<const Snapshot* const> window, double band_angle, double gravity,
                         const PileOptions& o) {
  if (window.empty()) Fail("no snapshots to average");
  const Snapshot& first = *window.front();
  Validate(first);
  CheckPlate(first.plate);
  return AnalyseWithProfile(first, AveragedFrontProfile(window, o.column_width), band_angle,
                            gravity, o);
}

}  // namespace furrow
