// A plain copy of the state at one instant, for analysis, saving and drawing.
// Arrays are indexed by grain (same order in every array of one snapshot).
#pragma once

#include <cstdint>
#include <vector>

namespace furrow {

// One contact's force, as felt by grain i. For a grain-grain pair j >= 0 is the
// other grain's index; for a wall or the plate j < 0 (kWallLeft ... kPlate).
struct ContactForce {
  int32_t i = 0;
  int32_t j = 0;
  double fx = 0.0, fy = 0.0;   // N, force on i
  double cx = 0.0, cy = 0.0;   // m, contact point
};

inline constexpr int32_t kWallLeft = -1;
inline constexpr int32_t kWallRight = -2;
inline constexpr int32_t kWallBottom = -3;
inline constexpr int32_t kPlate = -4;

struct PlatePose {
  double x0 = 0.0, y0 = 0.0;   // m, lower edge (centre line)
  double x1 = 0.0, y1 = 0.0;   // m, upper edge
  double thickness = 0.0;      // m
};

struct Snapshot {
  double time = 0.0;                 // s since the plate started moving (< 0 before)
  double plate_displacement = 0.0;   // m
  double drag = 0.0, lift = 0.0;     // N (drag opposes motion, positive; lift positive up)
  PlatePose plate;
  double container_width = 0.0, container_height = 0.0;  // m
  double free_surface = 0.0;         // m, height of the undisturbed surface
  double grain_density = 0.0;        // kg/m^3
  std::vector<uint32_t> id;          // stable grain ids
  std::vector<double> x, y;          // m
  std::vector<double> vx, vy;        // m/s
  std::vector<double> omega;         // rad/s
  std::vector<double> radius;        // m
  std::vector<double> mass;          // kg
  std::vector<double> dx, dy;        // m, displacement since the plate started moving
  std::vector<ContactForce> contacts;  // filled only when asked (stress needs them)
};

}  // namespace furrow
