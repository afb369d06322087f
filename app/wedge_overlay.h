// The paper's wedge model (Eqs. 3-5) drawn over a run's grains: the triangle between the
// plate's face, the shear band from its lower edge to the pile's toe and the pile's slope
// at the angle of repose, for the plate's travel. What the pupils compare with the DEM at
// the end of a lesson.
#pragma once

#include <optional>
#include <string>

#include "app/force_log.h"
#include "app/frame_builder.h"
#include "app/frame_recorder.h"
#include "app/render_model.h"
#include "app/run_analysis.h"
#include "engine/analysis/wedge_model.h"
#include "engine/model.h"
#include "engine/snapshot.h"
#include "render/frame.h"

namespace furrow {

struct WedgeOutline {
  double h = 0.0;      // m, pile height above the surface, Eq. (3)
  double theta = 0.0;  // rad, the band's angle, Eq. (5)
  Point lower;         // the plate's lower edge
  Point top;           // where the pile's top meets the plate's face, h above the surface
  Point toe;           // where the pile's slope meets the undisturbed surface
};

// The wedge for plate travel x with its lower edge where `plate` has it and the free
// surface at `surface` (m).
WedgeOutline WedgeOutlineAt(const WedgeModelParams& params, const PlatePose& plate, double surface,
                            double x);

// Adds the wedge's triangle (translucent, labelled with h and theta) to `frame`.
void AddWedgeModel(const WedgeModelParams& params, const Snapshot& snapshot, Frame* frame);

// The closing still of a lesson: the frame of the last snapshot with the wedge model over
// it (alpha_r measured: `repose`, rad), and a note saying what is drawn. Without a repose
// angle the frame says why there is no wedge.
Frame WedgeStillFrame(const Model& model, const RenderModel& render, const Snapshot& snapshot,
                      const std::vector<ForceLogRow>& history, const FrameOverlays& overlays,
                      std::optional<double> repose);

// The still at the end of a live run (furrow run): the final state, alpha_r measured so
// far by `analysis` (when the scene analyses the pile), written to `path` and held in the
// video. "" or why not.
std::string RecordWedgeStill(const Model& model, const RenderModel& render, FrameRecorder& recorder,
                             const Snapshot& snapshot, const std::vector<ForceLogRow>& rows,
                             RunAnalysis* analysis, const std::string& path);

// The still's note: "Blue: the wedge model (Eqs. 3-5) with alpha_r = 27° measured ...".
std::string WedgeStillNote(std::optional<double> repose);

}  // namespace furrow
