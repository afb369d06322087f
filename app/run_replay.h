// A finished run's folder read back for drawing: its scene compiled again (Model and
// RenderModel), its force log, its snapshots, and their analysis recomputed as the frames
// need it, in travel order, as during the run.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "app/force_log.h"
#include "app/frame_builder.h"
#include "app/render_model.h"
#include "app/run_analysis.h"
#include "engine/model.h"
#include "engine/scene.h"
#include "engine/snapshot.h"

namespace furrow {

// The run.h5 of a run folder, or InputError.
std::string RunFilePath(const std::string& run_dir);
// The --set overrides listed at the end of a run's saved scene text ("" none).
std::vector<std::string> SavedOverrides(const std::string& scene_text);
// alpha_r as the run measured it (rad; summary.json's extra.analysis.repose_measured, over
// time windows the saved snapshots alone cannot give back), or nullopt when it has none.
std::optional<double> SavedRepose(const std::string& run_dir);
// The scene a run was made with, from the text saved in its run.h5 and the overrides it
// lists (InputError when there is none or it no longer loads).
Scene SceneOfRun(const std::string& h5);

class RunReplay {
 public:
  // Reads RUN_DIR/run.h5. `layers` (the --layers option) replace the scene's, and the
  // analysis computes what they draw; `wedge_still` asks for the pile analysis the still
  // needs. InputError when the folder holds no run or the run no snapshots.
  RunReplay(const std::string& run_dir, const std::optional<std::vector<std::string>>& layers,
            bool wedge_still);

  const std::string& dir() const { return dir_; }
  const Model& model() const { return model_; }
  RenderModel& render() { return render_; }
  const RenderModel& render() const { return render_; }
  const std::vector<ForceLogRow>& rows() const { return rows_; }
  const std::vector<Snapshot>& snapshots() const { return snapshots_; }
  double final_travel() const { return snapshots_.back().plate_displacement; }

  // The state at plate travel x: between the two snapshots around it, interpolated
  // (app/snapshot_interpolation.h); before the first or past the last, that snapshot.
  Snapshot At(double x) const;
  // The snapshot nearest x.
  int Nearest(double x) const;
  // The force log up to simulated time t.
  std::vector<ForceLogRow> HistoryUntil(double t) const;

  // The overlays (fields, band, pile, the wedge model's band) of the snapshot nearest x.
  // Snapshots are analysed once each, in order, the latest kept.
  FrameOverlays OverlaysNear(double x);
  // alpha_r as the run measured it (SavedRepose), else measured on every saved snapshot
  // (those not analysed yet are analysed now).
  std::optional<double> MeasuredRepose();

 private:
  void AnalyseUpTo(int k);

  std::string dir_;
  Model model_;
  RenderModel render_;
  std::vector<ForceLogRow> rows_;
  std::vector<Snapshot> snapshots_;
  std::optional<RunAnalysis> analysis_;
  int analysed_ = -1;  // the last snapshot analysed
  std::optional<SnapshotAnalysis> latest_;
};

}  // namespace furrow
