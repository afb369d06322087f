// The shear band ahead of the plate, located on a coarse-grained shear-rate field as the
// straight line from the plate's lower edge, forward (+x) and up to the undisturbed
// surface, along which the mean shear rate is largest (the wedge model's band, Eq. (5)).
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "engine/analysis/coarse_grain.h"
#include "engine/snapshot.h"
#include "engine/units.h"

namespace furrow {

struct ShearBandOptions {
  double min_angle = Radians(1.0);   // smallest theta scanned
  double max_angle = Radians(89.0);  // largest theta scanned
  // Lines closer than this to the plate's face (theta > A - margin, for A < 90 deg) are
  // not scanned: the grains sliding along a frictionless face shear too.
  double face_margin = Radians(5.0);
  double scan_step = Radians(0.5);   // coarse scan
  double tolerance = Radians(0.01);  // golden-section refinement
  // Samples nearer the lower edge than this are left out: every line passes through the
  // edge, whose shear is shared by all and blurs the contrast. 0 = two mean diameters.
  double skip = 0.0;  // m
  // Lines stop this far below the surface, where the kernel still sees material on all
  // sides (above, the fields fade and are masked); 0 = one kernel width.
  double top_margin = 0.0;  // m
  // Only the part of each line at least this far from the plate's face counts: the
  // grains sliding along the face shear too, in a layer the kernel smears over ~ w.
  // 0 = one kernel width. A band closer to the face than that cannot be told from it.
  // (Two widths lost the band of a real run at A = 45 deg, x = 6 cm: ~33 deg, 12 deg
  // from the face; the synthetic tests pass with either.)
  double face_clearance = 0.0;      // m
  double min_valid_fraction = 0.5;  // a line needs this share of its length, and of its
                                    // samples finite
  double min_contrast = 1.5;        // peak / background below this: no band
  // The ridge fit (the band's angle and its standard error): rows are searched for the
  // peak within this of the scan's best line, and need this many peaks.
  double ridge_window = Radians(10.0);
  int min_ridge_points = 5;
};

struct ShearBand {
  bool found = false;
  std::string message;                      // why there is no band, when !found
  double angle = 0.0;                       // rad, theta from the horizontal: the ridge fit's
                                            // (the scan's when the ridge has too few points)
  double angle_sigma = NAN;                 // rad, its standard error (NaN: the scan's angle)
  double scan_angle_best = 0.0;             // rad, the scan's best line
  int ridge_points = 0;                     // rows with a peak on the ridge
  double origin_x = 0.0, origin_y = 0.0;    // m, the plate's lower edge
  double surface_x = 0.0, surface_y = 0.0;  // m, where the line meets the surface level
  double mean_shear_rate = 0.0;             // 1/s, along the band
  double background = 0.0;                  // 1/s, the lowest line mean of the scan
  double contrast = 0.0;                    // mean_shear_rate / background
  double half_width = 0.0;                  // rad, full width of the peak at half its height above
                                            // the background (NaN when it runs past the scan).
                                            // Broad: a line delta off the band leaves it linearly
                                            // with distance, so its mean falls only as ~1/delta.
  std::vector<double> scan_angle;           // rad, the coarse scan ...
  std::vector<double> scan_mean;            // 1/s ... and its line means (NaN: too few samples)
};

// `fields` must hold the shear rate. `surface_y` is the height at which the band ends
// (the undisturbed free surface, Snapshot::free_surface). Never throws for a field with
// no band: says so in the result. Throws InputError when the shear rate is
// missing, the plate has zero length, or the lower edge is not below surface_y.
ShearBand FindShearBand(const CoarseFields& fields, const PlatePose& plate, double surface_y,
                        const ShearBandOptions& options = {});

}  // namespace furrow
