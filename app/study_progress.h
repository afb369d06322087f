// The progress of a whole study on stderr, one line: the phase (beds, then runs), how many are
// done of how many (those found finished from an earlier, killed study count as skipped),
// failures, elapsed time and ETA. On a terminal the line is redrawn in place; otherwise (a log
// file, a batch job) a plain line is printed when a phase begins, every 10 % or 30 s, and when
// it ends. Notes (a failed run) go on lines of their own above it.
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>

#include "app/progress.h"  // ProgressOptions::Mode

namespace furrow {

class StudyProgress {
 public:
  // clock: wall seconds (default steady_clock; tests inject one).
  StudyProgress(std::FILE* out, ProgressOptions::Mode mode, std::function<double()> clock = {});
  ~StudyProgress();  // ends the terminal line
  StudyProgress(const StudyProgress&) = delete;
  StudyProgress& operator=(const StudyProgress&) = delete;

  // A phase of `total` items of which `skipped` are already done.
  void Begin(const std::string& phase, int64_t total, int64_t skipped);
  void Done(bool failed);              // one more item ended
  void Note(const std::string& line);  // printed above the progress line, at once
  void Tick();                         // redraws the terminal line now and then
  void End();                          // the phase's last line

  // "runs 12/450 (3 skipped, 1 failed)  elapsed 1 min 02 s  ETA 3 min 10 s"
  static std::string Line(const std::string& phase, int64_t done, int64_t total, int64_t skipped,
                          int64_t failed, double elapsed, double eta);

 private:
  void Print(bool final_line);
  double Now() const;

  std::FILE* out_;
  ProgressOptions::Mode mode_;
  std::function<double()> clock_;
  std::string phase_;
  int64_t total_ = 0, skipped_ = 0, done_ = 0, failed_ = 0;
  double start_ = 0.0, last_print_ = 0.0;
  int64_t next_part_ = 1;  // plain mode: the next tenth of the phase to report
  bool line_open_ = false;
};

}  // namespace furrow
