#include "app/report_runs.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>

#include "app/force_csv.h"
#include "app/study_folder.h"  // ReadWholeFile

namespace furrow {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// summary.json writes NaN as null; a missing key is NaN too.
double NumberAt(const json& object, const json::json_pointer& pointer) {
  if (!object.contains(pointer)) return kNaN;
  const json& v = object.at(pointer);
  return v.is_number() ? v.get<double>() : kNaN;
}

json ReadSummary(const std::string& path) {
  const std::optional<std::string> text = ReadWholeFile(path);
  if (!text) throw IoError(path + ": cannot read");
  try {
    return json::parse(*text);
  } catch (const json::exception& e) {
    throw IoError(path + ": not JSON: " + e.what());
  }
}

void ReadSummaryMeasures(const json& s, std::array<double, kCaseMeasures>* m) {
  (*m)[kMeasureDrag] = NumberAt(s, "/whole_travel/mean_drag_N_per_m"_json_pointer);
  (*m)[kMeasureLift] = NumberAt(s, "/whole_travel/mean_lift_N_per_m"_json_pointer);
  (*m)[kMeasureDragOverLift] = NumberAt(s, "/whole_travel/drag_over_lift"_json_pointer);
  (*m)[kMeasureRepose] = NumberAt(s, "/extra/analysis/repose_measured/deg"_json_pointer);
  (*m)[kMeasureTheta] = NumberAt(s, "/extra/analysis/band_angle_measured/deg"_json_pointer);
  (*m)[kMeasureWedgeMass] = NumberAt(s, "/extra/analysis/final/wedge_mass_kg_per_m"_json_pointer);
  const json::json_pointer fit("/extra/analysis/wedge_model/fit");
  if (s.contains(fit) && s.at(fit).value("ok", false)) {
    (*m)[kMeasurePhiD] = NumberAt(s.at(fit), "/phi_d_deg"_json_pointer);
  }
}

// The total force |(drag, lift)| per curve bin, binned as study.h5 bins drag and lift
// (RunBinMeans: rows of the moving plate within the travel).
std::vector<double> TotalForceBins(const std::string& dir, double travel, int bins) {
  std::vector<ForceLogRow> rows;
  std::error_code error;
  if (fs::exists(dir + "/forces.csv", error)) {
    rows = ForceCsv::Read(dir + "/forces.csv");
  } else if (fs::exists(dir + "/run.h5", error)) {
    rows = RunFile::ReadSeries(dir + "/run.h5");
  }
  EnsembleRun run;
  run.rows = std::move(rows);
  for (ForceLogRow& r : run.rows) {
    r.drag = std::hypot(r.drag, r.lift);
    r.lift = 0.0;
  }
  return RunBinMeans(run, travel, bins)[kDrag];
}

double MeanDiameter(const Snapshot& s) {
  double sum = 0.0;
  for (double r : s.radius) sum += 2.0 * r;
  return s.radius.empty() ? kNaN : sum / static_cast<double>(s.radius.size());
}

// The first snapshot at or past x with an inertial-number field, and its census.
std::optional<RunFigure8> ReadFigure8(const std::string& h5, double x, double window) {
  std::error_code error;
  if (!fs::exists(h5, error)) return std::nullopt;
  const int count = RunFile::SnapshotCount(h5);
  for (int k = 0; k < count; ++k) {
    Snapshot snapshot = RunFile::ReadSnapshot(h5, k);
    if (snapshot.plate_displacement < x - 1e-9) continue;
    const std::vector<std::string> names = RunFile::FieldNames(h5, k);
    if (std::find(names.begin(), names.end(), "inertial_number") == names.end()) continue;
    RunFigure8 out;
    out.field = RunFile::ReadField(h5, k, "inertial_number");
    CoarseFields fields;
    fields.grid = out.field.grid;
    fields.computed = kFieldInertialNumber;
    fields.mean_diameter = MeanDiameter(snapshot);
    fields.inertial_number = out.field.values;
    out.census = CensusOfInertialNumber(fields, snapshot, window);
    out.snapshot = std::move(snapshot);
    return out;
  }
  return std::nullopt;
}

}  // namespace

ReportRun ReadReportRun(const std::string& dir, double travel, int bins, double figure8_x,
                        bool keep_field) {
  ReportRun run;
  run.measures.fill(kNaN);
  const json summary = ReadSummary(dir + "/summary.json");
  ReadSummaryMeasures(summary, &run.measures);
  run.total_force = TotalForceBins(dir, travel, bins);
  const double window = NumberAt(summary, "/extra/analysis/figure8/velocity_window_s"_json_pointer);
  run.figure8 = ReadFigure8(dir + "/run.h5", figure8_x, std::isfinite(window) ? window : 0.0);
  if (run.figure8) {
    const InertialNumberCensus& c = run.figure8->census;
    run.measures[kMeasureBedBelow] = c.below;
    run.measures[kMeasureFarBelow] = c.far_below;
    run.measures[kMeasureNearAbove] = c.near_above;
    run.measures[kMeasureNearI] = c.near_median;
    run.measures[kMeasureQuasiFrom] = c.quasi_static_from_d;
    if (!keep_field) {
      run.figure8->field.values.clear();
      run.figure8->snapshot = Snapshot();
    }
  }
  return run;
}

}  // namespace furrow
