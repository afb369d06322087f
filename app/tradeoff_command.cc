#include "app/tradeoff_command.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "app/exit_codes.h"
#include "app/report_load.h"
#include "app/study_command.h"
#include "app/study_ensemble.h"
#include "app/study_file.h"
#include "app/study_folder.h"
#include "app/tradeoff.h"
#include "engine/errors.h"
#include "render/png_io.h"
#include "render/renderer.h"

namespace furrow {

namespace fs = std::filesystem;

namespace {

// Each case's cost from its complete runs' summary.json, and its grain count (the first
// complete run's).
void ReadCosts(const std::string& dir, const StudyPlan& plan, std::vector<TradeoffCost>* costs,
               std::vector<int>* grains) {
  std::vector<std::vector<double>> wall(plan.cases.size()), steps(plan.cases.size()),
      grain_steps(plan.cases.size());
  grains->assign(plan.cases.size(), 0);
  for (const StudyRun& run : plan.runs) {
    const std::string path = (fs::path(dir) / run.path / "summary.json").string();
    const std::optional<std::string> text = ReadWholeFile(path);
    if (!text) continue;  // not run in this folder: the ensemble says what is missing
    nlohmann::json s;
    try {
      s = nlohmann::json::parse(*text);
    } catch (const nlohmann::json::exception& e) {
      throw IoError(path + ": not JSON: " + e.what());
    }
    if (s.value("/status/state"_json_pointer, std::string()) != "complete") continue;
    const size_t c = size_t(run.case_index);
    const double w = s.value("wall_time_s", kTradeoffNone);
    const double n = s.value("steps", kTradeoffNone);
    const int g = s.value("grain_count", 0);
    wall[c].push_back(w);
    steps[c].push_back(n);
    grain_steps[c].push_back(n * g);
    if ((*grains)[c] == 0) (*grains)[c] = g;
  }
  costs->clear();
  for (size_t c = 0; c < plan.cases.size(); ++c) {
    TradeoffCost cost;
    const BinStats w = MeanAndStandardError(wall[c]);
    cost.wall_s = w.mean;
    cost.wall_se = w.se;
    cost.steps = MeanAndStandardError(steps[c]).mean;
    cost.grain_steps = MeanAndStandardError(grain_steps[c]).mean;
    cost.runs = int(wall[c].size());
    costs->push_back(cost);
  }
}

constexpr const char* kPreamble =
    "# Speed against accuracy: `furrow tradeoff`\n\n"
    "Each table is one study: one knob (its last axis) over its values, the first value the "
    "reference. Every case has its own seeds' beds and runs, so each error is the difference "
    "of two independent ensembles, given as mean ± one standard error (a 95 % interval is "
    "± 1.96 of them; tradeoff.csv lists it). **systematic** marks a mean error more than two "
    "standard errors from zero: the knob moves the result. Without it, the error is not "
    "resolved at this ensemble size: it is smaller than about twice the standard error.\n\n"
    "- whole travel: each run's mean over the plate's travel, averaged over seeds (the pile "
    "height: the mean over the windows, with the mean of their standard errors, an upper "
    "bound).\n"
    "- worst window: the largest |case − reference| over the study's travel windows, with "
    "that window's standard error.\n"
    "- x = 6 d: the census of the inertial number at the first snapshot at x ≥ 6 d (the "
    "paper's Fig. 8): the bed's shares below I = 1e-3, the near-plate median I, and the "
    "distance from the plate from which the bed is mostly quasi-static (summary.json's "
    "quasi_static_from_d, mean over the runs that have one).\n"
    "- Forces and the pile height are relative to the reference's mean over the travel; "
    "phi_d and the near-plate median inertial number to the reference's value; the bed's "
    "shares below I = 1e-3 (all of it, and beyond 10 d of the plate) are in percentage "
    "points (pt). The reference's row gives its own value, mean ± se over its seeds.\n"
    "- cost: the runs' mean wall time (the run only; beds are prepared once per seed and "
    "cached) ± its standard error, and the grain-steps (steps x grains), which do not depend "
    "on the machine.\n\n";

}  // namespace

int TradeoffCommand(const TradeoffOptions& options) {
  if (options.studies.empty()) throw InputError("furrow tradeoff: give at least one study file");
  // Every study file is read and checked before anything runs.
  std::vector<StudySpec> specs;
  for (const std::string& path : options.studies) {
    StudyLoad load = LoadStudyFile(path);
    if (!load.spec) {
      for (const SceneIssue& e : load.errors)
        std::fprintf(stderr, "error: %s\n", e.Format().c_str());
      std::fprintf(stderr, "furrow: %zu error(s) in %s; nothing was run\n", load.errors.size(),
                   path.c_str());
      return kExitBadInput;
    }
    if (load.spec->axes.empty()) {
      throw InputError(path + ": the study has no [axes]: a tradeoff study varies one knob");
    }
    specs.push_back(std::move(*load.spec));
  }
  std::vector<TradeoffStudy> studies;
  for (const StudySpec& spec : specs) {
    const std::string dir = (fs::path(options.out_dir) / spec.name).string();
    if (!options.quiet)
      std::fprintf(stderr, "tradeoff: %s -> %s\n", spec.path.c_str(), dir.c_str());
    StudyOptions study;
    study.study_path = spec.path;
    study.out_dir = dir;
    study.jobs = options.jobs;
    study.quiet = options.quiet;
    if (const int rc = StudyCommand(study); rc != kExitOk) {
      std::fprintf(stderr,
                   "furrow: tradeoff: the study %s did not finish (exit %d); rerun the "
                   "same command to resume it\n",
                   spec.path.c_str(), rc);
      return rc;
    }
    const StudyIndex index = ReadStudyIndex(dir);
    const ReportData data = LoadReportData(dir, false);
    std::vector<TradeoffCost> costs;
    std::vector<int> grains;
    ReadCosts(dir, index.plan, &costs, &grains);
    studies.push_back(CompareWithReference(data, index, costs, grains));
  }

  std::error_code error;
  fs::create_directories(options.out_dir, error);
  const std::string md = (fs::path(options.out_dir) / "tradeoff.md").string();
  const std::string csv = (fs::path(options.out_dir) / "tradeoff.csv").string();
  const std::string png = (fs::path(options.out_dir) / "tradeoff.png").string();
  const std::string tables = TradeoffMarkdown(studies);
  const Canvas chart = TradeoffChart(studies);
  // No chart when no knob changes the runs (all of them are costs only): said, not drawn.
  const std::string picture =
      chart.charts.empty()
          ? "No chart: no knob here changes what is simulated (the steps or the grains), so "
            "every drag error is the log's sampling; the tables give the costs.\n\n"
          : "![error against cost](tradeoff.png)\n\n";
  WriteFileAtomically(md, std::string(kPreamble) + picture + tables);
  WriteFileAtomically(csv, TradeoffCsv(studies));
  std::error_code stale;
  fs::remove(png, stale);  // a chart from an earlier run would no longer match the tables
  if (!chart.charts.empty()) {
    const int width = std::min(3000, 200 + 1000 * int(chart.charts.size()));
    std::string why;
    const std::unique_ptr<Renderer> renderer =
        Renderer::Create(width, 1000, DefaultFontPath(), &why);
    if (!renderer) throw InputError("the renderer cannot start: " + why);
    Image image;
    if (std::string e = renderer->Render(chart, &image); !e.empty()) {
      throw IoError("the tradeoff chart is not drawn: " + e);
    }
    if (std::string e = WritePng(image, png); !e.empty()) throw IoError(e);
  }
  if (!options.quiet) {
    std::printf("%s", tables.c_str());
    std::printf("tradeoff: %s, %s%s\n", md.c_str(), csv.c_str(),
                chart.charts.empty() ? " (no chart)" : (", " + png).c_str());
  }
  return kExitOk;
}

}  // namespace furrow
