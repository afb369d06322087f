// Sums in eight running lanes, then the eight in a fixed order: the same number whatever the
// vector width the compiler picks (or none), and no single long chain of additions.
#pragma once

#include <cstddef>

namespace furrow {

inline double LaneSum(const double* v, size_t n) {
  double lanes[8] = {};
  const size_t whole = n / 8 * 8;
  for (size_t k = 0; k < whole; k += 8) {
    for (int l = 0; l < 8; ++l) lanes[l] += v[k + l];
  }
  for (size_t k = whole; k < n; ++k) lanes[k - whole] += v[k];
  return ((lanes[0] + lanes[1]) + (lanes[2] + lanes[3])) +
         ((lanes[4] + lanes[5]) + (lanes[6] + lanes[7]));
}

}  // namespace furrow
