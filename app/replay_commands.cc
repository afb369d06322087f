#include "app/replay_commands.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "app/frame_recorder.h"
#include "app/run_analysis.h"
#include "app/run_command.h"
#include "app/run_file.h"
#include "app/scene_file.h"
#include "render/frame_json.h"
#include "engine/analysis/friction_fit.h"
#include "engine/analysis/wedge_model.h"

namespace furrow {

namespace {

constexpr double kDegree = M_PI / 180.0;

// The scene a run was made with, from the text saved in its run.h5.
std::optional<Scene> SceneOfRun(const std::string& h5) {
  const auto text = RunFile::ReadMetaAttribute(h5, "scene_text");
  if (!text || !std::holds_alternative<std::string>(*text)) {
    std::cerr << "furrow: " << h5 << ": no scene text in /meta (not a furrow run file?)\n";
    return std::nullopt;
  }
  SceneLoad load = ParseSceneText(std::get<std::string>(*text), h5 + ":/meta/scene_text");
  for (const SceneIssue& e : load.errors) std::cerr << "error: " << e.Format() << "\n";
  return load.scene;
}

std::string RunFilePath(const std::string& dir) {
  const std::string h5 = dir + "/run.h5";
  if (!std::filesystem::exists(h5)) {
    std::cerr << "furrow: " << h5 << ": no such file (give the folder a run wrote)\n";
    return "";
  }
  return h5;
}

}  // namespace

int RenderCommand(const RenderOptions& options) {
  const std::string h5 = RunFilePath(options.run_dir);
  if (h5.empty()) return kExitBadInput;
  std::optional<Scene> scene = SceneOfRun(h5);
  if (!scene) return kExitBadInput;
  RenderSpec spec = scene->render;
  if (options.layers) spec.layers = *options.layers;
  if (options.video) spec.video = *options.video;
  if (options.size) {
    int w = 0, h = 0;
    if (std::sscanf(options.size->c_str(), "%dx%d", &w, &h) != 2) {
      std::cerr << "furrow: --size " << *options.size << ": expected WxH, e.g. 1920x1080\n";
      return kExitBadInput;
    }
    spec.width = w;
    spec.height = h;
  }
  const int count = RunFile::SnapshotCount(h5);
  if (count == 0) {
    std::cerr << "furrow: " << h5 << " holds no snapshots (output.snapshot_interval was 0)\n";
    return kExitBadInput;
  }
  const std::string out = options.out_dir.empty() ? options.run_dir + "/render" : options.out_dir;
  std::filesystem::create_directories(out);
  FrameRecorder frames(spec, out);
  if (!frames.ok()) {
    std::cerr << "furrow: " << frames.error() << "\n";
    return kExitBadInput;
  }
  const std::vector<ForceLogRow> rows = RunFile::ReadSeries(h5);
  // Overlays are recomputed from the snapshot, as during the run.
  Scene analysed = *scene;
  analysed.render = spec;
  RunAnalysis analysis(analysed);
  const bool analyse = AnalysisWanted(analysed);
  for (int k = 0; k < count; ++k) {
    const Snapshot snap = RunFile::ReadSnapshot(h5, k);
    std::vector<ForceLogRow> history;
    for (const ForceLogRow& r : rows) {
      if (r.time <= snap.time + 1e-12) history.push_back(r);
    }
    std::optional<SnapshotAnalysis> a;
    if (analyse) a = analysis.Analyse(snap);
    FrameOverlays o;
    if (a) {
      o = OverlaysOf(*a);
      o.model_theta = analysis.ModelBandAngle(snap.plate_displacement);
    }
    const Frame frame = BuildFrame(*scene, spec, snap, history, o);
    frames.Record(frame);
    if (k + 1 == count && !options.frame_json.empty()) {
      if (std::string e = WriteFrameJson(frame, options.frame_json); !e.empty()) {
        std::cerr << "furrow: " << options.frame_json << ": " << e << "\n";
      }
    }
  }
  std::cout << frames.Close() << "\n";
  return frames.ok() ? kExitOk : kExitStopped;
}

int FitCommand(const FitOptions& options) {
  const std::string h5 = RunFilePath(options.run_dir);
  if (h5.empty()) return kExitBadInput;
  std::optional<Scene> scene = SceneOfRun(h5);
  if (!scene) return kExitBadInput;
  scene->analysis.printed_form = options.printed;
  scene->analysis.pile = scene->analysis.fit = true;
  RunAnalysis analysis(*scene);
  double repose = options.repose_deg ? *options.repose_deg * kDegree : NAN;
  if (!options.repose_deg) {
    // alpha_r measured on the run's snapshots, as the run's own summary does.
    for (int k = 0, n = RunFile::SnapshotCount(h5); k < n; ++k) {
      analysis.Analyse(RunFile::ReadSnapshot(h5, k));
    }
    const std::optional<double> measured = analysis.MeasuredRepose();
    if (!measured) {
      std::cerr << "furrow: no angle of repose could be measured from the snapshots; give "
                   "--repose DEG\n";
      return kExitBadInput;
    }
    repose = *measured;
  }
  const WedgeModelParams model = WedgeModelFor(*scene, repose);
  std::vector<double> x, force;
  TotalForceCurve(RunFile::ReadSeries(h5), &x, &force);
  const FrictionFit fit = FitDynamicFrictionAngle(model, x, force, {});
  if (!fit.ok) {
    std::cerr << "furrow: " << fit.message << "\n";
    return kExitStopped;
  }
  std::printf("phi_d = %.2f +- %.2f deg (alpha_r = %.1f deg, %s form of Eq. 6, %d points, "
              "rms residual %.1f N/m)\n",
              fit.phi_d / kDegree, fit.sigma_phi_d / kDegree, repose / kDegree,
              options.printed ? "printed" : "derived", fit.points, fit.rms_residual);
  return kExitOk;
}

int ModelCommand(const ModelOptions& o) {
  WedgeModelParams p;
  p.angle = o.angle_deg * kDegree;
  p.depth = o.depth;
  p.friction_angle = o.phi_d_deg * kDegree;
  p.repose = o.repose_deg * kDegree;
  p.bulk_density = o.bulk_density;
  p.form = o.printed ? WedgeForm::kPrinted : WedgeForm::kDerived;
  try {
    ValidateWedgeModel(p);
  } catch (const std::invalid_argument& e) {
    std::cerr << "furrow model: " << e.what() << "\n";
    return kExitBadInput;
  }
  std::cout << FormatWedgeCurveCsv(WedgeModelCurve(p, o.travel, o.points));
  return kExitOk;
}

}  // namespace furrow
