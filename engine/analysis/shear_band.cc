#include "engine/analysis/shear_band.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "engine/analysis/least_squares.h"
#include "engine/errors.h"
#include "engine/units.h"

namespace furrow {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;

// Bilinear interpolation of a cell-centred field; NaN outside the grid or next to a
// NaN cell.
double Sample(const CoarseFields& f, const std::vector<double>& v, double x, double y) {
  const FieldGrid& g = f.grid;
  const double u = (x - g.x0) / g.cell - 0.5, w = (y - g.y0) / g.cell - 0.5;
  if (!(u >= 0.0 && w >= 0.0 && u <= g.nx - 1 && w <= g.ny - 1)) return kNaN;
  const int i = std::min(static_cast<int>(u), g.nx - 2);
  const int j = std::min(static_cast<int>(w), g.ny - 2);
  const double a = u - i, b = w - j;
  const double v00 = v[g.Index(i, j)], v10 = v[g.Index(i + 1, j)];
  const double v01 = v[g.Index(i, j + 1)], v11 = v[g.Index(i + 1, j + 1)];
  return (1 - b) * ((1 - a) * v00 + a * v10) + b * ((1 - a) * v01 + a * v11);
}

struct LineScan {
  const CoarseFields& f;
  double x0, y0, height, skip, plate_angle, clearance, min_valid;

  // Mean shear rate along the line at angle t from (x0, y0) up to height y0 + height,
  // from where it is `clearance` away from the plate's face (the face's own shear layer
  // is not the band) or `skip` from the edge, whichever is further. The midpoint rule
  // with a fixed number of samples keeps the mean a continuous function of t. NaN when
  // less than min_valid of the line remains or too few samples are finite.
  double Mean(double t) const {
    const double len = height / std::sin(t);
    double start = skip;
    const double off_face = std::sin(plate_angle - t);
    if (off_face > 0.0) {
      start = std::max(start, clearance / off_face);
    } else {
      return kNaN;
    }
    if (!(len - start >= min_valid * len)) return kNaN;
    const double c = std::cos(t), s = std::sin(t);
    const int samples = 200;
    double sum = 0.0;
    int n = 0;
    for (int k = 0; k < samples; ++k) {
      const double d = start + (len - start) * (k + 0.5) / samples;
      const double v = Sample(f, f.shear_rate, x0 + d * c, y0 + d * s);
      if (std::isfinite(v)) {
        sum += v;
        ++n;
      }
    }
    if (n < min_valid * samples) return kNaN;
    return sum / n;
  }
};

// The band's line by least squares through its ridge: on each row of cells between the
// edge (plus skip) and the top margin, the x of the largest shear rate within
// ridge_window of the scan's line and clear of the face's layer (parabolic sub-cell
// refinement), then the line through the lower edge, x - x0 = cot(theta) (y - y0). Its
// standard error counts one independent point per kernel width of height: neighbouring
// rows see the same grains. Keeps the scan's angle when fewer than min_ridge_points rows
// have a peak inside the window.
void FitRidge(const CoarseFields& f, const PlatePose& plate, const LineScan& scan,
              const ShearBandOptions& o, ShearBand* band) {
  const FieldGrid& g = f.grid;
  const double x0 = plate.lower_x, y0 = plate.lower_y;
  const double t = band->angle;
  const double lo = std::max(o.min_angle, t - o.ridge_window);
  const double hi = std::min(plate.angle - o.face_margin, t + o.ridge_window);
  std::vector<double> dy, dx;
  for (int j = 0; j < g.ny; ++j) {
    const double y = g.CellY(j) - y0;
    if (y < scan.skip || y > scan.height) continue;
    // The row's stretch between the lines at hi and lo degrees (cot is decreasing).
    const double xa = x0 + y / std::tan(hi), xb = x0 + y / std::tan(lo);
    int best = -1;
    double best_rate = -1.0;
    for (int i = 0; i < g.nx; ++i) {
      const double x = g.CellX(i);
      if (x < xa || x > xb) continue;
      // Clear of the face's own shear layer.
      if (plate.FaceSide(x, g.CellY(j)) < scan.clearance) continue;
      const double v = f.shear_rate[g.Index(i, j)];
      if (std::isfinite(v) && v > best_rate) {
        best_rate = v;
        best = i;
      }
    }
    if (best <= 0 || best >= g.nx - 1) continue;
    const double x = g.CellX(best);
    if (x - g.cell < xa || x + g.cell > xb) continue;  // a peak at the window's edge
    const double l = f.shear_rate[g.Index(best - 1, j)], r = f.shear_rate[g.Index(best + 1, j)];
    double shift = 0.0;
    const double curvature = l - 2.0 * best_rate + r;
    if (std::isfinite(l) && std::isfinite(r) && curvature < 0.0) {
      shift = std::clamp(0.5 * (l - r) / curvature, -0.5, 0.5);
    }
    dy.push_back(y);
    dx.push_back(x + shift * g.cell - x0);
  }
  band->ridge_points = int(dy.size());
  if (band->ridge_points < o.min_ridge_points) return;
  double syy = 0.0, sxy = 0.0;
  for (size_t k = 0; k < dy.size(); ++k) {
    syy += dy[k] * dy[k];
    sxy += dx[k] * dy[k];
  }
  const double cot = sxy / syy;
  double rss = 0.0;
  for (size_t k = 0; k < dy.size(); ++k) rss += (dx[k] - cot * dy[k]) * (dx[k] - cot * dy[k]);
  const double n = double(dy.size());
  const double width = f.kernel_width > 0.0 ? f.kernel_width : f.mean_diameter;
  const double independent = std::max(2.0, n * g.cell / width);
  const double var_cot = rss / (n - 1.0) / syy * (n / independent);
  band->angle = std::atan(1.0 / cot);
  // d(theta)/d(cot) = -1 / (1 + cot^2).
  band->angle_sigma = std::sqrt(var_cot) / (1.0 + cot * cot);
  band->surface_x = plate.lower_x + (band->surface_y - plate.lower_y) / std::tan(band->angle);
}

ShearBand NoBand(ShearBand b, const std::string& why) {
  b.found = false;
  b.message = "no shear band: " + why;
  return b;
}

}  // namespace

ShearBand FindShearBand(const CoarseFields& f, const PlatePose& plate, double surface_y,
                        const ShearBandOptions& o) {
  if (f.shear_rate.size() != f.grid.size() || f.grid.size() == 0)
    throw InputError("shear band: the fields hold no shear rate (ask for it)");
  if (!(plate.length > 0.0)) throw InputError("shear band: the plate has zero length");
  if (!(surface_y > plate.lower_y))
    throw InputError("shear band: the plate's lower edge (y = " + std::to_string(plate.lower_y) +
                     " m) is not below the surface (" + std::to_string(surface_y) + " m)");
  const double a = plate.angle;
  double hi = o.max_angle;
  if (a < 0.5 * kPi) hi = std::min(hi, a - o.face_margin);
  ShearBand band;
  band.origin_x = plate.lower_x;
  band.origin_y = plate.lower_y;
  if (!(hi > o.min_angle))
    return NoBand(
        band, "no angle to scan between " + DegreesText(o.min_angle) + " and " + DegreesText(hi));

  const double skip = o.skip > 0.0 ? o.skip : 2.0 * f.mean_diameter;
  const double top = o.top_margin > 0.0     ? o.top_margin
                     : f.kernel_width > 0.0 ? f.kernel_width
                                            : f.mean_diameter;
  if (!(surface_y - top - plate.lower_y > skip))
    return NoBand(band, "the plate's lower edge is too close to the surface for a band");
  const double width = f.kernel_width > 0.0 ? f.kernel_width : f.mean_diameter;
  const double clearance = o.face_clearance > 0.0 ? o.face_clearance : width;
  const LineScan scan{f, plate.lower_x, plate.lower_y,       surface_y - top - plate.lower_y, skip,
                      a, clearance,     o.min_valid_fraction};

  // Coarse scan.
  int best = -1;
  for (double t = o.min_angle; t <= hi + 1e-12; t += o.scan_step) {
    band.scan_angle.push_back(t);
    band.scan_mean.push_back(scan.Mean(t));
    const double m = band.scan_mean.back();
    if (std::isfinite(m) && (best < 0 || m > band.scan_mean[best]))
      best = static_cast<int>(band.scan_mean.size()) - 1;
  }
  std::vector<double> finite;
  for (double m : band.scan_mean)
    if (std::isfinite(m)) finite.push_back(m);
  if (finite.size() < 5)
    return NoBand(band, "only " + std::to_string(finite.size()) +
                            " scanned lines cross enough material (the field is masked "
                            "or the plate is outside it)");
  // The background is the quietest line: a median would sit on the band's flanks when
  // the band fills much of a narrow scan (a plate at 30 deg leaves only 1..25 deg).
  band.background = *std::min_element(finite.begin(), finite.end());

  // Golden-section refinement around the best line of the scan.
  double lo = std::max(o.min_angle, band.scan_angle[best] - o.scan_step);
  double up = std::min(hi, band.scan_angle[best] + o.scan_step);
  band.angle = GoldenSectionMinimum(
      [&](double t) {
        const double m = scan.Mean(t);
        return std::isfinite(m) ? -m : 0.0;
      },
      lo, up, o.tolerance);
  band.mean_shear_rate = scan.Mean(band.angle);
  if (!std::isfinite(band.mean_shear_rate) || band.mean_shear_rate < band.scan_mean[best]) {
    band.angle = band.scan_angle[best];
    band.mean_shear_rate = band.scan_mean[best];
  }
  band.surface_x = plate.lower_x + (surface_y - plate.lower_y) / std::tan(band.angle);
  band.surface_y = surface_y;
  band.contrast = band.background > 0.0 ? band.mean_shear_rate / band.background
                                        : std::numeric_limits<double>::infinity();

  // Full width at half height above the background, from the coarse scan.
  const double half = band.background + 0.5 * (band.mean_shear_rate - band.background);
  auto edge = [&](int dir) {
    for (int k = best; k >= 0 && k < static_cast<int>(band.scan_mean.size()); k += dir) {
      const double m = band.scan_mean[k];
      if (!std::isfinite(m)) return kNaN;
      if (m < half) {
        const int prev = k - dir;
        const double m0 = band.scan_mean[prev];
        return band.scan_angle[prev] +
               (band.scan_angle[k] - band.scan_angle[prev]) * (m0 - half) / (m0 - m);
      }
    }
    return kNaN;
  };
  band.half_width = edge(+1) - edge(-1);

  if (!(band.mean_shear_rate > 0.0)) return NoBand(band, "the shear rate is zero everywhere");
  if (band.contrast < o.min_contrast) {
    char buf[128];
    std::snprintf(buf, sizeof buf,
                  "the best line (%s) has only %.2f x the background shear rate (need %.2f)",
                  DegreesText(band.angle).c_str(), band.contrast, o.min_contrast);
    return NoBand(band, buf);
  }
  // A maximum at either end of the measurable lines is no peak: the band may lie beyond
  // them (too close to the face, or masked).
  double first = kNaN, last = kNaN;
  for (size_t k = 0; k < band.scan_mean.size(); ++k) {
    if (!std::isfinite(band.scan_mean[k])) continue;
    if (std::isnan(first)) first = band.scan_angle[k];
    last = band.scan_angle[k];
  }
  if (band.angle - first < 0.5 * o.scan_step || last - band.angle < 0.5 * o.scan_step)
    return NoBand(band, "the best line lies at the end of the measurable lines (" +
                            DegreesText(first) + " .. " + DegreesText(last) +
                            "): " + DegreesText(band.angle));
  band.found = true;
  band.scan_angle_best = band.angle;
  FitRidge(f, plate, scan, o, &band);
  band.message =
      "shear band at theta = " + DegreesText(band.angle) + " +- " + DegreesText(band.angle_sigma);
  return band;
}

}  // namespace furrow
