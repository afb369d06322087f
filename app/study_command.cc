#include "app/study_command.h"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>

#include "app/exit_codes.h"
#include "app/interrupt.h"
#include "app/machine.h"
#include "app/process_pool.h"
#include "app/run_command.h"  // exit codes
#include "app/run_file.h"     // IoError
#include "app/study_folder.h"
#include "app/study_output.h"
#include "app/study_progress.h"

namespace furrow {
namespace {

namespace fs = std::filesystem;

// Failures listed at the end of a study; the rest are in study.h5 and the runs' logs.
constexpr size_t kFailuresListed = 10;

void PrintIssues(const std::vector<SceneIssue>& issues, const char* kind) {
  for (const SceneIssue& issue : issues) std::cerr << kind << ": " << issue.Format() << "\n";
}

// The study file, checked and expanded; nullopt (problems printed) when it cannot run.
struct LoadedStudy {
  StudySpec spec;
  StudyPlan plan;
};
std::optional<LoadedStudy> Load(const std::string& path) {
  StudyLoad load = LoadStudyFile(path);
  if (!load.spec) {
    PrintIssues(load.errors, "error");
    std::cerr << "furrow: " << load.errors.size()
              << " error(s) in the study file; nothing was run\n";
    return std::nullopt;
  }
  StudyPlanResult planned = PlanStudy(*load.spec);
  PrintIssues(planned.warnings, "warning");
  if (!planned.plan) {
    PrintIssues(planned.errors, "error");
    std::cerr << "furrow: " << planned.errors.size()
              << " error(s) in the study's scenes; nothing was run\n";
    return std::nullopt;
  }
  return LoadedStudy{std::move(*load.spec), std::move(*planned.plan)};
}

// "runs/case-003/seed-0007 (plate.angle=30 plate.speed=0.02, seed 7)"
std::string Describe(const StudyPlan& plan, const StudyRun& run) {
  return run.path + " (" + plan.cases[run.case_index].label + ", seed " + std::to_string(run.seed) +
         ")";
}

void AppendToLog(const std::string& dir, const std::string& line) {
  std::ofstream((fs::path(dir) / kRunLogName), std::ios::app) << line << "\n";
}

// The study in a folder: what runs, what is skipped, and how the runs ended.
class StudyRunner {
 public:
  StudyRunner(const LoadedStudy& study, const std::string& out, Shard shard, int jobs, bool quiet)
      : study_(study),
        plan_(study.plan),
        out_(out),
        shard_(shard),
        jobs_(jobs),
        progress_(stderr, quiet ? ProgressOptions::Mode::kSilent : ProgressOptions::Mode::kAuto) {}

  // Writes study.toml and study.json and readies the folder of every run still to do.
  void PrepareFolder() {
    fs::create_directories(out_);
    WriteFileAtomically((fs::path(out_) / kStudyFileName).string(), study_.spec.text);
    WriteStudyIndex(out_, MakeStudyIndex(plan_, shard_, study_.spec));
    // An ensemble from before would no longer match the folder until it is written again.
    std::error_code ignored;
    fs::remove(fs::path(out_) / "study.h5", ignored);
    fs::remove(fs::path(out_) / "study.csv", ignored);
    const auto [begin, end] = ShardRange(plan_.runs.size(), shard_);
    for (size_t r = begin; r < end; ++r) {
      const StudyRun& run = plan_.runs[r];
      const std::string dir = Dir(run);
      if (ReadRunStatus(dir, run.scene_hash).complete()) {
        ++skipped_;
        continue;
      }
      fs::remove_all(dir);
      fs::create_directories(dir);
      WriteFileAtomically((fs::path(dir) / kRunSceneName).string(), run.scene_text);
      todo_.push_back(r);
    }
  }

  // A run's numbers do not depend on its threads: only its speed does.
  int Threads(const StudyRun& run) const {
    return ThreadsPerRun(AvailableCores(), jobs_, run.threads);
  }

  // One `furrow bed` per distinct bed the runs to do need, unless it is cached already.
  void PrepareBeds() {
    std::vector<ChildTask> tasks;
    std::vector<const StudyRun*> bed_runs;
    std::map<std::string, bool> seen;
    for (size_t r : todo_) {
      const StudyRun& run = plan_.runs[r];
      std::error_code error;
      if (run.bed_key.empty() || seen[run.bed_key] || fs::exists(run.bed_path, error)) continue;
      seen[run.bed_key] = true;
      fs::create_directories(fs::path(out_) / "beds");
      tasks.push_back({{SelfExecutable(), "bed", (fs::path(Dir(run)) / kRunSceneName).string(),
                        "--set", "threads=" + std::to_string(Threads(run))},
                       (fs::path(out_) / "beds" / ("bed-" + run.bed_key + ".log")).string()});
      bed_runs.push_back(&run);
    }
    if (tasks.empty()) return;
    progress_.Begin("beds", static_cast<int64_t>(tasks.size()), 0);
    ChildCallbacks callbacks;
    callbacks.on_exit = [&](size_t task, const ChildExit& exit) {
      const bool ok = exit.code == kExitOk;
      if (!ok && !InterruptRequested()) {
        const std::string last = exit.error.empty() ? LastLineOf(tasks[task].log_path) : exit.error;
        progress_.Note("bed " + bed_runs[task]->bed_key + " (seed " +
                       std::to_string(bed_runs[task]->seed) + ") was not prepared: " + last +
                       "; its runs will settle it themselves (log: " + tasks[task].log_path + ")");
      }
      progress_.Done(!ok);
    };
    callbacks.stop = [] { return InterruptRequested(); };
    callbacks.tick = [&] { progress_.Tick(); };
    RunChildren(tasks, jobs_, callbacks);
    progress_.End();
  }

  void RunRuns() {
    std::vector<ChildTask> tasks;
    for (size_t r : todo_) {
      const std::string dir = Dir(plan_.runs[r]);
      tasks.push_back({{SelfExecutable(), "run", (fs::path(dir) / kRunSceneName).string(), "-o",
                        dir, "-q", "--threads", std::to_string(Threads(plan_.runs[r]))},
                       (fs::path(dir) / kRunLogName).string()});
    }
    const auto [begin, end] = ShardRange(plan_.runs.size(), shard_);
    progress_.Begin("runs", static_cast<int64_t>(end - begin), skipped_);
    ChildCallbacks callbacks;
    callbacks.on_exit = [&](size_t task, const ChildExit& exit) {
      // A run the study stopped is neither done nor failed: it runs again on resume.
      const RunEnd end = Finish(plan_.runs[todo_[task]], exit);
      if (end != RunEnd::kStopped) progress_.Done(end == RunEnd::kFailed);
    };
    callbacks.stop = [] { return InterruptRequested(); };
    callbacks.tick = [&] { progress_.Tick(); };
    RunChildren(tasks, jobs_, callbacks);
    progress_.End();
  }

  // What the folder holds now: the exit code of the study, and its last words.
  int Conclude() {
    const auto [begin, end] = ShardRange(plan_.runs.size(), shard_);
    std::vector<std::string> failures;
    size_t complete = 0, unfinished = 0;
    for (size_t r = begin; r < end; ++r) {
      const StoredRunStatus status = ReadRunStatus(Dir(plan_.runs[r]), plan_.runs[r].scene_hash);
      if (status.complete()) {
        ++complete;
      } else if (status.finished()) {
        failures.push_back(Describe(plan_, plan_.runs[r]) + ": " + status.status +
                           (status.message.empty() ? "" : ": " + status.message));
      } else {
        ++unfinished;
      }
    }
    const size_t total = end - begin;
    const std::string where = shard_.count > 1 ? "shard " + std::to_string(shard_.index) + "/" +
                                                     std::to_string(shard_.count) + " of study "
                                               : "study ";
    std::cerr << where << plan_.name << ": " << complete << " of " << total << " runs complete ("
              << skipped_ << " kept from before), " << failures.size() << " failed";
    if (unfinished > 0) std::cerr << ", " << unfinished << " not finished";
    std::cerr << "; in " << out_ << "/\n";
    for (size_t k = 0; k < failures.size() && k < kFailuresListed; ++k) {
      std::cerr << "  failed: " << failures[k] << "\n";
    }
    if (failures.size() > kFailuresListed) {
      std::cerr << "  and " << failures.size() - kFailuresListed << " more (study.h5 /runs)\n";
    }
    if (InterruptRequested()) {
      std::cerr << "furrow: the study was interrupted; the same command resumes it (finished "
                   "runs are kept)\n";
      return kExitStopped;
    }
    if (unfinished > 0) {
      std::cerr << "furrow: " << unfinished
                << " run(s) did not finish; the same command runs them again\n";
      return kExitStopped;
    }
    if (shard_.count > 1) {
      std::cerr << "merge the " << shard_.count
                << " shards' folders with `furrow merge DIR... -o OUT` for the ensemble\n";
    } else {
      try {
        WriteStudyEnsemble(out_, MakeStudyIndex(plan_, shard_, study_.spec));
        std::cerr << "ensemble: " << out_ << "/study.h5, " << out_ << "/study.csv\n";
      } catch (const IoError& e) {
        std::cerr << "furrow: the ensemble was not written: " << e.what() << "\n";
        return kExitStopped;
      }
    }
    return failures.empty() ? kExitOk : kExitStopped;
  }

 private:
  std::string Dir(const StudyRun& run) const { return (fs::path(out_) / run.path).string(); }

  enum class RunEnd { kComplete, kFailed, kStopped };

  // Records how a run ended.
  RunEnd Finish(const StudyRun& run, const ChildExit& exit) {
    const std::string dir = Dir(run);
    if (exit.code == kExitOk) {
      MarkRunComplete(dir, run.scene_hash);
      if (ReadRunStatus(dir, run.scene_hash).complete()) return RunEnd::kComplete;
      std::error_code ignored;
      fs::remove(fs::path(dir) / kRunHashName, ignored);
    }
    if (InterruptRequested()) return RunEnd::kStopped;
    std::string why;
    if (!exit.error.empty()) {
      why = exit.error;
      AppendToLog(dir, "furrow study: " + why);
    } else if (exit.signal != 0) {
      why = "killed by signal " + std::to_string(exit.signal) + " (" + strsignal(exit.signal) + ")";
      AppendToLog(dir, "furrow study: the run was " + why);
    } else if (exit.code == kExitBadInput) {
      // The study checked this scene: a refusal now is furrow's fault, not the study's.
      why = "refused its scene (exit 2) although the study had checked it: " + LastLogLine(dir);
    } else {
      const StoredRunStatus status = ReadRunStatus(dir, run.scene_hash);
      why = status.status + (status.message.empty() ? "" : ": " + status.message);
    }
    progress_.Note("failed: " + Describe(plan_, run) + ": " + why + " (log: " + dir + "/" +
                   kRunLogName + ")");
    return RunEnd::kFailed;
  }

  const LoadedStudy& study_;
  const StudyPlan& plan_;
  std::string out_;
  Shard shard_;
  int jobs_;
  StudyProgress progress_;
  std::vector<size_t> todo_;  // runs (indices into plan_.runs) to run
  int64_t skipped_ = 0;       // runs found complete
};

}  // namespace

int ThreadsPerRun(int cores, int jobs, int scene_threads) {
  return std::max(1, std::min(scene_threads, cores / std::max(1, jobs)));
}

int StudyCommand(const StudyOptions& options) {
  InterruptGuard interrupt_guard;  // first: a signal from now on stops the study cleanly
  Shard shard;
  if (!options.shard.empty()) {
    std::string error;
    const std::optional<Shard> parsed = ParseShard(options.shard, &error);
    if (!parsed) {
      std::cerr << "furrow: " << error << "\n";
      return kExitBadInput;
    }
    shard = *parsed;
  }
  const std::optional<LoadedStudy> study = Load(options.study_path);
  if (!study) return kExitBadInput;
  std::string out = options.out_dir;
  if (out.empty()) {
    out = "out/" + study->plan.name;
    if (shard.count > 1) {
      out += "-shard-" + std::to_string(shard.index) + "-of-" + std::to_string(shard.count);
    }
  }
  std::string problem;
  if (const std::optional<StudyIndex> existing = ExistingStudy(out, &problem)) {
    if (existing->plan.name != study->plan.name) {
      std::cerr << "furrow: " << out << " holds the study '" << existing->plan.name << "', not '"
                << study->plan.name << "'; choose another folder with -o\n";
      return kExitBadInput;
    }
  } else if (!problem.empty()) {
    std::cerr << "furrow: " << problem << "; choose another folder with -o\n";
    return kExitBadInput;
  }
  const StudyFolderLock folder_lock(out);
  if (!folder_lock.held()) {
    std::cerr << "furrow: another furrow study or merge is writing " << out << "\n";
    return kExitBadInput;
  }
  const int jobs = options.jobs > 0 ? options.jobs : AvailableCores();
  StudyRunner runner(*study, out, shard, jobs, options.quiet);
  try {
    runner.PrepareFolder();
    if (!InterruptRequested()) runner.PrepareBeds();
    if (!InterruptRequested()) runner.RunRuns();
    return runner.Conclude();
  } catch (const std::exception& e) {
    std::cerr << "furrow: " << e.what() << "\n";
    return kExitStopped;
  }
}

}  // namespace furrow
