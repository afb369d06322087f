#include "app/run_replay.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/run_file.h"
#include "app/scene_file.h"
#include "app/snapshot_interpolation.h"
#include "engine/errors.h"
#include "engine/units.h"

namespace furrow {

std::string RunFilePath(const std::string& dir) {
  const std::string h5 = dir + "/run.h5";
  if (!std::filesystem::exists(h5)) {
    throw InputError(h5 + ": no such file (give the folder a run wrote)");
  }
  CheckRunFile(h5);  // not HDF5, empty or truncated: bad input
  return h5;
}

std::vector<std::string> SavedOverrides(const std::string& scene_text) {
  // The block app/scene_file.cc appends: a header line, then "#   key=value" lines.
  const std::string header = "# Overrides applied on the command line (--set):\n";
  const size_t at = scene_text.rfind(header);
  std::vector<std::string> overrides;
  if (at == std::string::npos) return overrides;
  std::istringstream lines(scene_text.substr(at + header.size()));
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("#   ", 0) != 0) break;
    overrides.push_back(line.substr(4));
  }
  return overrides;
}

Scene SceneOfRun(const std::string& h5) {
  const auto text = RunFile::ReadMetaAttribute(h5, "scene_text");
  if (!text || !std::holds_alternative<std::string>(*text)) {
    throw InputError(h5 + ": no scene text in /meta (not a furrow run file?)");
  }
  // The run's scene is the file's text with the --set overrides it lists applied again.
  const std::string& scene_text = std::get<std::string>(*text);
  SceneLoad load = ParseSceneText(scene_text, h5 + ":/meta/scene_text", SavedOverrides(scene_text));
  for (const SceneIssue& e : load.errors) std::cerr << "error: " << e.Format() << "\n";
  if (!load.scene) throw InputError(h5 + ": the scene saved in the run no longer loads");
  return *load.scene;
}

RunReplay::RunReplay(const std::string& run_dir,
                     const std::optional<std::vector<std::string>>& layers, bool wedge_still)
    : dir_(run_dir) {
  const std::string h5 = RunFilePath(run_dir);
  Scene scene = SceneOfRun(h5);
  render_ = CompileRender(scene);
  if (layers) {
    std::string error;
    const std::optional<LayerMask> mask = ParseLayers(*layers, &error);
    if (!mask) throw InputError("--layers: " + error);
    render_.layers = *mask;
    // The analysis below computes what the new layers draw.
    scene.render.layers = *layers;
  }
  if (RunFile::SnapshotCount(h5) == 0) {
    throw InputError(h5 + " holds no snapshots (output.snapshot_interval was 0)");
  }
  rows_ = RunFile::ReadSeries(h5);
  snapshots_ = RunFile::ReadSnapshots(h5);
  // Overlays are recomputed from the snapshots, as during the run; the still's wedge
  // needs alpha_r, measured on the pile.
  scene.render.enabled = true;
  if (wedge_still || render_.wedge_still) scene.analysis.pile = true;
  model_ = CompileModel(scene);
  if (model_.analysis.wanted()) analysis_.emplace(model_);
}

int RunReplay::Nearest(double x) const {
  int best = 0;
  for (int k = 1; k < int(snapshots_.size()); ++k) {
    if (std::fabs(snapshots_[k].plate_displacement - x) <
        std::fabs(snapshots_[best].plate_displacement - x)) {
      best = k;
    }
  }
  return best;
}

Snapshot RunReplay::At(double x) const {
  const auto after = std::find_if(snapshots_.begin(), snapshots_.end(),
                                  [&](const Snapshot& s) { return s.plate_displacement >= x; });
  if (after == snapshots_.begin()) return snapshots_.front();
  if (after == snapshots_.end()) return snapshots_.back();
  if (after->plate_displacement == x) return *after;
  return InterpolateSnapshots(*(after - 1), *after, x, rows_);
}

std::vector<ForceLogRow> RunReplay::HistoryUntil(double t) const {
  std::vector<ForceLogRow> history;
  for (const ForceLogRow& r : rows_) {
    if (r.time <= t + 1e-12) history.push_back(r);
  }
  return history;
}

void RunReplay::AnalyseUpTo(int k) {
  if (!analysis_) return;
  while (analysed_ < k) {
    ++analysed_;
    latest_ = analysis_->Analyse(snapshots_[analysed_]);
  }
}

FrameOverlays RunReplay::OverlaysNear(double x) {
  FrameOverlays o;
  if (!analysis_) return o;
  AnalyseUpTo(Nearest(x));
  if (latest_) o = OverlaysOf(*latest_);
  o.model_theta = analysis_->ModelBandAngle(x);
  return o;
}

std::optional<double> SavedRepose(const std::string& run_dir) {
  std::ifstream in(run_dir + "/summary.json");
  if (!in) return std::nullopt;
  const nlohmann::json summary = nlohmann::json::parse(in, nullptr, false);
  const nlohmann::json::json_pointer at("/extra/analysis/repose_measured/deg");
  if (summary.is_discarded() || !summary.contains(at) || !summary[at].is_number()) {
    return std::nullopt;
  }
  return Radians(summary[at].get<double>());
}

std::optional<double> RunReplay::MeasuredRepose() {
  if (const std::optional<double> saved = SavedRepose(dir_)) return saved;
  if (!analysis_) return std::nullopt;
  AnalyseUpTo(int(snapshots_.size()) - 1);
  const Measured m = analysis_->MeasuredRepose();
  return m.ok() ? std::optional(m.value) : std::nullopt;
}

}  // namespace furrow
