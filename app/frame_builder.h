// A snapshot -> the renderer's plain Frame (MuJoCo's mjv_updateScene step): the layers
// the RenderModel asks for, what each grain's colour means, the text, the force chart.
#pragma once

#include <optional>
#include <vector>

#include "app/force_log.h"
#include "app/render_model.h"
#include "engine/analysis/coarse_grain.h"
#include "engine/analysis/pile.h"
#include "engine/analysis/shear_band.h"
#include "engine/model.h"
#include "engine/snapshot.h"
#include "render/frame.h"

namespace furrow {

// Analysis results a frame may draw; each is drawn only when its layer is on.
struct FrameOverlays {
  const CoarseFields* fields = nullptr;  // "inertial_number": log10 I map with I = 1e-3
  const ShearBand* band = nullptr;       // "shear_band": the measured band and its theta
  const PileAnalysis* pile = nullptr;    // "pile": the free-surface profile ahead
  std::optional<double> model_theta;     // rad; with "shear_band": the wedge model's band
};

// `history`: the force log up to the snapshot, for the chart.
Frame BuildFrame(const Model& model, const RenderModel& render, const Snapshot& snapshot,
                 const std::vector<ForceLogRow>& history, const FrameOverlays& overlays = {});

}  // namespace furrow
