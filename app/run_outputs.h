// What one run writes, made from the scene's outputs: run.h5, forces.csv, the analysis,
// the frames and figures, summary.json. Each is created only when the scene asks for
// it, attached to the pipeline as an observer (app/run_recorders.h), and finished, with
// the run's status, whatever way the run ended.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/force_csv.h"
#include "app/frame_recorder.h"
#include "app/render_model.h"
#include "app/run_analysis.h"
#include "app/run_file.h"
#include "app/run_recorders.h"
#include "app/space_reserve.h"
#include "app/summary_json.h"
#include "engine/model.h"
#include "engine/pipeline.h"
#include "engine/scene.h"

namespace furrow {

class RunOutputs {
 public:
  // Creates the files in `dir` for the pipeline's simulation (its bed in, its plate
  // inserted). Throws InputError when a file cannot be created (nothing is left behind).
  RunOutputs(const Scene& scene, const Model& model, const RenderModel& render,
             const std::string& dir, Pipeline& pipeline);
  ~RunOutputs();

  // The observers, in the order rows, snapshots, frames depend on each other.
  void Attach(Pipeline& pipeline);

  // Closes everything and writes summary.json for the run's outcome. The files stay
  // readable whatever happened: each output is finished on its own, and one that fails
  // (a full disk) is listed in failures() while the others still close; summary.json
  // (marked failed then) comes last, in the space held back for it. `wall_seconds` is the
  // whole command's; `quiet` keeps the frames' line off stderr.
  RunSummary Finish(const Pipeline& pipeline, double wall_seconds, bool quiet);

  const std::string& dir() const { return dir_; }
  // What could not be finished or written (each names its file); empty when all went well.
  const std::vector<std::string>& failures() const { return failures_; }

 private:
  void MaybeFigure8(const Snapshot& snapshot, const SnapshotAnalysis& analysis);

  const Model& model_;
  const RenderModel& render_;
  std::string dir_;
  std::optional<SpaceReserve> reserve_;  // first made, last released
  std::optional<RunFile> h5_;
  std::optional<ForceCsv> csv_;
  std::optional<RunAnalysis> analysis_;
  std::optional<FrameRecorder> frames_;
  std::optional<ForceLogRecorder> log_;
  std::optional<SnapshotRecorder> snapshots_;
  std::optional<FrameObserver> frame_observer_;
  bool frames_opened_ = false;
  bool figures_ = false;  // a rendered, analysed run draws the paper's Figs. 8 and 10
  bool figure8_done_ = false;
  RunSummary summary_;
  std::vector<std::string> failures_;
};

}  // namespace furrow
