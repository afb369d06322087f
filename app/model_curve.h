// `furrow model`'s curve as the user reads it: the rows where the wedge model has a force.
#pragma once

#include <string>
#include <vector>

#include "engine/analysis/wedge_model.h"

namespace furrow {

// The points of `curve` with a finite force; *note says where the wedge locks (theta +
// phi_d >= A: no finite push slides it, so the model has no force there), "" if nowhere.
std::vector<WedgePoint> RowsWithForce(const std::vector<WedgePoint>& curve, std::string* note);

}  // namespace furrow
