// One complete run of a study as the report reads it: the numbers of its summary.json, its
// total force per travel bin (from its force log), and the inertial number at x = 6 d
// (its run.h5 field at the first analysed snapshot at or past 6 d, the snapshot the run's
// own Fig. 8 census took).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "app/report_data.h"
#include "app/run_analysis.h"
#include "app/run_file.h"

namespace furrow {

struct RunFigure8 {
  InertialNumberCensus census;
  StoredField field;  // inertial_number
  Snapshot snapshot;
};

struct ReportRun {
  std::array<double, kCaseMeasures> measures;  // NaN where the run has none
  std::vector<double> total_force;             // N/m per curve bin (NaN: no rows there)
  std::optional<RunFigure8> figure8;           // when the run stored the inertial number
};

// Reads the run folder `dir` (summary.json, forces.csv or run.h5). `figure8_x` is the
// travel of Fig. 8 (6 d, m); `keep_field` keeps the field and snapshot (the census is
// always taken). Throws IoError naming the file when a file cannot be read.
ReportRun ReadReportRun(const std::string& dir, double travel, int bins, double figure8_x,
                        bool keep_field);

}  // namespace furrow
