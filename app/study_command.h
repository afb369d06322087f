// `furrow study STUDY.toml`: every case of a study for every seed, in parallel processes.
//
// The study file is read and every run's scene generated and checked before anything is
// written. Then, in the output folder (layout in app/study_folder.h): the runs already
// finished are kept (their run.hash matches their scene), the others get a fresh folder with
// their scene.toml; the distinct beds the remaining runs need are prepared, one `furrow bed`
// process each, in parallel; then the runs, one `furrow run` process each, `--jobs` at once,
// each on at most its share of the cores (ThreadsPerRun).
// A run that fails is recorded and the study goes on. Ctrl-C or SIGTERM stops the children
// cleanly (one SIGTERM each); the same command later resumes. Once the folder holds every
// run of the study, the ensemble is written (study.h5, study.csv; app/study_output.h).
#pragma once

#include <string>

namespace furrow {

struct StudyOptions {
  std::string study_path;
  std::string out_dir;  // "" = out/<study name>, or out/<study name>-shard-K-of-N
  int jobs = 0;         // processes at once; 0 = the cores this process may use
  std::string shard;    // "K/N"; "" = the whole study
  bool quiet = false;   // no progress line
};

// Exit codes: 0 every run of the folder complete; 2 bad study file, bad options or an output
// folder that holds something else (nothing was written); 3 some runs failed, or the study
// was interrupted, or the ensemble could not be written.
int StudyCommand(const StudyOptions& options);

// The threads of one of `jobs` runs side by side on `cores`: the scene's count (1 unless it
// says more), at most its share of the cores and at least one. A scene of two threads in a
// study of two jobs on two cores runs on one: two each would wait at their barriers for
// threads the other run holds (a run's numbers do not depend on its threads).
int ThreadsPerRun(int cores, int jobs, int scene_threads);

}  // namespace furrow
