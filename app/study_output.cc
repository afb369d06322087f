#include "app/study_output.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "app/run_file.h"  // IoError

namespace furrow {

StudyEnsemble ComputeStudyEnsemble(const std::string& folder, const StudyPlan& plan) {
  StudyEnsemble out;
  out.records.reserve(plan.runs.size());
  std::vector<std::vector<size_t>> runs_of_case(plan.cases.size());
  for (size_t r = 0; r < plan.runs.size(); ++r) {
    runs_of_case[plan.runs[r].case_index].push_back(r);
    out.records.push_back(ReadRunRecord(folder, plan.runs[r], nullptr));
  }
  // One case at a time: only its runs' force logs are in memory at once.
  for (const StudyCase& c : plan.cases) {
    CaseEnsemble ensemble;
    ensemble.case_index = c.index;
    ensemble.runs = runs_of_case[c.index];
    std::vector<EnsembleRun> data;
    std::vector<double> phi_d;
    for (size_t r : ensemble.runs) {
      if (out.records[r].status != "complete") continue;
      EnsembleRun run;
      ReadRunRecord(folder, plan.runs[r], &run);
      data.push_back(std::move(run));
      phi_d.push_back(out.records[r].phi_d);
    }
    ensemble.complete = static_cast<int64_t>(data.size());
    const int bins[kBinnings] = {CurveBins(c.travel, plan.bin_width), c.windows, 1};
    for (int b = 0; b < kBinnings; ++b) {
      ensemble.binned[b] = ComputeBinnedEnsemble(data, c.travel, bins[b]);
    }
    ensemble.phi_d = MeanAndStandardError(phi_d);
    out.cases.push_back(std::move(ensemble));
  }
  return out;
}

StudyEnsemble WriteStudyEnsemble(const std::string& folder, const StudyIndex& index) {
  namespace fs = std::filesystem;
  StudyEnsemble ensemble = ComputeStudyEnsemble(folder, index.plan);
  const std::string study_path = (fs::path(folder) / kStudyFileName).string();
  const std::optional<std::string> study_text = ReadWholeFile(study_path);
  if (!study_text) throw IoError(study_path + ": cannot read the study file");
  // Through a temporary file, so that a reader never sees half an ensemble.
  const std::string h5 = (fs::path(folder) / "study.h5").string();
  const std::string temporary = h5 + ".tmp." + std::to_string(::getpid());
  WriteStudyH5(temporary, index, *study_text, ensemble);
  std::error_code error;
  fs::rename(temporary, h5, error);
  if (error) {
    fs::remove(temporary, error);
    throw IoError(h5 + ": cannot rename the temporary file");
  }
  WriteStudyCsv((fs::path(folder) / "study.csv").string(), index, ensemble);
  return ensemble;
}

}  // namespace furrow
