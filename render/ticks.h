// Axis ticks a reader expects: 1, 2, 5 x 10^k steps on linear axes, decades on log axes.
#pragma once

#include <string>
#include <vector>

namespace furrow {

struct Tick {
  double value = 0.0;     // in data units
  double position = 0.0;  // along the axis, 0 at lo and 1 at hi (log axes: in log10 space)
  std::string label;      // UTF-8, e.g. "0.5", "−20", "10⁻³"
};

// The 1, 2 or 5 x 10^k step that cuts `range` into about `target_count` intervals.
double NiceStep(double range, int target_count);

// Widens [*lo, *hi] outward to multiples of the nice step (a degenerate range gets a width).
void NiceRange(double* lo, double* hi, int target_count);

// Ticks inside [lo, hi] on a linear axis, labelled with as many decimals as the step needs.
std::vector<Tick> LinearTicks(double lo, double hi, int target_count);

// Ticks inside [lo, hi] with the smallest 1-2-5 step that gives at most max_count of them
// (at least 2 where the range allows): for axes with little room.
std::vector<Tick> LinearTicksAtMost(double lo, double hi, int max_count);

// Ticks on a log axis over [lo, hi] (both > 0): the decades 10^k inside, thinned to at most
// max_count; when fewer than two decades fit, linear nice ticks placed at their log positions.
std::vector<Tick> LogTicks(double lo, double hi, int max_count);

// A tick label for value v on an axis with the given step: "0.25", "−3", "120".
std::string FormatTick(double v, double step);

// "10" followed by the exponent in Unicode superscripts: 10⁻³, 10⁰, 10².
std::string PowerOfTenLabel(int exponent);

}  // namespace furrow
