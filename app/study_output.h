// The ensemble of a study folder and its two files, written by `furrow study` once the folder
// holds every run, and by `furrow merge`. Computed from the runs' files alone, case by case in
// the canonical order (app/study_ensemble.h), so merging shards gives the same numbers as the
// unsharded study, bit for bit.
//
// Three binnings of the travel: "curve", bins of the study's bin_width (travel / bin_width
// rounded); "window", the runs' summary.json travel windows (output.windows); "whole", the
// whole travel as one bin.
//
// study.h5 (every dataset has `units` and `description` attributes):
//   /                       attributes: format, study, study_hash, version, base_scene,
//                           study_text, bin_width_m, and how the ensemble is computed
//   /seeds, /axes           the study's seeds and axis keys
//   /cases/case-NNN         attributes: index, label, dir (its runs: runs/case-NNN/seed-*),
//                           one per axis key with the case's value, travel_m, windows,
//                           curve_bins, run_count, runs_complete, phi_d_{mean,se}_deg, phi_d_n
//   /cases/case-NNN/runs    rows of /runs holding the case's runs, in seed order
//   /cases/case-NNN/{curve,window,whole}/
//                           x_begin_m, x_end_m and, for drag, lift, pile_height, repose,
//                           theta, wedge_mass: <q>_mean, <q>_se, <q>_n (runs with a value)
//   /runs/*                 one row per run: case, seed, path, status, message, scene_hash,
//                           grain_count, steps, wall_time_s, whole_{drag,lift}_N_per_m,
//                           window_{drag,lift}_N_per_m [runs x windows], phi_d_deg
// Only /runs/wall_time_s depends on when and where the runs ran.
//
// study.csv: one row per case and bin of each binning, the numbers of /cases; its '#' lines
// name every column and its unit.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "app/study_ensemble.h"
#include "app/study_folder.h"
#include "app/study_records.h"

namespace furrow {

inline constexpr int kBinnings = 3;
inline constexpr const char* kBinningNames[kBinnings] = {"curve", "window", "whole"};

struct CaseEnsemble {
  int case_index = 0;
  std::vector<size_t> runs;  // rows of StudyEnsemble::records: the case's runs, in seed order
  int64_t complete = 0;      // of them
  std::array<BinnedEnsemble, kBinnings> binned;  // curve, window, whole
  BinStats phi_d;                                // degrees, over the runs' fits
};

struct StudyEnsemble {
  std::vector<RunRecord> records;  // every run of the study, canonical order
  std::vector<CaseEnsemble> cases;
};

// Reads every run of `plan` from `folder` and computes each case's ensemble over its complete
// runs. Throws IoError when a complete run's files cannot be read.
StudyEnsemble ComputeStudyEnsemble(const std::string& folder, const StudyPlan& plan);

// Throw IoError naming the file.
void WriteStudyH5(const std::string& path, const StudyIndex& index, const std::string& study_text,
                  const StudyEnsemble& ensemble);
void WriteStudyCsv(const std::string& path, const StudyIndex& index, const StudyEnsemble& ensemble);

// Computes the ensemble of `folder` and writes folder/study.h5 and folder/study.csv.
StudyEnsemble WriteStudyEnsemble(const std::string& folder, const StudyIndex& index);

}  // namespace furrow
