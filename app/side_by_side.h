// Several runs in one picture, aligned on the plate's travel (not on time): each panel is
// one run's frame at the same travel x, captioned with its plate (A, V, Z), its time and
// its drag and lift there; the canvas shares the title, the lesson's notes, the colour
// bars of quantities all panels show alike, and one chart of every run's drag (solid) and
// lift (dashed) against travel.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "app/force_log.h"
#include "app/frame_builder.h"
#include "app/render_model.h"
#include "engine/model.h"
#include "engine/snapshot.h"
#include "render/canvas.h"

namespace furrow {

// One run's part of a side-by-side frame.
struct SideBySideRun {
  const Model* model = nullptr;
  const RenderModel* render = nullptr;
  const std::vector<ForceLogRow>* rows = nullptr;  // the whole force log
  Snapshot snapshot;                               // at the frame's travel
  FrameOverlays overlays;
  std::optional<double> repose;  // rad; for the closing still: the wedge model is drawn
};

// What tells the runs apart, one label each: "A = 30°" when only the angles differ,
// "A = 30°, V = 0.02 m/s" when both do, the run's name (or "run k") when none does.
std::vector<std::string> RunLabels(const std::vector<const Model*>& models);

struct SideBySideOptions {
  int columns = 1, rows = 1;
  double travel = 0.0;  // m: the chart's x range (0 .. travel), so that it holds still
  bool still = false;   // the closing still: the wedge model over each panel
};

// The canvas at plate travel x. The first run's RenderModel decides the shared parts
// (title, notes, chart layer).
Canvas BuildSideBySide(const std::vector<SideBySideRun>& runs, double x,
                       const SideBySideOptions& options);

}  // namespace furrow
