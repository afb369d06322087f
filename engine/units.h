// Units at the edges. Inside furrow everything is SI and angles are radians; degrees
// appear only where a person reads or writes them (scene files, messages, reports).
#pragma once

#include <cstdio>
#include <numbers>
#include <string>

namespace furrow {

inline constexpr double kDegree = std::numbers::pi / 180.0;  // rad per degree

constexpr double Degrees(double radians) { return radians / kDegree; }
constexpr double Radians(double degrees) { return degrees * kDegree; }

// "12.34 deg", for messages.
inline std::string DegreesText(double radians, int decimals = 2) {
  char text[48];
  std::snprintf(text, sizeof text, "%.*f deg", decimals, Degrees(radians));
  return text;
}

}  // namespace furrow
