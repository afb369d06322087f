#include "app/plate_geometry.h"

#include <cmath>
#include <numbers>

namespace furrow {

PlatePlacement PlateAtStart(const Scene& scene) {
  const PlateSpec& plate = scene.plate;
  const double surface_y = scene.bed.depth;
  const double span = plate.depth + plate.height_above_surface;
  // Signed horizontal run from the lower to the upper edge: > 0 when the top leads.
  const double run = span * std::cos(plate.angle) / std::sin(plate.angle);
  PlatePlacement p;
  p.lower_x = plate.rear_gap + std::max(0.0, -run);
  p.upper_x = p.lower_x + run;
  p.lower_y = surface_y - plate.depth;
  p.upper_y = surface_y + plate.height_above_surface;
  return p;
}

PlatePlacement PlateAtEnd(const Scene& scene) {
  PlatePlacement p = PlateAtStart(scene);
  p.lower_x += scene.plate.travel;
  p.upper_x += scene.plate.travel;
  return p;
}

double PassiveWedgeAngle(double friction) {
  return std::numbers::pi / 4.0 - std::atan(friction) / 2.0;
}

double PassiveWedgeReach(double depth, double friction) {
  return depth / std::tan(PassiveWedgeAngle(friction));
}

double WedgeFrontAtEnd(const Scene& scene) {
  return PlateAtEnd(scene).lower_x + PassiveWedgeReach(scene.plate.depth, scene.contact.friction);
}

double WallClearance(const Scene& scene) { return 10.0 * 2.0 * scene.grains.mean_radius; }

double EstimatedGrainCount(const Scene& scene) {
  const double r = scene.grains.mean_radius;
  const double p = scene.grains.polydispersity;
  const double mean_area = std::numbers::pi * r * r * (1.0 + p * p / 3.0);
  return scene.bed.packing_fraction * scene.container.width * scene.bed.depth / mean_area;
}

}  // namespace furrow
