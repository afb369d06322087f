#include "render/ticks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace furrow {
namespace {
std::vector<Tick> TicksWithStep(double lo, double hi, double step);
}  // namespace

double NiceStep(double range, int target_count) {
  if (!(range > 0.0) || !std::isfinite(range)) return 1.0;
  const double raw = range / std::max(1, target_count);
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / decade;
  // Thresholds at the geometric means between 1, 2, 5 and 10 pick the nearest nice step.
  const double nice = f < 1.4142 ? 1.0 : f < 3.1623 ? 2.0 : f < 7.0711 ? 5.0 : 10.0;
  return nice * decade;
}

void NiceRange(double* lo, double* hi, int target_count) {
  if (!std::isfinite(*lo) || !std::isfinite(*hi)) {
    *lo = 0.0;
    *hi = 1.0;
    return;
  }
  if (*hi < *lo) std::swap(*lo, *hi);
  if (*hi - *lo <= 1e-12 * std::max(1.0, std::fabs(*hi))) {
    const double pad = *lo == 0.0 ? 1.0 : 0.5 * std::fabs(*lo);
    *lo -= pad;
    *hi += pad;
  }
  const double step = NiceStep(*hi - *lo, target_count);
  *lo = std::floor(*lo / step + 1e-9) * step;
  *hi = std::ceil(*hi / step - 1e-9) * step;
}

std::string FormatTick(double v, double step) {
  int decimals = 0;
  // The fewest decimals that write every multiple of the step exactly (0.25 needs 2).
  while (decimals < 8) {
    const double scaled = step * std::pow(10.0, decimals);
    if (std::fabs(scaled - std::round(scaled)) < 1e-6 * std::max(1.0, scaled)) break;
    ++decimals;
  }
  if (std::fabs(v) < 0.5 * step * 1e-6) v = 0.0;  // no "-0"
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, std::fabs(v));
  // U+2212 MINUS SIGN: a hyphen is too short next to digits in a figure.
  return v < 0.0 ? std::string("\u2212") + buf : std::string(buf);
}

std::vector<Tick> LinearTicks(double lo, double hi, int target_count) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo)) return {};
  return TicksWithStep(lo, hi, NiceStep(hi - lo, target_count));
}

namespace {

std::vector<Tick> TicksWithStep(double lo, double hi, double step) {
  std::vector<Tick> ticks;
  const double first = std::ceil(lo / step - 1e-9);
  const double last = std::floor(hi / step + 1e-9);
  for (double k = first; k <= last && ticks.size() < 100; k += 1.0) {
    const double v = k * step;
    ticks.push_back({v, (v - lo) / (hi - lo), FormatTick(v, step)});
  }
  return ticks;
}

}  // namespace

std::vector<Tick> LinearTicksAtMost(double lo, double hi, int max_count) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo)) return {};
  max_count = std::max(2, max_count);
  double step = std::pow(10.0, std::floor(std::log10((hi - lo) / max_count)) - 1.0);
  static const double kMantissa[3] = {1.0, 2.0, 5.0};
  for (int guard = 0; guard < 60; ++guard) {
    const double decade = step;
    for (double m : kMantissa) {
      const double s = m * decade;
      const double n = std::floor(hi / s + 1e-9) - std::ceil(lo / s - 1e-9) + 1.0;
      if (n <= max_count) return TicksWithStep(lo, hi, s);
    }
    step = decade * 10.0;
  }
  return {};
}

std::string PowerOfTenLabel(int exponent) {
  static const char* const kDigits[10] = {"\u2070", "\u00b9", "\u00b2", "\u00b3", "\u2074",
                                          "\u2075", "\u2076", "\u2077", "\u2078", "\u2079"};
  std::string s = "10";
  if (exponent < 0) s += "\u207b";
  const std::string digits = std::to_string(std::abs(exponent));
  for (char c : digits) s += kDigits[c - '0'];
  return s;
}

std::vector<Tick> LogTicks(double lo, double hi, int max_count) {
  std::vector<Tick> ticks;
  if (!(lo > 0.0) || !(hi > lo) || !std::isfinite(hi)) return ticks;
  const double llo = std::log10(lo), lhi = std::log10(hi);
  const int kmin = static_cast<int>(std::ceil(llo - 1e-9));
  const int kmax = static_cast<int>(std::floor(lhi + 1e-9));
  if (kmax - kmin + 1 >= 2) {
    const int n = kmax - kmin + 1;
    const int every = (n + std::max(1, max_count) - 1) / std::max(1, max_count);
    for (int k = kmin; k <= kmax; ++k) {
      if ((k - kmin) % every != 0) continue;
      ticks.push_back({std::pow(10.0, k), (k - llo) / (lhi - llo), PowerOfTenLabel(k)});
    }
    return ticks;
  }
  for (Tick t : LinearTicks(lo, hi, std::min(max_count, 4))) {
    if (t.value <= 0.0) continue;
    t.position = (std::log10(t.value) - llo) / (lhi - llo);
    ticks.push_back(t);
  }
  return ticks;
}

}  // namespace furrow
