// furrow: DEM of an inclined plate dragged through a granular bed.
// The command line: parses arguments and hands each subcommand to its module.
#include <malloc.h>

#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <limits>
#include <optional>

#include "app/bed_command.h"
#include "app/bench_command.h"
#include "app/compare_command.h"
#include "app/exit_codes.h"
#include "app/lammps_commands.h"
#include "app/merge_command.h"
#include "app/process_pool.h"
#include "app/replay_commands.h"
#include "app/report_command.h"
#include "app/run_command.h"
#include "app/scene_schema.h"
#include "app/study_command.h"
#include "app/tradeoff_command.h"
#include "engine/errors.h"

namespace furrow {
const char* Version();

namespace {

// A number option must be a finite number: CLI11's range checks let nan through.
const CLI::Validator kFinite(
    [](std::string& text) {
      char* end = nullptr;
      const double value = std::strtod(text.c_str(), &end);
      return (end && *end == '\0' && std::isfinite(value)) ? std::string()
                                                           : "not a finite number: " + text;
    },
    "FINITE");

// A seed as a scene file can hold it: 0 .. INT64_MAX (TOML's integers), given in digits.
// CLI11 would turn a larger number into INT64_MAX without a word.
std::optional<uint64_t> ParseSeed(const std::optional<std::string>& text) {
  if (!text) return std::nullopt;
  int64_t value = 0;
  const char* end = text->data() + text->size();
  const auto [ptr, ec] = std::from_chars(text->data(), end, value);
  if (text->empty() || ec != std::errc() || ptr != end || value < 0) {
    throw InputError("--seed " + *text + ": expected an integer from 0 to " +
                     std::to_string(std::numeric_limits<int64_t>::max()));
  }
  return uint64_t(value);
}

int Dispatch(int argc, char** argv);

}  // namespace
}  // namespace furrow

int main(int argc, char** argv) {
  // Arrays of a megabyte and more get pages of their own, given back when they are freed.
  // glibc otherwise raises its threshold to the largest block freed so far, and a big bed's
  // rebuilt lists and the bench's runs one after the other then left holes in the heap: a
  // million grains' `furrow bench --grains` peaked at 0.88-0.92 GB, against 0.75 GB with this.
  mallopt(M_MMAP_THRESHOLD, 1 << 20);
  furrow::SetChildEntry(&furrow::Dispatch);  // a study's runs start as copies of this process
  return furrow::Dispatch(argc, argv);
}

namespace furrow {
namespace {

int Dispatch(int argc, char** argv) {
  CLI::App app{"furrow: an inclined plate dragged through a granular bed (2D DEM)"};
  app.set_version_flag("--version", Version());
  app.require_subcommand(1);

  RunOptions run;
  std::optional<std::string> seed;
  CLI::App* run_cmd = app.add_subcommand("run", "simulate a scene and write its outputs");
  run_cmd->add_option("scene", run.scene_path, "scene file (TOML)")->required();
  run_cmd->add_option("-o,--out", run.out_dir, "output folder (default out/<scene name>)");
  run_cmd->add_option("--seed", seed, "random seed (overrides the scene's)");
  run_cmd->add_option("--threads", run.threads, "OpenMP threads (overrides the scene's)")
      ->check(CLI::Range(1, kMaxThreads));
  run_cmd->add_option("--set", run.overrides, "override a scene value: key=value (repeatable)");
  run_cmd->add_flag("-q,--quiet", run.quiet, "no progress output");
  run_cmd->add_flag("--force", run.force,
                    "replace a run already in the output folder (what furrow wrote there is "
                    "removed first)");

  std::string check_path;
  std::vector<std::string> check_overrides;
  CLI::App* check_cmd = app.add_subcommand("check", "validate a scene file and run nothing");
  check_cmd->add_option("scene", check_path, "scene file (TOML)")->required();
  check_cmd->add_option("--set", check_overrides, "override a scene value: key=value");

  BenchOptions bench;
  CLI::App* bench_cmd =
      app.add_subcommand("bench", "grain-steps per second of the plow phase, per stage");
  bench_cmd->add_option("scene", bench.scene_path, "scene file (default: the paper's A60 V0.10)");
  CLI::Option* bench_steps =
      bench_cmd->add_option("--steps", bench.steps, "timed steps per thread count")
          ->check(CLI::PositiveNumber);
  std::vector<double> bench_grains;  // doubles, so that 1e5 reads as a number
  bench_cmd
      ->add_option("--grains", bench_grains,
                   "the scaling table: bed sizes, e.g. 1e3,1e4,1e5,1e6 (copies of the scene's "
                   "bed side by side)")
      ->delimiter(',')
      ->check(CLI::Range(100.0, 4e6));
  bench_cmd->add_option("--threads", bench.max_threads, "largest thread count (default: all)")
      ->check(CLI::Range(1, kMaxThreads));

  RenderOptions render;
  std::vector<std::string> layers;
  std::string size, grid;
  bool video = false, no_video = false;
  ToleranceFlags render_tolerance;
  CLI::App* render_cmd = app.add_subcommand(
      "render", "frames and video again from runs' snapshots (run.h5), several side by side");
  render_cmd->add_option("run_dir", render.run_dirs, "folders runs wrote (several: side by side)")
      ->required();
  render_cmd->add_option("--grid", grid, "panels COLUMNSxROWS, e.g. 1x3 (default: one row)");
  render_cmd->add_option("--golden", render.golden_dir,
                         "compare the pictures with this folder's PNGs of the same names "
                         "(exit 0 all match, 1 some differ, 2 bad input)");
  render_cmd->add_option("--diff-dir", render.diff_dir,
                         "difference images of --golden (default: next to the frames)");
  AddToleranceOptions(render_cmd, &render_tolerance);
  render_cmd->add_option("-o,--out", render.out_dir, "output folder (default RUN_DIR/render)");
  render_cmd
      ->add_option("--layers", layers,
                   "layers: grains walls arrows inertial_number shear_band pile text "
                   "chart scalebar")
      ->delimiter(',');
  render_cmd->add_option("--size", size, "picture size WxH, e.g. 1920x1080");
  render_cmd->add_flag("--video", video, "also encode video.mp4");
  render_cmd->add_flag("--no-video", no_video, "frames only");
  render_cmd->add_option("--frame-json", render.frame_json,
                         "also write the last frame's plain data (the renderer's input) as JSON");

  FitOptions fit;
  std::optional<double> fit_repose;
  CLI::App* fit_cmd = app.add_subcommand("fit", "fit phi_d of the wedge model to a run's forces");
  fit_cmd->add_option("run_dir", fit.run_dir, "folder a run wrote")->required();
  fit_cmd->add_option("--repose", fit_repose, "alpha_r in degrees (default: measured)")
      ->check(kFinite & CLI::Range(0.1, 89.9));
  fit_cmd->add_flag("--printed", fit.printed, "Eq. 6 as printed instead of the derived form");

  ModelOptions model;
  CLI::App* model_cmd = app.add_subcommand("model", "the wedge model's curve (Eqs. 3-8) as CSV");
  model_cmd->add_option("--angle", model.angle_deg, "plate angle A, degrees")
      ->required()
      ->check(kFinite & CLI::Range(0.1, 179.9));
  model_cmd->add_option("--depth", model.depth, "immersion depth Z, m")
      ->required()
      ->check(kFinite & CLI::PositiveNumber);
  model_cmd->add_option("--phi-d", model.phi_d_deg, "dynamic friction angle, degrees")
      ->required()
      ->check(kFinite & CLI::Range(0.0, 89.9));
  model_cmd->add_option("--repose", model.repose_deg, "angle of repose alpha_r, degrees")
      ->required()
      ->check(kFinite & CLI::Range(0.1, 89.9));
  model_cmd->add_option("--travel", model.travel, "largest plate displacement, m (default 0.1)")
      ->check(kFinite & CLI::PositiveNumber);
  model_cmd->add_option("--points", model.points, "rows (default 101)")
      ->check(CLI::Range(2, 100000));
  model_cmd->add_option("--bulk-density", model.bulk_density, "rho*, kg/m^3 (default 0.84*2550)")
      ->check(kFinite & CLI::PositiveNumber);
  model_cmd->add_flag("--printed", model.printed, "Eq. 6 as printed instead of the derived form");

  CompareOptions compare;
  ToleranceFlags compare_tolerance;
  CLI::App* compare_cmd = app.add_subcommand(
      "compare", "PNG pictures against golden ones (files or folders, pairs by file name)");
  compare_cmd->add_option("actual", compare.actual, "PNG file or folder")->required();
  compare_cmd->add_option("golden", compare.golden, "golden PNG file or folder")->required();
  compare_cmd->add_option("--diff-dir", compare.diff_dir,
                          "difference images (default: next to each actual picture)");
  AddToleranceOptions(compare_cmd, &compare_tolerance);

  StudyOptions study;
  CLI::App* study_cmd =
      app.add_subcommand("study", "every case of a study for every seed, in parallel processes");
  study_cmd->add_option("study", study.study_path, "study file (TOML, scenes/studies/README.md)")
      ->required();
  study_cmd->add_option("-o,--out", study.out_dir,
                        "output folder (default out/<study name>[-shard-K-of-N])");
  study_cmd->add_option("--jobs", study.jobs, "processes at once (default: the cores)")
      ->check(CLI::PositiveNumber);
  study_cmd->add_option("--shard", study.shard,
                        "run only part K of N (K from 0) of the runs, for a job array");
  study_cmd->add_flag("-q,--quiet", study.quiet, "no progress line");

  ReportOptions report;
  CLI::App* report_cmd = app.add_subcommand(
      "report", "the paper's figures, Table 1 and its claims checked against a study's ensemble");
  report_cmd->add_option("study", report.study_dir, "study folder (what furrow study wrote)")
      ->required();
  report_cmd->add_option("-o,--out", report.out_dir, "report folder (default STUDY/report)");
  report_cmd->add_flag("-q,--quiet", report.quiet, "no progress lines");

  TradeoffOptions tradeoff;
  CLI::App* tradeoff_cmd = app.add_subcommand(
      "tradeoff", "run one-knob studies and measure each value's cost and error against the first");
  tradeoff_cmd
      ->add_option("studies", tradeoff.studies, "study files (scenes/studies/tradeoff_*.toml)")
      ->required();
  tradeoff_cmd->add_option("-o,--out", tradeoff.out_dir, "output folder (default out/tradeoff)");
  tradeoff_cmd->add_option("--jobs", tradeoff.jobs, "processes at once (default: the cores)")
      ->check(CLI::PositiveNumber);
  tradeoff_cmd->add_flag("-q,--quiet", tradeoff.quiet, "no progress lines");

  MergeOptions merge;
  CLI::App* merge_cmd =
      app.add_subcommand("merge", "join a study's shard folders into one, with its ensemble");
  merge_cmd->add_option("folders", merge.folders, "study folders (shards)")->required();
  merge_cmd->add_option("-o,--out", merge.out_dir, "the merged study folder")->required();
  merge_cmd->add_flag("-q,--quiet", merge.quiet, "no closing summary");

  BedOptions bed;
  std::optional<std::string> bed_seed;
  CLI::App* bed_cmd =
      app.add_subcommand("bed", "prepare a scene's bed into the cache, and run nothing else");
  bed_cmd->add_option("scene", bed.scene_path, "scene file (TOML)")->required();
  bed_cmd->add_option("--seed", bed_seed, "random seed (overrides the scene's)");
  bed_cmd->add_option("--set", bed.overrides, "override a scene value: key=value (repeatable)");
  bed_cmd->add_flag("-q,--quiet", bed.quiet, "no progress output");

  ExportLammpsOptions export_lammps;
  std::optional<std::string> export_seed;
  CLI::App* export_cmd =
      app.add_subcommand("export-lammps", "write a scene and its bed as a LAMMPS input deck");
  export_cmd->add_option("scene", export_lammps.scene_path, "scene file (TOML)")->required();
  export_cmd->add_option("-o,--out", export_lammps.out_dir, "output folder")->required();
  export_cmd->add_option("--seed", export_seed, "random seed (overrides the scene's)");
  export_cmd->add_option("--set", export_lammps.overrides, "override a scene value: key=value");
  export_cmd
      ->add_option("--disc-spacing", export_lammps.disc_spacing,
                   "plate disk spacing, m (default plate.thickness / 4)")
      ->check(kFinite & CLI::PositiveNumber);
  export_cmd->add_flag("-q,--quiet", export_lammps.quiet, "no progress output");

  ImportLammpsOptions import_lammps;
  CLI::App* import_cmd = app.add_subcommand(
      "import-lammps", "a LAMMPS run of an exported deck as a furrow run folder");
  import_cmd->add_option("lammps_dir", import_lammps.lammps_dir, "folder the deck ran in")
      ->required();
  import_cmd->add_option("-o,--out", import_lammps.out_dir, "run folder to write")->required();
  import_cmd->add_flag("-q,--quiet", import_lammps.quiet, "no summary line");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }

  // One error model (engine/errors.h, app/exit_codes.h): bad input is exit 2 in every
  // subcommand, anything that stops a run or a replay part-way is exit 3.
  try {
    if (*run_cmd) {
      run.seed = ParseSeed(seed);
      return RunCommand(run);
    }
    if (*check_cmd) {
      LoadSceneForCommand(check_path, check_overrides);
      std::printf("%s: ok\n", check_path.c_str());
      return kExitOk;
    }
    if (*bench_cmd) {
      bench.steps_given = bench_steps->count() > 0;
      for (double n : bench_grains) bench.grains.push_back(int64_t(std::llround(n)));
      return BenchCommand(bench);
    }
    if (*study_cmd) return StudyCommand(study);
    if (*merge_cmd) return MergeCommand(merge);
    if (*report_cmd) return ReportCommand(report);
    if (*tradeoff_cmd) return TradeoffCommand(tradeoff);
    if (*bed_cmd) {
      bed.seed = ParseSeed(bed_seed);
      return BedCommand(bed);
    }
    if (*render_cmd) {
      if (!layers.empty()) render.layers = layers;
      if (!size.empty()) render.size = size;
      if (video) render.video = true;
      if (no_video) render.video = false;
      if (!grid.empty()) render.grid = grid;
      render.tolerance = ToleranceOf(render_tolerance);
      return RenderCommand(render);
    }
    if (*compare_cmd) {
      compare.tolerance = ToleranceOf(compare_tolerance);
      return CompareCommand(compare);
    }
    if (*fit_cmd) {
      fit.repose_deg = fit_repose;
      return FitCommand(fit);
    }
    if (*model_cmd) return ModelCommand(model);
    if (*export_cmd) {
      export_lammps.seed = ParseSeed(export_seed);
      return ExportLammpsCommand(export_lammps);
    }
    if (*import_cmd) return ImportLammpsCommand(import_lammps);
  } catch (const InputError& e) {
    std::cerr << "furrow: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "furrow: " << e.what() << "\n";
    return kExitStopped;
  }
  return kExitOk;
}

}  // namespace
}  // namespace furrow
