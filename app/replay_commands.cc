#include "app/replay_commands.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "app/exit_codes.h"
#include "app/model_curve.h"
#include "app/run_analysis.h"
#include "app/run_file.h"
#include "app/run_replay.h"
#include "engine/analysis/friction_fit.h"
#include "engine/analysis/wedge_model.h"
#include "engine/errors.h"
#include "engine/model.h"
#include "engine/units.h"

namespace furrow {

int FitCommand(const FitOptions& options) {
  const std::string h5 = RunFilePath(options.run_dir);
  Scene scene = SceneOfRun(h5);
  scene.analysis.printed_form = options.printed;
  scene.analysis.pile = scene.analysis.fit = true;
  const Model model = CompileModel(scene);
  RunAnalysis analysis(model);
  double repose = options.repose_deg ? Radians(*options.repose_deg) : NAN;
  if (const std::optional<double> saved = SavedRepose(options.run_dir);
      !options.repose_deg && saved) {
    repose = *saved;  // the run's own measurement, over its time windows
  } else if (!options.repose_deg) {
    // alpha_r measured on the run's saved snapshots (one at a time: no windows).
    for (int k = 0, n = RunFile::SnapshotCount(h5); k < n; ++k) {
      analysis.Analyse(RunFile::ReadSnapshot(h5, k));
    }
    const Measured measured = analysis.MeasuredRepose();
    if (!measured.ok()) {
      throw InputError(
          "no angle of repose could be measured from the snapshots; give --repose DEG");
    }
    repose = measured.value;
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
