#include "app/replay_commands.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "app/exit_codes.h"
#include "app/frame_recorder.h"
#include "app/model_curve.h"
#include "app/render_model.h"
#include "app/run_analysis.h"
#include "app/run_file.h"
#include "app/scene_file.h"
#include "engine/analysis/friction_fit.h"
#include "engine/analysis/wedge_model.h"
#include "engine/errors.h"
#include "engine/model.h"
#include "engine/units.h"
#include "render/frame_json.h"

namespace furrow {

namespace {

// The run.h5 of a run folder, or InputError.
std::string RunFilePath(const std::string& dir) {
  const std::string h5 = dir + "/run.h5";
  if (!std::filesystem::exists(h5)) {
    throw InputError(h5 + ": no such file (give the folder a run wrote)");
  }
  CheckRunFile(h5);  // not HDF5, empty or truncated: bad input
  return h5;
}

// The scene a run was made with, from the text saved in its run.h5.
Scene SceneOfRun(const std::string& h5) {
  const auto text = RunFile::ReadMetaAttribute(h5, "scene_text");
  if (!text || !std::holds_alternative<std::string>(*text)) {
    throw InputError(h5 + ": no scene text in /meta (not a furrow run file?)");
  }
  SceneLoad load = ParseSceneText(std::get<std::string>(*text), h5 + ":/meta/scene_text");
  for (const SceneIssue& e : load.errors) std::cerr << "error: " << e.Format() << "\n";
  if (!load.scene) throw InputError(h5 + ": the scene saved in the run no longer loads");
  return *load.scene;
}

// "1920x1080" -> width, height.
void ParseSize(const std::string& text, RenderModel& render) {
  std::string error;
  if (!ParseRenderSize(text, &render.width, &render.height, &error)) {
    throw InputError("--size " + text + ": " + error);
  }
}

}  // namespace

int RenderCommand(const RenderOptions& options) {
  const std::string h5 = RunFilePath(options.run_dir);
  Scene scene = SceneOfRun(h5);
  RenderModel render = CompileRender(scene);
  if (options.layers) {
    std::string error;
    const std::optional<LayerMask> layers = ParseLayers(*options.layers, &error);
    if (!layers) throw InputError("--layers: " + error);
    render.layers = *layers;
    // The analysis below computes what the new layers draw.
    scene.render.layers = *options.layers;
  }
  if (options.video) render.video = *options.video;
  if (options.size) ParseSize(*options.size, render);
  const int count = RunFile::SnapshotCount(h5);
  if (count == 0) {
    throw InputError(h5 + " holds no snapshots (output.snapshot_interval was 0)");
  }
  const std::string out = options.out_dir.empty() ? options.run_dir + "/render" : options.out_dir;
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) throw InputError("cannot create the output folder " + out + ": " + ec.message());
  FrameRecorder frames(render, out);
  if (!frames.ok()) throw InputError(frames.error());
  const std::vector<ForceLogRow> rows = RunFile::ReadSeries(h5);
  // Overlays are recomputed from the snapshots, as during the run.
  scene.render.enabled = true;
  const Model model = CompileModel(scene);
  RunAnalysis analysis(model);
  const bool analyse = model.analysis.wanted();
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
    const Frame frame = BuildFrame(model, render, snap, history, o);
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
  Scene scene = SceneOfRun(h5);
  scene.analysis.printed_form = options.printed;
  scene.analysis.pile = scene.analysis.fit = true;
  const Model model = CompileModel(scene);
  RunAnalysis analysis(model);
  double repose = options.repose_deg ? Radians(*options.repose_deg) : NAN;
  if (!options.repose_deg) {
    // alpha_r measured on the run's snapshots, as the run's own summary does.
    for (int k = 0, n = RunFile::SnapshotCount(h5); k < n; ++k) {
      analysis.Analyse(RunFile::ReadSnapshot(h5, k));
    }
    const std::optional<double> measured = analysis.MeasuredRepose();
    if (!measured) {
      throw InputError(
          "no angle of repose could be measured from the snapshots; give --repose DEG");
    }
    repose = *measured;
  }
  const WedgeModelParams params = WedgeModelFor(model, repose);
  std::vector<double> x, force;
  TotalForceCurve(RunFile::ReadSeries(h5), &x, &force);
  const FrictionFit fit = FitDynamicFrictionAngle(params, x, force, {});
  if (!fit.ok) {
    std::cerr << "furrow: " << fit.message << "\n";
    return kExitStopped;
  }
  std::printf(
      "phi_d = %.2f +- %.2f deg (alpha_r = %.1f deg, %s form of Eq. 6, %d points, "
      "rms residual %.1f N/m)\n",
      Degrees(fit.phi_d), Degrees(fit.sigma_phi_d), Degrees(repose),
      options.printed ? "printed" : "derived", fit.points, fit.rms_residual);
  return kExitOk;
}

int ModelCommand(const ModelOptions& o) {
  WedgeModelParams p;
  p.angle = Radians(o.angle_deg);
  p.depth = o.depth;
  p.friction_angle = Radians(o.phi_d_deg);
  p.repose = Radians(o.repose_deg);
  p.bulk_density = o.bulk_density;
  p.form = o.printed ? WedgeForm::kPrinted : WedgeForm::kDerived;
  ValidateWedgeModel(p);  // InputError names the parameter
  std::string locked;
  std::cout << FormatWedgeCurveCsv(RowsWithForce(WedgeModelCurve(p, o.travel, o.points), &locked));
  if (!locked.empty()) std::cerr << "furrow: " << locked << "\n";
  return kExitOk;
}

}  // namespace furrow
