// Commands on a finished run's folder, and the model alone: no simulation.
//   furrow render RUN_DIR  frames and video again from the snapshots in run.h5
//   furrow fit RUN_DIR     phi_d fitted to the run's force curve
//   furrow model ...       the wedge model's curve as CSV
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace furrow {

struct RenderOptions {
  std::string run_dir;
  std::string out_dir;  // "" = RUN_DIR/render
  std::optional<std::vector<std::string>> layers;
  std::optional<std::string> size;  // "WxH"
  std::optional<bool> video;
  std::string frame_json;  // also write the last frame's data here
};
int RenderCommand(const RenderOptions& options);

struct FitOptions {
  std::string run_dir;
  std::optional<double> repose_deg;  // alpha_r; default: measured from the run's snapshots
  bool printed = false;
};
int FitCommand(const FitOptions& options);

struct ModelOptions {
  double angle_deg = 45.0, depth = 0.08, phi_d_deg = 12.0, repose_deg = 25.0;
  double travel = 0.1, bulk_density = 0.84 * 2550.0;
  int points = 101;
  bool printed = false;
};
int ModelCommand(const ModelOptions& options);

}  // namespace furrow
