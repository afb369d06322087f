#include "app/model_curve.h"

#include <cmath>

#include "app/scene_schema.h"

namespace furrow {

std::vector<WedgePoint> RowsWithForce(const std::vector<WedgePoint>& curve, std::string* note) {
  std::vector<WedgePoint> rows;
  std::string ranges;
  int locked = 0;
  for (size_t k = 0; k < curve.size(); ++k) {
    if (std::isfinite(curve[k].force)) {
      rows.push_back(curve[k]);
      continue;
    }
    // A run of locked points, [first, last].
    size_t last = k;
    while (last + 1 < curve.size() && !std::isfinite(curve[last + 1].force)) ++last;
    ranges += std::string(ranges.empty() ? "" : ", ") + "x = " + FormatNumber(curve[k].x, 3) +
              (last > k ? " .. " + FormatNumber(curve[last].x, 3) : "") + " m";
    locked += int(last - k + 1);
    k = last;
  }
  note->clear();
  if (locked > 0) {
    *note = "the wedge locks at " + ranges + " (" + std::to_string(locked) + " of " +
            std::to_string(curve.size()) +
            " rows left out): there the band angle theta + phi_d reaches the plate angle A, "
            "and no finite push slides the wedge (Eq. 6 has no force)";
  }
  return rows;
}

}  // namespace furrow
