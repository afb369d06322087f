// Figures after the paper's: Fig. 8 (the inertial number around the plate at x = 6 d)
// and Fig. 10 (pile height and total force, measured against the wedge model). Drawn
// at the end of a run whose scene renders and analyses.
#pragma once

#include <string>
#include <vector>

#include "app/force_log.h"
#include "app/frame_recorder.h"
#include "app/render_model.h"
#include "app/run_analysis.h"
#include "engine/model.h"
#include "engine/snapshot.h"

namespace furrow {

// Writes fig8_inertial_number.png from a snapshot near x = 6 d and its analysis, with the
// share of the bed that is quasi-static written on it. Returns the path, or "" with a
// line on stderr saying why not.
std::string WriteFigure8(const Model& model, const RenderModel& render, FrameRecorder& recorder,
                         const Snapshot& snapshot, const SnapshotAnalysis& analysis,
                         const InertialNumberCensus& census, const std::string& dir);

// Writes fig10a_pile_height.png and fig10b_total_force.png from the final snapshot, its
// analysis and the run's analysis summary (the wedge model with its fitted phi_d).
std::vector<std::string> WriteFigure10(const Model& model, const RenderModel& render,
                                       FrameRecorder& recorder, const Snapshot& snapshot,
                                       const SnapshotAnalysis& analysis,
                                       const std::vector<ForceLogRow>& rows,
                                       const AnalysisSummary& summary, const std::string& dir);

}  // namespace furrow
