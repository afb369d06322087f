// Helpers of the scene checks (app/scene_checks.cc: the geometry and the time step;
// app/scene_run_checks.cc: what a run costs and whether it works): the parser's internals.
#pragma once

#include <string>
#include <string_view>

#include "app/scene_schema.h"
#include "engine/scene.h"

namespace furrow::scene_checks {

// Sums of decimal inputs round up (0.2 + 0.1 > 0.3 in binary), so geometric limits
// allow a nanometre, far below any grain, before a plate "leaves" the box.
inline constexpr double kLengthTolerance = 1e-9;  // m

inline bool Beyond(double position, double limit) { return position > limit + kLengthTolerance; }

// A length or time in messages: three significant digits and its unit.
inline std::string Amount(double value, std::string_view unit) {
  return FormatNumber(value, 3) + " " + std::string(unit);
}
inline std::string Number(double value) { return FormatNumber(value, 3); }

inline double MinRadius(const Scene& s) {
  return s.grains.mean_radius * (1.0 - s.grains.polydispersity);
}
inline double MaxRadius(const Scene& s) {
  return s.grains.mean_radius * (1.0 + s.grains.polydispersity);
}

}  // namespace furrow::scene_checks
