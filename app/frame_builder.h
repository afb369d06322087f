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

// "A = 60°, V = 0.10 m/s, Z = 80 mm": the plate of a run, as captions show it.
std::string PlateCaption(const Model& model);

// The lesson's notes shown at plate travel x (m), in the file's order.
std::vector<std::string> NotesAt(const RenderModel& render, double x);
// Lines to reserve for notes so that a video's layout holds still: the most notes shown
// at once over the whole travel (0 without notes).
int NoteLinesToReserve(const RenderModel& render);

// `history`: the force log up to the snapshot, for the chart. With a lesson title the
// title is the lesson's and the plate's caption opens the header line; the lesson's
// notes at the snapshot's travel are drawn under it.
Frame BuildFrame(const Model& model, const RenderModel& render, const Snapshot& snapshot,
                 const std::vector<ForceLogRow>& history, const FrameOverlays& overlays = {});

}  // namespace furrow
