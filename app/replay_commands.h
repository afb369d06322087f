// Commands on a finished run's folder, and the model alone: no simulation.
//   furrow render RUN_DIR...  frames and video again from the snapshots in run.h5, one
//                             run or several side by side (app/render_command.cc)
//   furrow fit RUN_DIR     phi_d fitted to the run's force curve
//   furrow model ...       the wedge model's curve as CSV
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "render/image_compare.h"

namespace furrow {

struct RenderOptions {
  std::vector<std::string> run_dirs;  // one run, or several drawn side by side
  std::string out_dir;                // "" = RUN_DIR/render (the first run's)
  std::optional<std::vector<std::string>> layers;
  std::optional<std::string> size;  // "WxH"
  std::optional<bool> video;
  std::string frame_json;           // also write the last frame's data here
  std::optional<std::string> grid;  // "CxR" columns x rows; default all in a row
  std::string golden_dir;           // compare the pictures with DIR's (exit 0/1/2)
  ImageTolerance tolerance;         // for golden_dir
  std::string diff_dir;             // difference images; "" = next to the frames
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
