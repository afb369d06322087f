// Reading a study folder for `furrow report`: study.json (the plan), study.h5 (the
// ensemble curves), and each complete run's folder (app/report_runs.h) for the numbers the
// claims average over seeds and the Fig. 8 maps.
#pragma once

#include <string>

#include "app/report_data.h"

namespace furrow {

// Throws InputError when `study_dir` is not a study folder (no study.json, or not one
// furrow wrote) or holds no ensemble (study.h5: the study is unfinished or its shards are
// not merged); IoError when a run's file cannot be read. What is missing (cases, runs,
// fields) goes into ReportData::notes. `progress` prints a line per case to stderr.
ReportData LoadReportData(const std::string& study_dir, bool progress);

}  // namespace furrow
