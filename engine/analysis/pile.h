// The pile the plate pushes up (paper Figs. 9, 10a): the free-surface profile, the
// pile-up height h above the undisturbed surface, the angle of repose alpha_r of the
// pile's front slope, and the mass of the wedge ahead of the plate with Percier et al.'s
// log(F / (M g)).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "engine/snapshot.h"

namespace furrow {

// Free surface in columns: for column k (x in [x0 + k dx, x0 + (k+1) dx)), the top of the
// highest grain whose centre lies in it, max(y + r), and that grain's x. NaN where the
// column holds no grain.
struct SurfaceProfile {
  double x0 = 0.0;             // m, left edge of column 0
  double dx = 0.0;             // m, column width
  std::vector<double> height;  // m, max(y + r) in the column
  std::vector<double> top_x;   // m, x of the grain that sets it

  double ColumnX(int k) const { return x0 + (k + 0.5) * dx; }
};

// The profile over the container width. column_width 0 = one mean grain diameter. With
// `plate`, only grains in front of the plate's face count (the side it moves towards,
// +x: the pile, not the grains resting on the plate's back). Throws InputError
// for an empty snapshot, mismatched arrays or a container of zero width.
// `origin`: the left edge of column 0 (columns that move with the plate start at its
// displacement).
SurfaceProfile FreeSurfaceProfile(const Snapshot& s, double column_width = 0.0,
                                  const PlatePose* plate = nullptr, double origin = 0.0);

// The profiles of a window of snapshots averaged column by column in the plate's frame
// (the columns move with it), as x in the first snapshot's frame: a pile's surface
// without the jitter of single grains. NaN where no snapshot had a grain.
SurfaceProfile AveragedFrontProfile(std::span<const Snapshot* const> window,
                                    double column_width = 0.0);

struct PileOptions {
  double column_width = 0.0;  // m; 0 = one mean grain diameter
  double surface_y = 0.0;     // m, the undisturbed surface; 0 = Snapshot::free_surface
  // The front slope is fitted between these fractions of the pile height (a straight
  // line by least squares through the columns' top grains, from the peak forward until
  // the profile first falls below fit_low of the height).
  double fit_low = 0.2, fit_high = 0.8;
  double min_height = 0.0;  // m, lower piles have no repose angle; 0 = one diameter (read
                            // fit_points and fit_rms: a low pile gives a rough angle)
  int min_fit_points = 3;
};

struct PileAnalysis {
  SurfaceProfile profile;  // in front of the plate
  double surface_y = 0.0;  // m, the undisturbed surface used
  double height = 0.0;     // m, h: highest front column above the undisturbed surface
  double peak_x = 0.0;     // m, x of that column's top grain
  bool has_repose = false;
  std::string message;        // why there is no repose angle, when !has_repose
  double repose = 0.0;        // rad, alpha_r of the front slope
  double repose_sigma = 0.0;  // rad, its standard error from the fit's scatter
  double toe_x = 0.0;         // m, where the fitted slope meets the undisturbed surface
  int fit_points = 0;
  double fit_rms = 0.0;  // m, vertical RMS residual of the slope fit
  // Grains in front of the face above the undisturbed surface (kg per m of plate: the
  // grains are 1 m cylinders) ...
  double pile_mass = 0.0;
  // ... and those plus the grains above the band line (from the plate's lower edge at
  // band_angle): the wedge of Fig. 9. Equal to pile_mass when no band angle was given.
  double wedge_mass = 0.0;
  int wedge_grains = 0;
  double band_angle = 0.0;  // rad, the angle used (NaN: none)
  // Percier et al.: natural logs of drag / (M g), lift / (M g), |F| / (M g) with
  // M = wedge_mass and the snapshot's drag and lift; NaN where not positive.
  double log_drag_ratio = 0.0, log_lift_ratio = 0.0, log_force_ratio = 0.0;
};

// band_angle: the shear band's theta in rad (from FindShearBand, or the wedge model's
// Eq. (5) when no band was found); NaN for the pile alone. Throws InputError
// for a bad snapshot or plate (zero length), or no undisturbed surface height.
PileAnalysis AnalysePile(const Snapshot& s, double band_angle, double gravity = 9.81,
                         const PileOptions& options = {});

// The same with the free surface averaged over a window (AveragedFrontProfile): the
// height and the repose angle from the averaged profile, the wedge's mass and the force
// ratios from the window's first snapshot.
PileAnalysis AnalysePile(std::span<const Snapshot* const> window, double band_angle,
                         double gravity = 9.81, const PileOptions& options = {});

}  // namespace furrow
