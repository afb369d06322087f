// Where the plate sits in the box at the start and the end of its travel, and how far
// ahead of it the Coulomb passive wedge reaches the surface. The scene checks use these
// to refuse a plate that starts outside the box or drives its wedge into the far wall.
// Depends on the Scene only (not on the engine's state), x from the left wall, y up from
// the bottom, the free surface taken at y = bed.depth.
#pragma once

#include <algorithm>

#include "engine/scene.h"

namespace furrow {

// The plate's centre line: a segment from its lower edge (the lowest point, at depth Z
// below the surface) to its upper edge (height_above_surface above the surface).
struct PlatePlacement {
  double lower_x = 0.0;  // m
  double lower_y = 0.0;  // m
  double upper_x = 0.0;  // m
  double upper_y = 0.0;  // m
  double RearX() const { return std::min(lower_x, upper_x); }
  double FrontX() const { return std::max(lower_x, upper_x); }
};

// The plate at the start. Its vertical span is Z + height_above_surface and its length
// span / sin A; for A < 90 degrees the upper edge leads, so the lower edge is the rearmost
// point, for A > 90 the upper edge is; rear_gap is from the left wall to that point.
PlatePlacement PlateAtStart(const Scene& scene);

// The plate after moving scene.plate.travel along +x.
PlatePlacement PlateAtEnd(const Scene& scene);

// Coulomb's passive wedge angle theta0 = pi/4 - phi/2 with phi = atan(mu) (paper, text
// after Eq. 1), rad.
double PassiveWedgeAngle(double friction);

// How far ahead of the plate's lower edge the passive wedge meets the surface:
// Z / tan(theta0), m.
double PassiveWedgeReach(double depth, double friction);

// x where the passive wedge meets the surface at the end of travel, m.
double WedgeFrontAtEnd(const Scene& scene);

// Gap the paper keeps between the plate and the end walls (from the start position to
// the left wall, from the end position to the right wall): 10 mean grain diameters, m.
double WallClearance(const Scene& scene);

// Grains in the bed: phi * width * depth / <pi r^2>, with <r^2> = r^2 (1 + p^2 / 3) for
// radii uniform in [r (1 - p), r (1 + p)].
double EstimatedGrainCount(const Scene& scene);

}  // namespace furrow
