// A state between two saved snapshots of one run, for frames at a travel no snapshot
// was taken at (a replay's slow motion, several runs aligned on travel).
//
// Each grain moves on a straight line from its place in `a` to its place in `b` (grains
// matched by their stable id, so a re-sorting between the two does not matter), and so
// do its velocity and its displacement; the plate is placed at the travel asked for.
// Between snapshots 1 mm of travel apart a grain's true path is straight to well under a
// pixel, but it is a drawing of the state, not a state the engine computed.
#pragma once

#include <vector>

#include "app/force_log.h"
#include "engine/snapshot.h"

namespace furrow {

// The state at plate displacement x (m), a.plate_displacement <= x <= b's. Grains of `a`
// missing from `b` stay where `a` has them. Drag and lift are those of the force log at
// x (the last row at or before it), or interpolated too when `rows` is empty.
Snapshot InterpolateSnapshots(const Snapshot& a, const Snapshot& b, double x,
                              const std::vector<ForceLogRow>& rows = {});

}  // namespace furrow
