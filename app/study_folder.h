// A study's folder: what `furrow study` writes and `furrow merge` joins.
//
//   study.toml                the study file, byte for byte
//   study.json                the study expanded (StudyIndex): its hash, axes, seeds, cases,
//                             every run (case, seed, path, its scene's hash) and the shard of
//                             them this folder holds
//   runs/case-NNN/seed-SSSS/  one run: scene.toml (the scene it ran), log.txt (its output),
//                             run.h5, forces.csv, summary.json, and run.hash (the scene's hash)
//                             once summary.json says complete
//   beds/bed-<key>.log        the output of preparing each bed
//   study.h5, study.csv       the ensemble, once the folder holds every run of the study
//   .lock                     held by the study or merge writing the folder
//
// A run counts as finished only with run.hash equal to its scene's hash: a run folder with
// another scene, or without run.hash, is redone.
#pragma once

#include <optional>
#include <string>

#include "app/study_plan.h"

namespace furrow {

inline constexpr const char* kStudyFileName = "study.toml";
inline constexpr const char* kStudyIndexName = "study.json";
inline constexpr const char* kRunSceneName = "scene.toml";
inline constexpr const char* kRunLogName = "log.txt";
inline constexpr const char* kRunHashName = "run.hash";

// study.json: the plan without its scene texts, the shard and the base scene as written.
struct StudyIndex {
  StudyPlan plan;  // runs' scene_text and bed_key are empty when read back
  Shard shard;
  std::string base_scene;  // as the study file writes it
  std::string version;     // furrow's, when the folder was written
};

StudyIndex MakeStudyIndex(const StudyPlan& plan, Shard shard, const StudySpec& spec);
// Writes folder/study.json atomically. Throws IoError.
void WriteStudyIndex(const std::string& folder, const StudyIndex& index);
// Reads folder/study.json. Throws IoError naming the file when it is missing or malformed.
StudyIndex ReadStudyIndex(const std::string& folder);

// What an output folder holds before a study or a merge writes into it: nothing (it is
// missing or empty: nullopt, *error empty), a study (its index), or something else (nullopt,
// *error says what).
std::optional<StudyIndex> ExistingStudy(const std::string& folder, std::string* error);

// An exclusive lock on a study folder for a study or a merge writing into it (flock on
// folder/.lock, which it creates with the folder): two of them in one folder would redo each
// other's runs. held() is false when another process holds it.
class StudyFolderLock {
 public:
  explicit StudyFolderLock(const std::string& folder);
  ~StudyFolderLock();
  StudyFolderLock(const StudyFolderLock&) = delete;
  StudyFolderLock& operator=(const StudyFolderLock&) = delete;
  bool held() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

// What a run folder holds.
struct StoredRunStatus {
  // "complete", summary.json's state when it stopped ("unstable", "interrupted"), "failed"
  // (ended without a summary), "unfinished" (no summary, no log: never ran or was killed at
  // once), "stale" (its scene is not the study's), "missing" (no folder).
  std::string status;
  std::string message;  // why it stopped, when it did
  bool complete() const { return status == "complete"; }
  // Finished one way or the other: complete, or failed for good (not interrupted or unfinished).
  bool finished() const;
};

// The status of the run folder `run_dir` whose scene should hash to `scene_hash`.
StoredRunStatus ReadRunStatus(const std::string& run_dir, const std::string& scene_hash);

// Writes run_dir/run.hash (atomically): the run is finished and need not run again.
void MarkRunComplete(const std::string& run_dir, const std::string& scene_hash);

// The last non-empty line of run_dir/log.txt, or of the file at path ("" when none).
std::string LastLogLine(const std::string& run_dir);
std::string LastLineOf(const std::string& path);

// Writes text to path through a temporary file and a rename. Throws IoError.
void WriteFileAtomically(const std::string& path, const std::string& text);
// The whole file; nullopt when it cannot be read.
std::optional<std::string> ReadWholeFile(const std::string& path);

}  // namespace furrow
