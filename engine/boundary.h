// The bodies a grain can touch that are not grains: the container's walls and the plate.
// Their ids are negative, so that a contact's other body (Snapshot's ContactForce::j,
// State's BoundaryList::wall) is a grain index when >= 0 and one of these when < 0.
#pragma once

#include <cstdint>

namespace furrow {

enum BoundaryId : int32_t {
  kWallLeft = -1,
  kWallRight = -2,
  kWallBottom = -3,
  kPlate = -4,
};

}  // namespace furrow
