// furrow render RUN_DIR [RUN_DIR ...]: frames and video again from runs' snapshots, one
// run in a frame of its own or several side by side aligned on travel, then (with
// --golden DIR) the pictures compared with golden ones.
//
// Which frames: one per snapshot of the (first) run, as the run saved them; when the
// scene has a lesson playback ([lesson] playback), the playback's frames, each at its own
// travel, the grains interpolated between the two snapshots around it (app/snapshot_
// interpolation.h). Side by side, every panel shows its run at the frame's travel.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/compare_command.h"
#include "app/exit_codes.h"
#include "app/frame_recorder.h"
#include "app/render_model.h"
#include "app/replay_commands.h"
#include "app/run_replay.h"
#include "app/side_by_side.h"
#include "app/wedge_overlay.h"
#include "engine/errors.h"
#include "render/frame_json.h"

namespace furrow {

namespace fs = std::filesystem;

namespace {

// "1920x1080" -> width, height.
void ParseSize(const std::string& text, RenderModel& render) {
  std::string error;
  if (!ParseRenderSize(text, &render.width, &render.height, &error)) {
    throw InputError("--size " + text + ": " + error);
  }
}

// "3x1" -> columns, rows, with room for `panels`.
void ParseGrid(const std::string& text, int panels, int* columns, int* rows) {
  char rest = 0;
  if (std::sscanf(text.c_str(), "%dx%d%c", columns, rows, &rest) != 2 || *columns < 1 ||
      *rows < 1 || *columns > 16 || *rows > 16) {
    throw InputError("--grid " + text + ": expected COLUMNSxROWS, each 1 to 16, e.g. 3x1");
  }
  if (*columns * *rows < panels) {
    throw InputError("--grid " + text + ": " + std::to_string(*columns * *rows) + " cells for " +
                     std::to_string(panels) + " runs");
  }
}

// The golden pictures of DIR and the rendered one of the same name: a frame
// (out/frames/NAME) or a still (out/NAME).
std::vector<ImagePair> GoldenPairs(const std::string& out, const std::string& golden_dir) {
  std::vector<ImagePair> pairs = PairImages(out + "/frames", golden_dir);
  for (ImagePair& p : pairs) {
    const std::string still = out + "/" + p.name;
    if (!fs::exists(p.actual) && fs::exists(still)) p.actual = still;
  }
  return pairs;
}

SideBySideRun PartOf(RunReplay& run, const Snapshot& snapshot) {
  SideBySideRun part;
  part.model = &run.model();
  part.render = &run.render();
  part.rows = &run.rows();
  part.snapshot = snapshot;
  part.overlays = run.OverlaysNear(snapshot.plate_displacement);
  return part;
}

}  // namespace

int RenderCommand(const RenderOptions& options) {
  if (options.run_dirs.empty()) throw InputError("give the folder of at least one run");
  const int n = int(options.run_dirs.size());
  int columns = n, rows = 1;
  if (options.grid) ParseGrid(*options.grid, n, &columns, &rows);
  const bool side_by_side = n > 1 || options.grid.has_value();
  if (!options.golden_dir.empty() && !fs::is_directory(options.golden_dir)) {
    throw InputError("--golden " + options.golden_dir + ": no such folder");
  }

  std::vector<std::unique_ptr<RunReplay>> runs;
  for (const std::string& dir : options.run_dirs) {
    runs.push_back(std::make_unique<RunReplay>(dir, options.layers, false));
    RenderModel& render = runs.back()->render();
    if (options.video) render.video = *options.video;
    if (options.size) ParseSize(*options.size, render);
  }
  RunReplay& first = *runs.front();
  const RenderModel& render = first.render();
  const std::string out =
      options.out_dir.empty() ? options.run_dirs.front() + "/render" : options.out_dir;
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw InputError("cannot create the output folder " + out + ": " + ec.message());
  const FrameSchedule schedule(render, first.model().plate.speed);
  FrameRecorder frames(render, out, schedule);
  if (!frames.ok()) throw InputError(frames.error());

  double travel = 0.0;
  for (const auto& r : runs) travel = std::max(travel, r->final_travel());
  // The playback's frames, or one per snapshot of the first run.
  std::vector<double> travels;
  if (!render.playback.empty()) travels = schedule.Travels(travel);
  const bool per_snapshot = travels.empty();
  if (per_snapshot) {
    for (const Snapshot& s : first.snapshots()) travels.push_back(s.plate_displacement);
  }

  for (size_t k = 0; k < travels.size(); ++k) {
    const double x = travels[k];
    const bool last = k + 1 == travels.size();
    Frame json_frame;
    if (!side_by_side) {
      const Snapshot snap = per_snapshot ? first.snapshots()[k] : first.At(x);
      const FrameOverlays overlays = first.OverlaysNear(snap.plate_displacement);
      json_frame = BuildFrame(first.model(), render, snap, first.HistoryUntil(snap.time), overlays);
      frames.Record(json_frame);
    } else {
      std::vector<SideBySideRun> parts;
      for (size_t i = 0; i < runs.size(); ++i) {
        const Snapshot snap = (per_snapshot && i == 0) ? first.snapshots()[k] : runs[i]->At(x);
        parts.push_back(PartOf(*runs[i], snap));
      }
      const Canvas canvas = BuildSideBySide(parts, x, {columns, rows, travel, false});
      frames.Record(canvas);
      if (last) json_frame = canvas.panels.front();
    }
    if (last && !options.frame_json.empty()) {
      if (std::string e = WriteFrameJson(json_frame, options.frame_json); !e.empty()) {
        std::cerr << "furrow: " << options.frame_json << ": " << e << "\n";
      }
    }
  }

  // The closing still: the last snapshot with the wedge model over it.
  if (render.wedge_still) {
    const std::string path = out + "/wedge_still.png";
    std::string e;
    if (!side_by_side) {
      // alpha_r from every snapshot first: the overlays are those of the last one.
      const std::optional<double> repose = first.MeasuredRepose();
      const Snapshot& snap = first.snapshots().back();
      const FrameOverlays overlays = first.OverlaysNear(snap.plate_displacement);
      e = frames.RecordStill(WedgeStillFrame(first.model(), render, snap,
                                             first.HistoryUntil(snap.time), overlays, repose),
                             path);
    } else {
      std::vector<SideBySideRun> parts;
      for (const auto& r : runs) {
        const std::optional<double> repose = r->MeasuredRepose();
        parts.push_back(PartOf(*r, r->snapshots().back()));
        parts.back().repose = repose;
      }
      e = frames.RecordStill(BuildSideBySide(parts, travel, {columns, rows, travel, true}), path);
    }
    if (!e.empty()) std::cerr << "furrow: " << path << ": " << e << "\n";
  }
  std::cout << frames.Close() << "\n";
  if (!frames.ok()) return kExitStopped;
  if (options.golden_dir.empty()) return kExitOk;
  CompareOptions compare;
  compare.tolerance = options.tolerance;
  compare.diff_dir = options.diff_dir;
  return CompareImageSets(GoldenPairs(out, options.golden_dir), compare, std::cout);
}

}  // namespace furrow
