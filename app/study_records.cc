#include "app/study_records.h"

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "app/force_csv.h"
#include "app/run_file.h"
#include "app/study_folder.h"

namespace furrow {
namespace {

namespace fs = std::filesystem;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// summary.json writes NaN as null.
double NumberAt(const nlohmann::json& object, const char* key) {
  if (!object.is_object()) return kNaN;
  const auto it = object.find(key);
  return it != object.end() && it->is_number() ? it->get<double>() : kNaN;
}

nlohmann::json ReadSummary(const std::string& path) {
  const std::optional<std::string> text = ReadWholeFile(path);
  if (!text) return nullptr;
  try {
    return nlohmann::json::parse(*text);
  } catch (const nlohmann::json::exception& e) {
    throw IoError(path + ": not JSON: " + e.what());
  }
}

}  // namespace

RunRecord ReadRunRecord(const std::string& folder, const StudyRun& run, EnsembleRun* data) {
  RunRecord record;
  record.case_index = run.case_index;
  record.seed = run.seed;
  record.path = run.path;
  record.scene_hash = run.scene_hash;
  const std::string dir = (fs::path(folder) / run.path).string();
  const StoredRunStatus status = ReadRunStatus(dir, run.scene_hash);
  record.status = status.status;
  record.message = status.message;
  if (status.status == "missing" || status.status == "stale") return record;

  const std::string summary_path = dir + "/summary.json";
  const nlohmann::json summary = ReadSummary(summary_path);
  if (summary.is_object()) {
    record.grain_count = summary.value("grain_count", int64_t{0});
    record.steps = summary.value("steps", int64_t{0});
    record.wall_time = NumberAt(summary, "wall_time_s");
    for (const nlohmann::json& w : summary.value("travel_windows", nlohmann::json::array())) {
      record.window_drag.push_back(NumberAt(w, "mean_drag_N_per_m"));
      record.window_lift.push_back(NumberAt(w, "mean_lift_N_per_m"));
    }
    const nlohmann::json whole = summary.value("whole_travel", nlohmann::json::object());
    record.whole_drag = NumberAt(whole, "mean_drag_N_per_m");
    record.whole_lift = NumberAt(whole, "mean_lift_N_per_m");
    const nlohmann::json fit =
        summary.value("/extra/analysis/wedge_model/fit"_json_pointer, nlohmann::json::object());
    if (fit.value("ok", false)) record.phi_d = NumberAt(fit, "phi_d_deg");
  }
  if (!data || record.status != "complete") return record;

  data->rows.clear();
  data->snapshots.clear();
  std::error_code error;
  if (fs::exists(dir + "/forces.csv", error)) {
    data->rows = ForceCsv::Read(dir + "/forces.csv");
  } else if (fs::exists(dir + "/run.h5", error)) {
    data->rows = RunFile::ReadSeries(dir + "/run.h5");
  }
  const nlohmann::json snapshots =
      summary.is_object()
          ? summary.value("/extra/analysis/snapshots"_json_pointer, nlohmann::json::array())
          : nlohmann::json::array();
  for (const nlohmann::json& s : snapshots) {
    SnapshotMeasures m;
    m.x = NumberAt(s, "x_m");
    m.pile_height = NumberAt(s, "pile_height_m");
    m.repose = NumberAt(s, "repose_deg");
    m.theta = NumberAt(s, "theta_deg");
    m.wedge_mass = NumberAt(s, "wedge_mass_kg_per_m");
    if (std::isfinite(m.x)) data->snapshots.push_back(m);
  }
  return record;
}

}  // namespace furrow
