// Engine state -> the renderer's plain Frame (MuJoCo's mjv_updateScene step): which
// layers a scene asks for, what each grain's colour means, the text, the force chart.
#pragma once

#include <optional>
#include <vector>

#include "app/force_log_row.h"
#include "engine/analysis/coarse_grain.h"
#include "engine/analysis/pile.h"
#include "engine/analysis/shear_band.h"
#include "engine/scene.h"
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

bool HasLayer(const RenderSpec& spec, const char* layer);

Frame BuildFrame(const Scene& scene, const RenderSpec& spec, const Snapshot& snapshot,
                 const std::vector<ForceLogRow>& history, const FrameOverlays& overlays = {});

}  // namespace furrow
