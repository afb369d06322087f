// Reading a study's runs back from their folders, for the ensemble: each run's status and
// summary numbers (a row of study.h5's /runs), and for a complete run its force log
// (forces.csv, else run.h5) and its analysed snapshots (summary.json extra.analysis.snapshots).
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "app/study_ensemble.h"
#include "app/study_plan.h"

namespace furrow {

// One run of the study, as its folder tells it.
struct RunRecord {
  int case_index = 0;
  uint64_t seed = 0;
  std::string path;        // in the study folder: "runs/case-003/seed-0007"
  std::string scene_hash;  // of the scene it ran (16 hex digits)
  std::string status;      // StoredRunStatus::status: "complete", "unstable", "failed", ...
  std::string message;     // why it stopped, when it did
  int64_t grain_count = 0;
  int64_t steps = 0;
  double wall_time = std::numeric_limits<double>::quiet_NaN();   // s, the run's own
  std::vector<double> window_drag;                               // N/m, summary's windows
  std::vector<double> window_lift;                               // N/m
  double whole_drag = std::numeric_limits<double>::quiet_NaN();  // N/m, over the whole travel
  double whole_lift = std::numeric_limits<double>::quiet_NaN();  // N/m
  double phi_d = std::numeric_limits<double>::quiet_NaN();       // degrees, fitted (analysis.fit)
};

// Reads the run `run` of the study folder `folder`. When `data` is given and the run is
// complete, fills it with the run's force log and snapshot measures. Throws IoError naming
// the file when a complete run's files cannot be read.
RunRecord ReadRunRecord(const std::string& folder, const StudyRun& run, EnsembleRun* data);

}  // namespace furrow
