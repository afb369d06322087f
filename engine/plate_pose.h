// The plate's geometry at one instant: a capsule (a straight segment with rounded ends)
// of the given thickness, at angle A from the horizontal. One type for the engine's
// state, the snapshots, the analysis and the frames, made by one placement function
// (engine/plate.h, PlacePlate) and moved by Shifted().
#pragma once

#include <algorithm>
#include <cmath>

namespace furrow {

struct PlatePose {
  double angle = 0.0;                   // rad, A in (0, pi); < pi/2: the top edge leads
  double lower_x = 0.0, lower_y = 0.0;  // m, centre of the lower edge's rounded end
  double upper_x = 0.0, upper_y = 0.0;  // m, centre of the upper edge's rounded end
  double ux = 1.0, uy = 0.0;            // unit vector lower -> upper, (cos A, sin A)
  double length = 0.0;                  // m, lower to upper edge centre
  double half_thickness = 0.0;          // m

  double thickness() const { return 2.0 * half_thickness; }
  // The unit normal of the face that pushes the grains: towards +x, the way the plate
  // moves, (sin A, -cos A); it looks down for A < 90 deg, so the lift is upward.
  double normal_x() const { return uy; }
  double normal_y() const { return -ux; }
  // The capsule's extreme points, thickness included.
  double lowest_y() const { return std::min(lower_y, upper_y) - half_thickness; }
  double highest_y() const { return std::max(lower_y, upper_y) + half_thickness; }
  double rear_x() const { return std::min(lower_x, upper_x) - half_thickness; }
  double front_x() const { return std::max(lower_x, upper_x) + half_thickness; }

  // The same plate moved by dx along +x.
  PlatePose Shifted(double dx) const {
    PlatePose p = *this;
    p.lower_x += dx;
    p.upper_x += dx;
    return p;
  }

  // Distance from (px, py) to the centre line; (cx, cy) is the closest point on it, and
  // *at_edge says whether that is one of its two ends (the point faces a rounded edge,
  // not the flat face).
  double DistanceToCentreLine(double px, double py, double& cx, double& cy,
                              bool* at_edge = nullptr) const {
    const double along = (px - lower_x) * ux + (py - lower_y) * uy;
    if (at_edge) *at_edge = !(along > 0.0 && along < length);
    const double s = std::clamp(along, 0.0, length);
    cx = lower_x + s * ux;
    cy = lower_y + s * uy;
    return std::sqrt((px - cx) * (px - cx) + (py - cy) * (py - cy));
  }

  // Signed distance of (px, py) from the centre line's infinite extension, positive on
  // the face's side.
  double FaceSide(double px, double py) const {
    return (px - lower_x) * normal_x() + (py - lower_y) * normal_y();
  }
};

// The plate at angle A whose lower edge is at (lower_x, lower_y), `length` long.
inline PlatePose MakePlatePose(double angle, double lower_x, double lower_y, double length,
                               double half_thickness) {
  PlatePose p;
  p.angle = angle;
  p.ux = std::cos(angle);
  p.uy = std::sin(angle);
  p.lower_x = lower_x;
  p.lower_y = lower_y;
  p.length = length;
  p.half_thickness = half_thickness;
  p.upper_x = lower_x + length * p.ux;
  p.upper_y = lower_y + length * p.uy;
  return p;
}

}  // namespace furrow
