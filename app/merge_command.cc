#include "app/merge_command.h"

#include <filesystem>
#include <iostream>

#include "app/exit_codes.h"
#include "app/run_command.h"  // exit codes
#include "app/run_file.h"     // IoError
#include "app/study_folder.h"
#include "app/study_output.h"

namespace furrow {
namespace {

namespace fs = std::filesystem;

constexpr size_t kListed = 10;

bool SameFolder(const std::string& a, const std::string& b) {
  std::error_code error;
  return fs::equivalent(a, b, error);
}

}  // namespace

int MergeCommand(const MergeOptions& options) {
  if (options.folders.empty()) {
    std::cerr << "furrow: merge needs at least one study folder\n";
    return kExitBadInput;
  }
  std::vector<StudyIndex> indices;
  for (const std::string& folder : options.folders) {
    try {
      indices.push_back(ReadStudyIndex(folder));
    } catch (const IoError& e) {
      std::cerr << "furrow: " << folder << " is not a study folder: " << e.what() << "\n";
      return kExitBadInput;
    }
    const StudyIndex& first = indices.front();
    const StudyIndex& index = indices.back();
    if (index.plan.study_hash != first.plan.study_hash) {
      std::cerr << "furrow: refusing to merge different studies: " << options.folders.front()
                << " holds the study '" << first.plan.name << "' (hash " << first.plan.study_hash
                << "), " << folder << " holds '" << index.plan.name << "' (hash "
                << index.plan.study_hash
                << "); the hash covers the study file, its base scene and furrow's version\n";
      return kExitBadInput;
    }
  }
  const std::string& out = options.out_dir;
  std::string problem;
  if (const std::optional<StudyIndex> existing = ExistingStudy(out, &problem)) {
    if (existing->plan.study_hash != indices.front().plan.study_hash) {
      std::cerr << "furrow: " << out << " holds another study ('" << existing->plan.name
                << "', hash " << existing->plan.study_hash << "); choose another -o\n";
      return kExitBadInput;
    }
  } else if (!problem.empty()) {
    std::cerr << "furrow: " << problem << "; choose another -o\n";
    return kExitBadInput;
  }

  const StudyFolderLock folder_lock(out);
  if (!folder_lock.held()) {
    std::cerr << "furrow: another furrow study or merge is writing " << out << "\n";
    return kExitBadInput;
  }
  StudyIndex merged = indices.front();
  merged.shard = Shard{};
  const StudyPlan& plan = merged.plan;
  std::vector<std::string> missing, failed;
  size_t complete = 0;
  try {
    fs::create_directories(out);
    const std::optional<std::string> study_text =
        ReadWholeFile((fs::path(options.folders.front()) / kStudyFileName).string());
    if (!study_text)
      throw IoError(options.folders.front() + "/" + kStudyFileName + ": cannot read");
    WriteFileAtomically((fs::path(out) / kStudyFileName).string(), *study_text);
    WriteStudyIndex(out, merged);
    std::error_code ignored;
    fs::remove(fs::path(out) / "study.h5", ignored);
    fs::remove(fs::path(out) / "study.csv", ignored);

    for (const StudyRun& run : plan.runs) {
      // The first folder that holds the run complete, else the first that holds it failed.
      int source = -1;
      StoredRunStatus source_status{"missing", ""};
      for (size_t f = 0; f < options.folders.size(); ++f) {
        const StoredRunStatus status =
            ReadRunStatus((fs::path(options.folders[f]) / run.path).string(), run.scene_hash);
        if (status.complete()) {
          source = static_cast<int>(f);
          source_status = status;
          break;
        }
        if (status.finished() && source < 0) {
          source = static_cast<int>(f);
          source_status = status;
        }
      }
      const std::string label = run.path + " (" + plan.cases[run.case_index].label + ", seed " +
                                std::to_string(run.seed) + ")";
      if (source < 0) {
        missing.push_back(label);
        continue;
      }
      if (source_status.complete()) {
        ++complete;
      } else {
        failed.push_back(label + ": " + source_status.status +
                         (source_status.message.empty() ? "" : ": " + source_status.message));
      }
      const fs::path from = fs::path(options.folders[source]) / run.path;
      const fs::path to = fs::path(out) / run.path;
      if (SameFolder(options.folders[source], out)) continue;
      fs::remove_all(to);
      fs::create_directories(to.parent_path());
      fs::copy(from, to, fs::copy_options::recursive);
    }
    if (missing.empty()) WriteStudyEnsemble(out, merged);
  } catch (const std::exception& e) {
    std::cerr << "furrow: merge into " << out << " failed: " << e.what() << "\n";
    return kExitStopped;
  }

  if (!options.quiet || !missing.empty() || !failed.empty()) {
    std::cerr << "study " << plan.name << ": " << complete << " of " << plan.runs.size()
              << " runs complete from " << options.folders.size() << " folder(s), " << failed.size()
              << " failed, " << missing.size() << " missing; in " << out << "/\n";
  }
  for (size_t k = 0; k < failed.size() && k < kListed; ++k)
    std::cerr << "  failed: " << failed[k] << "\n";
  for (size_t k = 0; k < missing.size() && k < kListed; ++k) {
    std::cerr << "  missing: " << missing[k] << "\n";
  }
  if (failed.size() > kListed || missing.size() > kListed)
    std::cerr << "  (the first " << kListed << " of each)\n";
  if (!missing.empty()) {
    std::cerr << "furrow: no ensemble: " << missing.size()
              << " run(s) are in none of the folders (run their shard again, then merge)\n";
    return kExitStopped;
  }
  if (!options.quiet) std::cerr << "ensemble: " << out << "/study.h5, " << out << "/study.csv\n";
  return failed.empty() ? kExitOk : kExitStopped;
}

}  // namespace furrow
