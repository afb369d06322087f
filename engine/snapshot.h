// A plain copy of the state at one instant, for analysis, saving and drawing.
// Arrays are indexed by grain (same order in every array of one snapshot).
#pragma once

#include <cstdint>
#include <vector>

#include "engine/boundary.h"
#include "engine/plate_pose.h"

namespace furrow {

// One contact's force, as felt by grain i. For a grain-grain pair j >= 0 is the
// other grain's index; for a wall or the plate j < 0 (engine/boundary.h).
struct ContactForce {
  int32_t i = 0;
  int32_t j = 0;
  double fx = 0.0, fy = 0.0;  // N, force on i
  double cx = 0.0, cy = 0.0;  // m, contact point
};

struct Snapshot {
  double time = 0.0;                // s since the plate started moving (< 0 before)
  double plate_displacement = 0.0;  // m
  double drag = 0.0, lift = 0.0;    // N (drag opposes motion, positive; lift positive up)
  bool has_plate = false;
  PlatePose plate;                                       // where the plate is (when has_plate)
  double container_width = 0.0, container_height = 0.0;  // m
  double free_surface = 0.0;                             // m, height of the undisturbed surface
  double grain_density = 0.0;                            // kg/m^3
  std::vector<uint32_t> id;                              // stable grain ids
  std::vector<double> x, y;                              // m
  std::vector<double> vx, vy;                            // m/s
  std::vector<double> omega;                             // rad/s
  std::vector<double> radius;                            // m
  std::vector<double> mass;                              // kg
  std::vector<double> dx, dy;          // m, displacement since the plate started moving
  std::vector<ContactForce> contacts;  // filled only when asked (stress needs them)
};

}  // namespace furrow
